#pragma once
// Pass 1 of the pair kernel: which list entries of a block touch (centre distance below the sum of
// the radii), and the springs of the others released (set to +0).
//
// Two implementations with the same bits: a portable loop that the compiler vectorises (it
// emulates the gathers from the packed PartnerView with one scalar load per field and lane), and
// one for AVX2 that loads each view's (x, y, z, r) as one 32-byte row, forms (dx, dy, dz, reach)
// per entry with one subtraction and one addition, and transposes four entries into lanes. The
// arithmetic is the same operations in the same order, so the flags are identical.

#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "contact/lanes.hpp"
#include "particles/particle_store.hpp"

namespace screendem {

// The minimum image's constants: box lengths, and 1/L on periodic axes (0 on the others).
struct PeriodicBox {
  std::array<double, 3> length;
  std::array<double, 3> inv_length;
};

// d -= L nearbyint(d / L) on the periodic axes (inv_length is 0 on the others). Round half to even
// is odd-symmetric, like everything in the pair computation.
template <class T>
inline void minimum_image(T& dx, T& dy, T& dz, const PeriodicBox& b) {
  dx -= b.length[0] * nearest_of(dx * b.inv_length[0]);
  dy -= b.length[1] * nearest_of(dy * b.inv_length[1]);
  dz -= b.length[2] * nearest_of(dz * b.inv_length[2]);
}

// The entries k < count of a block (owner[k], partner[k] index view): touches[k] = 1 if they touch,
// else 0; with Friction, the springs (sx, sy, sz)[k] of those that do not are set to +0.
template <bool Friction>
inline void touch_test_portable(const PartnerView* __restrict view,
                                const std::uint32_t* __restrict owner,
                                const std::uint32_t* __restrict partner, std::uint32_t count,
                                const PeriodicBox& b, std::uint32_t* __restrict touches,
                                double* __restrict sx, double* __restrict sy,
                                double* __restrict sz) {
#pragma omp simd
  for (std::uint32_t k = 0; k < count; ++k) {
    const PartnerView& pi = view[owner[k]];
    const PartnerView& pj = view[partner[k]];
    double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
    minimum_image(dx, dy, dz, b);
    const double reach = pi.radius + pj.radius;
    touches[k] = dx * dx + dy * dy + dz * dz < reach * reach;
  }
  if constexpr (Friction) {
    // a mask, not a branch: about half the entries of a resting bed do not touch, in no
    // predictable pattern
#pragma omp simd
    for (std::uint32_t k = 0; k < count; ++k) {
      const std::uint64_t mask = 0 - static_cast<std::uint64_t>(touches[k]);
      sx[k] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(sx[k]) & mask);
      sy[k] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(sy[k]) & mask);
      sz[k] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(sz[k]) & mask);
    }
  }
}

