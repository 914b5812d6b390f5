#pragma once
// Pass 2 of the pair kernel: the contacts of a compacted set of touching list entries, each
// result at the entry's position k in the output arrays, and each entry's updated spring.
//
// Two implementations with the same bits (pair_force is written once over the lane type): a
// portable loop that the compiler vectorises (it emulates each gather from the packed PartnerView
// with one scalar load per field and lane), and ones for AVX2 and AVX-512 that load each view as
// three 32-byte rows and transpose four or eight entries into lanes. Eight lanes pay most: the
// loop is bound by the latency of its chain of square roots and divisions, not by the loads.

#include <cstddef>
#include <cstdint>

#include "contact/pair_force.hpp"
#include "particles/particle_store.hpp"

namespace screendem {

// Where pass 2 reads and writes. The springs are read at the entries' list positions and written
// at k (the caller puts them back); partner torques only WithPartner.
struct EntryForceArrays {
  const double* damping;                    // per list entry
  const double *shear_x, *shear_y, *shear_z;  // per list entry
  double *fx, *fy, *fz, *tx, *ty, *tz, *ptx, *pty, *ptz, *ex, *ey, *ez, *excess, *sx, *sy, *sz;
};

// Entries entry[k], begin <= k < count.
template <bool Friction, bool Rolling, bool WithPartner>
inline void entry_forces_portable(const PartnerView* __restrict view,
                                  const std::uint32_t* __restrict owner,
                                  const std::uint32_t* __restrict partner,
                                  const std::uint32_t* __restrict entry, std::uint32_t begin,
                                  std::uint32_t count, const PairConstants& c,
                                  const EntryForceArrays& a) {
  const double* __restrict damping = a.damping;
  const double *__restrict shear_x = a.shear_x, *__restrict shear_y = a.shear_y,
               *__restrict shear_z = a.shear_z;
  double *__restrict fx = a.fx, *__restrict fy = a.fy, *__restrict fz = a.fz;
  double *__restrict tx = a.tx, *__restrict ty = a.ty, *__restrict tz = a.tz;
  double *__restrict ptx = a.ptx, *__restrict pty = a.pty, *__restrict ptz = a.ptz;
  double *__restrict ex = a.ex, *__restrict ey = a.ey, *__restrict ez = a.ez;
  double* __restrict excess = a.excess;
  double *__restrict osx = a.sx, *__restrict osy = a.sy, *__restrict osz = a.sz;
#pragma omp simd
  for (std::uint32_t k = begin; k < count; ++k) {
    const std::uint32_t e = entry[k];
    double sx = 0.0, sy = 0.0, sz = 0.0;
    if constexpr (Friction) sx = shear_x[e], sy = shear_y[e], sz = shear_z[e];
    const PairResult<double> r = pair_force<Friction, Rolling>(view[owner[e]], view[partner[e]],
                                                               damping[e], sx, sy, sz, c);
    fx[k] = r.fx, fy[k] = r.fy, fz[k] = r.fz;
    tx[k] = r.tx, ty[k] = r.ty, tz[k] = r.tz;
    ex[k] = r.ex, ey[k] = r.ey, ez[k] = r.ez;
    excess[k] = r.excess;
    if constexpr (WithPartner) ptx[k] = r.ptx, pty[k] = r.pty, ptz[k] = r.ptz;
    if constexpr (Friction) osx[k] = sx, osy[k] = sy, osz[k] = sz;
  }
}

#if defined(__AVX2__)
// The views of four particles as lanes.
[[gnu::always_inline]] inline PairSide<Double4> load_four_sides(const PartnerView* const view[4]) {
  static_assert(sizeof(PartnerView) == 96 && offsetof(PartnerView, vx) == 32 &&
                offsetof(PartnerView, wy) == 64);
  __m256d row[4], column[4];
  PairSide<Double4> s;
  for (int l = 0; l < 4; ++l) row[l] = _mm256_loadu_pd(&view[l]->x);
  transpose4(row, column);
  s.x = column[0], s.y = column[1], s.z = column[2], s.radius = column[3];
  for (int l = 0; l < 4; ++l) row[l] = _mm256_loadu_pd(&view[l]->vx);
  transpose4(row, column);
  s.vx = column[0], s.vy = column[1], s.vz = column[2], s.wx = column[3];
  for (int l = 0; l < 4; ++l) row[l] = _mm256_loadu_pd(&view[l]->wy);
  transpose4(row, column);
  s.wy = column[0], s.wz = column[1], s.inv_inertia = column[2];
  return s;
}

inline Double4 gather4(const double* v, const std::uint32_t e[4]) {
  return _mm256_setr_pd(v[e[0]], v[e[1]], v[e[2]], v[e[3]]);
}

template <bool Friction, bool Rolling, bool WithPartner>
inline void entry_forces_avx2(const PartnerView* __restrict view,
                              const std::uint32_t* __restrict owner,
                              const std::uint32_t* __restrict partner,
                              const std::uint32_t* __restrict entry, std::uint32_t count,
                              const PairConstants& c, const EntryForceArrays& a) {
  std::uint32_t k = 0;
  for (; k + 4 <= count; k += 4) {
    const std::uint32_t* e = entry + k;
    const PartnerView* const vi[4] = {&view[owner[e[0]]], &view[owner[e[1]]], &view[owner[e[2]]],
                                      &view[owner[e[3]]]};
    const PartnerView* const vj[4] = {&view[partner[e[0]]], &view[partner[e[1]]],
                                      &view[partner[e[2]]], &view[partner[e[3]]]};
    const PairSide<Double4> pi = load_four_sides(vi), pj = load_four_sides(vj);
    Double4 sx = {}, sy = {}, sz = {};
    if constexpr (Friction)
      sx = gather4(a.shear_x, e), sy = gather4(a.shear_y, e), sz = gather4(a.shear_z, e);
    const PairResult<Double4> r =
        pair_force<Friction, Rolling>(pi, pj, gather4(a.damping, e), sx, sy, sz, c);
    _mm256_storeu_pd(a.fx + k, r.fx), _mm256_storeu_pd(a.fy + k, r.fy);
    _mm256_storeu_pd(a.fz + k, r.fz);
    _mm256_storeu_pd(a.tx + k, r.tx), _mm256_storeu_pd(a.ty + k, r.ty);
    _mm256_storeu_pd(a.tz + k, r.tz);
    _mm256_storeu_pd(a.ex + k, r.ex), _mm256_storeu_pd(a.ey + k, r.ey);
    _mm256_storeu_pd(a.ez + k, r.ez);
    _mm256_storeu_pd(a.excess + k, r.excess);
    if constexpr (WithPartner) {
      _mm256_storeu_pd(a.ptx + k, r.ptx), _mm256_storeu_pd(a.pty + k, r.pty);
      _mm256_storeu_pd(a.ptz + k, r.ptz);
    }
    if constexpr (Friction) {
      _mm256_storeu_pd(a.sx + k, sx), _mm256_storeu_pd(a.sy + k, sy);
      _mm256_storeu_pd(a.sz + k, sz);
    }
  }
  entry_forces_portable<Friction, Rolling, WithPartner>(view, owner, partner, entry, k, count, c,
                                                        a);
}
#endif

#if defined(__AVX512F__)
// The views of eight particles as lanes.
[[gnu::always_inline]] inline PairSide<Double8> load_eight_sides(const PartnerView* const view[8]) {
  __m256d row[8];
  Double8 column[4];
  PairSide<Double8> s;
  for (int l = 0; l < 8; ++l) row[l] = _mm256_loadu_pd(&view[l]->x);
  transpose8x4(row, column);
  s.x = column[0], s.y = column[1], s.z = column[2], s.radius = column[3];
  for (int l = 0; l < 8; ++l) row[l] = _mm256_loadu_pd(&view[l]->vx);
  transpose8x4(row, column);
  s.vx = column[0], s.vy = column[1], s.vz = column[2], s.wx = column[3];
  for (int l = 0; l < 8; ++l) row[l] = _mm256_loadu_pd(&view[l]->wy);
  transpose8x4(row, column);
  s.wy = column[0], s.wz = column[1], s.inv_inertia = column[2];
  return s;
}

inline Double8 gather8(const double* v, const std::uint32_t e[8]) {
  return _mm512_setr_pd(v[e[0]], v[e[1]], v[e[2]], v[e[3]], v[e[4]], v[e[5]], v[e[6]], v[e[7]]);
}

// Eight entries at a time, the rest four at a time and one by one.
template <bool Friction, bool Rolling, bool WithPartner>
inline void entry_forces_avx512(const PartnerView* __restrict view,
                                const std::uint32_t* __restrict owner,
                                const std::uint32_t* __restrict partner,
                                const std::uint32_t* __restrict entry, std::uint32_t count,
                                const PairConstants& c, const EntryForceArrays& a) {
  std::uint32_t k = 0;
  for (; k + 8 <= count; k += 8) {
    const std::uint32_t* e = entry + k;
    const PartnerView* vi[8];
    const PartnerView* vj[8];
    for (int l = 0; l < 8; ++l) vi[l] = &view[owner[e[l]]], vj[l] = &view[partner[e[l]]];
    const PairSide<Double8> pi = load_eight_sides(vi), pj = load_eight_sides(vj);
    Double8 sx = {}, sy = {}, sz = {};
    if constexpr (Friction)
      sx = gather8(a.shear_x, e), sy = gather8(a.shear_y, e), sz = gather8(a.shear_z, e);
    const PairResult<Double8> r =
        pair_force<Friction, Rolling>(pi, pj, gather8(a.damping, e), sx, sy, sz, c);
    _mm512_storeu_pd(a.fx + k, r.fx), _mm512_storeu_pd(a.fy + k, r.fy);
    _mm512_storeu_pd(a.fz + k, r.fz);
    _mm512_storeu_pd(a.tx + k, r.tx), _mm512_storeu_pd(a.ty + k, r.ty);
    _mm512_storeu_pd(a.tz + k, r.tz);
    _mm512_storeu_pd(a.ex + k, r.ex), _mm512_storeu_pd(a.ey + k, r.ey);
    _mm512_storeu_pd(a.ez + k, r.ez);
    _mm512_storeu_pd(a.excess + k, r.excess);
    if constexpr (WithPartner) {
      _mm512_storeu_pd(a.ptx + k, r.ptx), _mm512_storeu_pd(a.pty + k, r.pty);
      _mm512_storeu_pd(a.ptz + k, r.ptz);
    }
    if constexpr (Friction) {
      _mm512_storeu_pd(a.sx + k, sx), _mm512_storeu_pd(a.sy + k, sy);
      _mm512_storeu_pd(a.sz + k, sz);
    }
  }
  const EntryForceArrays rest{a.damping, a.shear_x, a.shear_y, a.shear_z, a.fx + k, a.fy + k,
                              a.fz + k,  a.tx + k,  a.ty + k,  a.tz + k,  a.ptx + k, a.pty + k,
                              a.ptz + k, a.ex + k,  a.ey + k,  a.ez + k,  a.excess + k,
                              a.sx + k,  a.sy + k,  a.sz + k};
  entry_forces_avx2<Friction, Rolling, WithPartner>(view, owner, partner, entry + k, count - k, c,
                                                    rest);
}
#endif

template <bool Friction, bool Rolling, bool WithPartner>
inline void entry_forces(const PartnerView* view, const std::uint32_t* owner,
                         const std::uint32_t* partner, const std::uint32_t* entry,
                         std::uint32_t count, const PairConstants& c, const EntryForceArrays& a) {
#if defined(__AVX512F__)
  entry_forces_avx512<Friction, Rolling, WithPartner>(view, owner, partner, entry, count, c, a);
#elif defined(__AVX2__)
  entry_forces_avx2<Friction, Rolling, WithPartner>(view, owner, partner, entry, count, c, a);
#else
  entry_forces_portable<Friction, Rolling, WithPartner>(view, owner, partner, entry, 0, count, c,
                                                        a);
#endif
}

}  // namespace screendem
