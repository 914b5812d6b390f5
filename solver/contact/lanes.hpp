#pragma once
// The few operations beyond + - * / that the contact arithmetic needs, for one value (double) and,
// with AVX2, for four at once (Double4, on which GCC's vector operators work). Each is the same
// IEEE operation in both, so code written once over a lane type T gives the same bits either way.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <type_traits>
#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace screendem {

template <class T>
inline T splat(double v) {
  if constexpr (std::is_same_v<T, double>) {
    return v;
  } else {
    return T{} + v;  // every lane v
  }
}

inline double sqrt_of(double x) {
  return std::sqrt(x);
}
inline double abs_of(double x) {
  return std::fabs(x);
}
inline double nearest_of(double x) {
  return std::nearbyint(x);
}  // ties to even

#if defined(__AVX2__)
// Four doubles in a 256-bit register: GCC's vector type (__m256d itself cannot be a template
// argument: its may_alias attribute would be dropped), converting to and from __m256d freely.
typedef double Double4 __attribute__((vector_size(32)));

inline Double4 sqrt_of(Double4 x) {
  return _mm256_sqrt_pd(x);
}
inline Double4 abs_of(Double4 x) {
  return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x);
}
inline Double4 nearest_of(Double4 x) {
  return _mm256_round_pd(x, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
}

// Rows r[0..3] of four doubles each into columns: c[m] lane l = r[l][m].
inline void transpose_rows(const __m256d (&r)[4], Double4 (&c)[4]) {
  const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
  const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
  c[0] = _mm256_permute2f128_pd(t0, t2, 0x20), c[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  c[2] = _mm256_permute2f128_pd(t0, t2, 0x31), c[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}

#if defined(__AVX512F__)
// Eight doubles in a 512-bit register (full width on Zen 5 and recent Intel: twice the work of
// Double4 per instruction, including the divisions and square roots).
typedef double Double8 __attribute__((vector_size(64)));

// (the masked forms, all lanes: GCC 12's unmasked ones start from an "undefined" register that
// -Wmaybe-uninitialized reports)
inline Double8 sqrt_of(Double8 x) {
  return _mm512_mask_sqrt_pd(x, 0xff, x);
}
inline Double8 abs_of(Double8 x) {
  return _mm512_mask_abs_pd(x, 0xff, x);
}
inline Double8 nearest_of(Double8 x) {
  return _mm512_mask_roundscale_pd(x, 0xff, x, _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
}

// Rows r[0..7] of four doubles each into columns: c[m] lane l = r[l][m]. In GCC's generic
// shuffles (see above).
inline void transpose_rows(const __m256d (&r)[8], Double8 (&c)[4]) {
  // rows paired in one register each, ordered so that the unpacked pairs come out as lanes 0 .. 7
  const Double8 z0 = __builtin_shufflevector(r[0], r[2], 0, 1, 2, 3, 4, 5, 6, 7);
  const Double8 z1 = __builtin_shufflevector(r[1], r[3], 0, 1, 2, 3, 4, 5, 6, 7);
  const Double8 z2 = __builtin_shufflevector(r[4], r[6], 0, 1, 2, 3, 4, 5, 6, 7);
  const Double8 z3 = __builtin_shufflevector(r[5], r[7], 0, 1, 2, 3, 4, 5, 6, 7);
  // within each 128-bit quarter: (z0, z1) element 0 / element 1
  const Double8 t0 = __builtin_shufflevector(z0, z1, 0, 8, 2, 10, 4, 12, 6, 14);
  const Double8 t1 = __builtin_shufflevector(z0, z1, 1, 9, 3, 11, 5, 13, 7, 15);
  const Double8 t2 = __builtin_shufflevector(z2, z3, 0, 8, 2, 10, 4, 12, 6, 14);
  const Double8 t3 = __builtin_shufflevector(z2, z3, 1, 9, 3, 11, 5, 13, 7, 15);
  // quarters 0 and 2 of each give the columns 0 and 1, quarters 1 and 3 the columns 2 and 3
  c[0] = __builtin_shufflevector(t0, t2, 0, 1, 4, 5, 8, 9, 12, 13);
  c[1] = __builtin_shufflevector(t1, t3, 0, 1, 4, 5, 8, 9, 12, 13);
  c[2] = __builtin_shufflevector(t0, t2, 2, 3, 6, 7, 10, 11, 14, 15);
  c[3] = __builtin_shufflevector(t1, t3, 2, 3, 6, 7, 10, 11, 14, 15);
}
#endif

// The lane type of W doubles (4: AVX2, 8: AVX-512), and unaligned loads and stores of it.
template <int W>
struct LaneOf;
template <>
struct LaneOf<4> {
  using type = Double4;
};
#if defined(__AVX512F__)
template <>
struct LaneOf<8> {
  using type = Double8;
};
#endif
template <int W>
using Lanes = typename LaneOf<W>::type;

template <class Lane>
inline Lane load_lanes(const double* p) {
  Lane v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class Lane>
inline void store_lanes(double* p, Lane v) {
  std::memcpy(p, &v, sizeof v);
}
// v[e[l]] in lane l
template <int W>
inline Lanes<W> gather_lanes(const double* v, const std::uint32_t* e) {
  if constexpr (W == 4) {
    return _mm256_setr_pd(v[e[0]], v[e[1]], v[e[2]], v[e[3]]);
  } else {
    return _mm512_setr_pd(v[e[0]], v[e[1]], v[e[2]], v[e[3]], v[e[4]], v[e[5]], v[e[6]], v[e[7]]);
  }
}
#endif

// std::min and std::max exactly (which operand wins a tie or a NaN)
template <class T>
inline T min_of(T a, T b) {
  return b < a ? b : a;
}
template <class T>
inline T max_of(T a, T b) {
  return a < b ? b : a;
}
// a where the condition holds, else b (per lane)
template <class Condition, class T>
inline T select(Condition c, T a, T b) {
  return c ? a : b;
}

}  // namespace screendem