#if defined(__AVX2__)
template <bool Friction>
inline void touch_test_avx2(const PartnerView* __restrict view,
                            const std::uint32_t* __restrict owner,
                            const std::uint32_t* __restrict partner, std::uint32_t count,
                            const PeriodicBox& b, std::uint32_t* __restrict touches,
                            double* __restrict sx, double* __restrict sy, double* __restrict sz) {
  const __m256d lx = _mm256_set1_pd(b.length[0]), ly = _mm256_set1_pd(b.length[1]),
                lz = _mm256_set1_pd(b.length[2]);
  const __m256d ilx = _mm256_set1_pd(b.inv_length[0]), ily = _mm256_set1_pd(b.inv_length[1]),
                ilz = _mm256_set1_pd(b.inv_length[2]);
  constexpr int nearest = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
  // the low 32 bits of each 64-bit lane into the low 128 bits
  const __m256i low_halves = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
  const __m128i one = _mm_set1_epi32(1);
  std::uint32_t k = 0;
  for (; k + 4 <= count; k += 4) {
    // (x, y, z, r) of owner minus / plus partner: (dx, dy, dz, .) and (., ., ., reach)
    __m256d row[4];
    for (int l = 0; l < 4; ++l) {
      const __m256d a = _mm256_loadu_pd(&view[owner[k + l]].x);
      const __m256d c = _mm256_loadu_pd(&view[partner[k + l]].x);
      row[l] = _mm256_blend_pd(_mm256_sub_pd(a, c), _mm256_add_pd(a, c), 0b1000);
    }
    __m256d column[4];  // lanes are entries: dx, dy, dz, reach
    transpose4(row, column);
    __m256d dx = column[0], dy = column[1], dz = column[2];
    const __m256d reach = column[3];
    dx = _mm256_sub_pd(dx, _mm256_mul_pd(lx, _mm256_round_pd(_mm256_mul_pd(dx, ilx), nearest)));
    dy = _mm256_sub_pd(dy, _mm256_mul_pd(ly, _mm256_round_pd(_mm256_mul_pd(dy, ily), nearest)));
    dz = _mm256_sub_pd(dz, _mm256_mul_pd(lz, _mm256_round_pd(_mm256_mul_pd(dz, ilz), nearest)));
    const __m256d d2 = _mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy)), _mm256_mul_pd(dz, dz));
    const __m256d touching = _mm256_cmp_pd(d2, _mm256_mul_pd(reach, reach), _CMP_LT_OQ);
    const __m256i flags = _mm256_permutevar8x32_epi32(_mm256_castpd_si256(touching), low_halves);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(touches + k),
                     _mm_and_si128(_mm256_castsi256_si128(flags), one));
    if constexpr (Friction) {
      _mm256_storeu_pd(sx + k, _mm256_and_pd(_mm256_loadu_pd(sx + k), touching));
      _mm256_storeu_pd(sy + k, _mm256_and_pd(_mm256_loadu_pd(sy + k), touching));
      _mm256_storeu_pd(sz + k, _mm256_and_pd(_mm256_loadu_pd(sz + k), touching));
    }
  }
  touch_test_portable<Friction>(view, owner + k, partner + k, count - k, b, touches + k, sx + k,
                                sy + k, sz + k);
}
#endif

#if defined(__AVX512F__)
// Eight entries at a time (GCC's vector operations on Double8, see lanes.hpp), the rest as above.
template <bool Friction>
inline void touch_test_avx512(const PartnerView* __restrict view,
                              const std::uint32_t* __restrict owner,
                              const std::uint32_t* __restrict partner, std::uint32_t count,
                              const PeriodicBox& b, std::uint32_t* __restrict touches,
                              double* __restrict sx, double* __restrict sy,
                              double* __restrict sz) {
  typedef std::uint32_t Flags8 __attribute__((vector_size(32)));
  std::uint32_t k = 0;
  for (; k + 8 <= count; k += 8) {
    __m256d row[8];
    for (int l = 0; l < 8; ++l) {
      const __m256d a = _mm256_loadu_pd(&view[owner[k + l]].x);
      const __m256d c = _mm256_loadu_pd(&view[partner[k + l]].x);
      row[l] = _mm256_blend_pd(_mm256_sub_pd(a, c), _mm256_add_pd(a, c), 0b1000);
    }
    Double8 column[4];  // lanes are entries: dx, dy, dz, reach
    transpose8x4(row, column);
    Double8 dx = column[0], dy = column[1], dz = column[2];
    minimum_image(dx, dy, dz, b);
    const Mask8 touching = dx * dx + dy * dy + dz * dz < column[3] * column[3];
    const Flags8 flags = __builtin_convertvector(touching & 1, Flags8);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(touches + k), reinterpret_cast<const __m256i&>(flags));
    if constexpr (Friction)
      for (double* s : {sx, sy, sz}) {
        const Double8 v = _mm512_loadu_pd(s + k);
        _mm512_storeu_pd(s + k, reinterpret_cast<Double8>(reinterpret_cast<Mask8>(v) & touching));
      }
  }
  touch_test_avx2<Friction>(view, owner + k, partner + k, count - k, b, touches + k, sx + k,
                            sy + k, sz + k);
}
#endif

template <bool Friction>
inline void touch_test(const PartnerView* view, const std::uint32_t* owner,
                       const std::uint32_t* partner, std::uint32_t count, const PeriodicBox& b,
                       std::uint32_t* touches, double* sx, double* sy, double* sz) {
#if defined(__AVX512F__)
  touch_test_avx512<Friction>(view, owner, partner, count, b, touches, sx, sy, sz);
#elif defined(__AVX2__)
  touch_test_avx2<Friction>(view, owner, partner, count, b, touches, sx, sy, sz);
#else
  touch_test_portable<Friction>(view, owner, partner, count, b, touches, sx, sy, sz);
#endif
}

}  // namespace screendem
