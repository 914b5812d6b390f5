#pragma once
// Pass 2 of the pair kernel: the contacts of a compacted set of touching list entries, each
// result at the entry's position k in the output arrays, and each entry's updated spring.
//
// Implementations with the same bits (pair_force is written once over the lane type): a portable
// loop that the compiler vectorises (it emulates each gather from the packed PartnerView with one
// scalar load per field and lane), and one over four (AVX2) or eight (AVX-512) lanes that loads
// each view as three 32-byte rows and transposes them into lanes. On the resting bed eight
// lanes took 0.70 of the compiler's loop's time and four 0.94 (bench_contact_kernel
// entry_forces/*); two interleaved groups of eight gained nothing more.

#include <cstddef>
#include <cstdint>

#include "solver/contact/pair_force.hpp"
#include "solver/particles/neighbour_list.hpp"
#include "solver/particles/particle_store.hpp"

namespace screendem {

// Where pass 2 reads and writes. Each entry reads its pair's spring (pair: per entry, as the
// entry indices count; the springs per pair, as the list keeps them, reads_negated) and writes it
// as it sees it at k (the caller puts them back); partner torques only WithPartner.
struct EntryForceArrays {
  const std::uint32_t* pair;
  const double *shear_x, *shear_y, *shear_z;
  double *fx, *fy, *fz, *tx, *ty, *tz, *ptx, *pty, *ptz, *ex, *ey, *ez, *excess, *sx, *sy, *sz;
  // the same, with the outputs from position k on
  EntryForceArrays from(std::uint32_t k) const {
    return {pair,    shear_x, shear_y, shear_z, fx + k, fy + k, fz + k,     tx + k, ty + k, tz + k,
            ptx + k, pty + k, ptz + k, ex + k,  ey + k, ez + k, excess + k, sx + k, sy + k, sz + k};
  }
};

// Entries entry[k], begin <= k < count.
template <bool Friction, bool Rolling, bool WithPartner, bool Hertz = false>
inline void entry_forces_portable(const PartnerView* __restrict view,
                                  const std::uint32_t* __restrict owner,
                                  const std::uint32_t* __restrict partner,
                                  const std::uint32_t* __restrict entry, std::uint32_t begin,
                                  std::uint32_t count, const PairConstants& c,
                                  const EntryForceArrays& a) {
  const std::uint32_t* __restrict pair = a.pair;
  const double* __restrict shear_x = a.shear_x, * __restrict shear_y = a.shear_y, * __restrict shear_z = a.shear_z;
  double* __restrict fx = a.fx, * __restrict fy = a.fy, * __restrict fz = a.fz;
  double* __restrict tx = a.tx, * __restrict ty = a.ty, * __restrict tz = a.tz;
  double* __restrict ptx = a.ptx, * __restrict pty = a.pty, * __restrict ptz = a.ptz;
  double* __restrict ex = a.ex, * __restrict ey = a.ey, * __restrict ez = a.ez;
  double* __restrict excess = a.excess;
  double* __restrict osx = a.sx, * __restrict osy = a.sy, * __restrict osz = a.sz;
#pragma omp simd
  for (std::uint32_t k = begin; k < count; ++k) {
    const std::uint32_t e = entry[k];
    double sx = 0.0, sy = 0.0, sz = 0.0;
    if constexpr (Friction) {
      const std::uint32_t q = pair[e];
      const bool negated = reads_negated(owner[e], partner[e]);
      sx = as_seen(shear_x[q], negated);
      sy = as_seen(shear_y[q], negated);
      sz = as_seen(shear_z[q], negated);
    }
    const PartnerView &vi = view[owner[e]], &vj = view[partner[e]];
    const PairResult<double> r = pair_force<Friction, Rolling, Hertz>(
        vi, vj, pair_damping(vi.contact_mass, vj.contact_mass, c), sx, sy, sz, c);
    fx[k] = r.fx, fy[k] = r.fy, fz[k] = r.fz;
    tx[k] = r.tx, ty[k] = r.ty, tz[k] = r.tz;
    ex[k] = r.ex, ey[k] = r.ey, ez[k] = r.ez;
    excess[k] = r.excess;
    if constexpr (WithPartner) ptx[k] = r.ptx, pty[k] = r.pty, ptz[k] = r.ptz;
    if constexpr (Friction) osx[k] = sx, osy[k] = sy, osz[k] = sz;
  }
}

#if defined(__AVX2__)
// The views of W particles as lanes.
template <int W>
[[gnu::always_inline]] inline PairSide<Lanes<W>> load_sides(const PartnerView* const (&view)[W]) {
  static_assert(sizeof(PartnerView) == 96 && offsetof(PartnerView, vx) == 32 &&
                offsetof(PartnerView, wy) == 64);
  __m256d row[W];
  Lanes<W> column[4];
  PairSide<Lanes<W>> s;
  for (int l = 0; l < W; ++l) row[l] = _mm256_loadu_pd(&view[l]->x);
  transpose_rows(row, column);
  s.x = column[0], s.y = column[1], s.z = column[2], s.radius = column[3];
  for (int l = 0; l < W; ++l) row[l] = _mm256_loadu_pd(&view[l]->vx);
  transpose_rows(row, column);
  s.vx = column[0], s.vy = column[1], s.vz = column[2], s.wx = column[3];
  for (int l = 0; l < W; ++l) row[l] = _mm256_loadu_pd(&view[l]->wy);
  transpose_rows(row, column);
  s.wy = column[0], s.wz = column[1], s.inv_inertia = column[2], s.contact_mass = column[3];
  return s;
}

// The springs of W entries as each sees them (as_seen, in lanes).
template <int W>
[[gnu::always_inline]] inline void gather_springs(const EntryForceArrays& a,
                                                  const std::uint32_t* owner,
                                                  const std::uint32_t* partner,
                                                  const std::uint32_t* e, Lanes<W>& sx,
                                                  Lanes<W>& sy, Lanes<W>& sz) {
  std::uint32_t q[W], negated[W];
  for (int l = 0; l < W; ++l)
    q[l] = a.pair[e[l]], negated[l] = reads_negated(owner[e[l]], partner[e[l]]);
  const Lanes<W> b = gather_lanes<W>(seen_base, negated), m = gather_lanes<W>(seen_sign, negated);
  sx = b + m * gather_lanes<W>(a.shear_x, q);
  sy = b + m * gather_lanes<W>(a.shear_y, q);
  sz = b + m * gather_lanes<W>(a.shear_z, q);
}

// W entries at a time (W = 4 with AVX2, 8 with AVX-512), the rest four at a time and one by one.
template <int W, bool Friction, bool Rolling, bool WithPartner, bool Hertz = false>
inline void entry_forces_lanes(const PartnerView* __restrict view,
                               const std::uint32_t* __restrict owner,
                               const std::uint32_t* __restrict partner,
                               const std::uint32_t* __restrict entry, std::uint32_t count,
                               const PairConstants& c, const EntryForceArrays& a) {
  using Lane = Lanes<W>;
  std::uint32_t k = 0;
  for (; k + W <= count; k += W) {
    const std::uint32_t* e = entry + k;
    const PartnerView* vi[W];
    const PartnerView* vj[W];
    for (int l = 0; l < W; ++l) vi[l] = &view[owner[e[l]]], vj[l] = &view[partner[e[l]]];
    const PairSide<Lane> pi = load_sides<W>(vi), pj = load_sides<W>(vj);
    Lane sx = {}, sy = {}, sz = {};
    if constexpr (Friction) gather_springs<W>(a, owner, partner, e, sx, sy, sz);
    const PairResult<Lane> r = pair_force<Friction, Rolling, Hertz>(
        pi, pj, pair_damping(pi.contact_mass, pj.contact_mass, c), sx, sy, sz, c);
    store_lanes(a.fx + k, r.fx), store_lanes(a.fy + k, r.fy), store_lanes(a.fz + k, r.fz);
    store_lanes(a.tx + k, r.tx), store_lanes(a.ty + k, r.ty), store_lanes(a.tz + k, r.tz);
    store_lanes(a.ex + k, r.ex), store_lanes(a.ey + k, r.ey), store_lanes(a.ez + k, r.ez);
    store_lanes(a.excess + k, r.excess);
    if constexpr (WithPartner)
      store_lanes(a.ptx + k, r.ptx), store_lanes(a.pty + k, r.pty), store_lanes(a.ptz + k, r.ptz);
    if constexpr (Friction)
      store_lanes(a.sx + k, sx), store_lanes(a.sy + k, sy), store_lanes(a.sz + k, sz);
  }
  if constexpr (W > 4) {
    entry_forces_lanes<4, Friction, Rolling, WithPartner, Hertz>(view, owner, partner, entry + k,
                                                                 count - k, c, a.from(k));
  } else {
    entry_forces_portable<Friction, Rolling, WithPartner, Hertz>(view, owner, partner, entry, k,
                                                                 count, c, a);
  }
}
#endif

template <bool Friction, bool Rolling, bool WithPartner, bool Hertz = false>
inline void entry_forces(const PartnerView* view, const std::uint32_t* owner,
                         const std::uint32_t* partner, const std::uint32_t* entry,
                         std::uint32_t count, const PairConstants& c, const EntryForceArrays& a) {
#if defined(__AVX512F__)
  entry_forces_lanes<8, Friction, Rolling, WithPartner, Hertz>(view, owner, partner, entry, count,
                                                               c, a);
#elif defined(__AVX2__)
  entry_forces_lanes<4, Friction, Rolling, WithPartner, Hertz>(view, owner, partner, entry, count,
                                                               c, a);
#else
  entry_forces_portable<Friction, Rolling, WithPartner, Hertz>(view, owner, partner, entry, 0,
                                                               count, c, a);
#endif
}

}  // namespace screendem
