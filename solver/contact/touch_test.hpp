#pragma once
// Pass 1 of the pair kernel: which list entries of a block touch (centre distance below the sum of
// the radii; the pair kernel releases the springs of the others).
//
// Implementations with the same bits: a portable loop that the compiler vectorises (it emulates
// the gathers from the packed PartnerView with one scalar load per field and lane), and one over
// four (AVX2) or eight (AVX-512) lanes that loads each view's (x, y, z, r) as one 32-byte row,
// forms (dx, dy, dz, reach) per entry with one subtraction and one addition, and transposes the
// rows into lanes. The arithmetic is the same operations in the same order, so the flags are
// identical.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#if defined(__AVX2__)
#include <immintrin.h>
#endif

#include "solver/contact/lanes.hpp"
#include "solver/particles/particle_store.hpp"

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
// else 0.
inline void touch_test_portable(const PartnerView* __restrict view,
                                const std::uint32_t* __restrict owner,
                                const std::uint32_t* __restrict partner, std::uint32_t count,
                                const PeriodicBox& b, std::uint32_t* __restrict touches) {
#pragma omp simd
  for (std::uint32_t k = 0; k < count; ++k) {
    const PartnerView& pi = view[owner[k]];
    const PartnerView& pj = view[partner[k]];
    double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
    minimum_image(dx, dy, dz, b);
    const double reach = pi.radius + pj.radius;
    touches[k] = dx * dx + dy * dy + dz * dz < reach * reach;
  }
}

#if defined(__AVX2__)
// W entries at a time (W = 4 with AVX2, 8 with AVX-512; GCC's vector operations on the lanes, see
// lanes.hpp), the rest four at a time and one by one.
template <int W>
inline void touch_test_lanes(const PartnerView* __restrict view,
                             const std::uint32_t* __restrict owner,
                             const std::uint32_t* __restrict partner, std::uint32_t count,
                             const PeriodicBox& b, std::uint32_t* __restrict touches) {
  using Lane = Lanes<W>;
  typedef std::uint32_t Flags __attribute__((vector_size(4 * W)));
  std::uint32_t k = 0;
  for (; k + W <= count; k += W) {
    // (x, y, z, r) of owner minus / plus partner: (dx, dy, dz, .) and (., ., ., reach)
    __m256d row[W];
    for (int l = 0; l < W; ++l) {
      const __m256d p = _mm256_loadu_pd(&view[owner[k + l]].x);
      const __m256d q = _mm256_loadu_pd(&view[partner[k + l]].x);
      row[l] = _mm256_blend_pd(_mm256_sub_pd(p, q), _mm256_add_pd(p, q), 0b1000);
    }
    Lane column[4];  // lanes are entries: dx, dy, dz, reach
    transpose_rows(row, column);
    Lane dx = column[0], dy = column[1], dz = column[2];
    minimum_image(dx, dy, dz, b);
    const auto touching = dx * dx + dy * dy + dz * dz < column[3] * column[3];
    const Flags flags = __builtin_convertvector(touching & 1, Flags);
    std::memcpy(touches + k, &flags, sizeof flags);
  }
  if constexpr (W > 4)
    touch_test_lanes<4>(view, owner + k, partner + k, count - k, b, touches + k);
  else
    touch_test_portable(view, owner + k, partner + k, count - k, b, touches + k);
}
#endif

inline void touch_test(const PartnerView* view, const std::uint32_t* owner,
                       const std::uint32_t* partner, std::uint32_t count, const PeriodicBox& b,
                       std::uint32_t* touches) {
#if defined(__AVX512F__)
  touch_test_lanes<8>(view, owner, partner, count, b, touches);
#elif defined(__AVX2__)
  touch_test_lanes<4>(view, owner, partner, count, b, touches);
#else
  touch_test_portable(view, owner, partner, count, b, touches);
#endif
}

}  // namespace screendem
