#pragma once
// Velocity Verlet for spheres (PHYSICS.md §1), as simple loops over the arrays that vectorise. They
// run over the particles this rank owns, [first_owned, size()). `omp simd` because GCC does not
// take the __restrict of local pointers at its word: with more arrays than its alias-check limit it
// left these loops scalar. Element-wise, without contraction: the same bits as the scalar loop.

#include <cmath>
#include <cstddef>

#include "solver/particles/particle_store.hpp"

namespace screendem {

// First half: v += a dt/2, x += v dt, and the velocities predicted at the end of the step
// (v + a dt/2 with the old a), which the dashpot and the friction spring see. The new position and
// the predicted velocities go into the partner view too (the predicted ones live only there).
// Clumps: the store holds bodies (its members' inverse mass is 0); without, every inverse mass is
// 1 / mass (kick_drift chooses).
template <bool Clumps>
void kick_drift_of(ParticleStore& p, double dt, double gx, double gy, double gz) {
  const double half = 0.5 * dt;
  const std::size_t first = p.first_owned, n = p.size();
  PartnerView* __restrict view = p.view.data();
  {
    double* __restrict x = p.x.data(), * __restrict y = p.y.data(), * __restrict z = p.z.data();
    double* __restrict vx = p.vx.data(), * __restrict vy = p.vy.data(), * __restrict vz = p.vz.data();
    const double* __restrict fx = p.fx.data(), * __restrict fy = p.fy.data(), * __restrict fz = p.fz.data();
    const double* __restrict mass = p.mass.data();
    const std::int32_t* __restrict body = p.body.data();
#pragma omp simd
    for (std::size_t i = first; i < n; ++i) {
      const double inv_mass = inverse_mass(mass[i], Clumps ? body[i] : 0);
      const double ax = fx[i] * inv_mass + gx, ay = fy[i] * inv_mass + gy,
                   az = fz[i] * inv_mass + gz;
      vx[i] += half * ax, vy[i] += half * ay, vz[i] += half * az;
      x[i] += dt * vx[i], y[i] += dt * vy[i], z[i] += dt * vz[i];
      view[i].x = x[i], view[i].y = y[i], view[i].z = z[i];
      view[i].vx = vx[i] + half * ax, view[i].vy = vy[i] + half * ay,
      view[i].vz = vz[i] + half * az;
    }
  }
  double* __restrict wx = p.wx.data(), * __restrict wy = p.wy.data(), * __restrict wz = p.wz.data();
  const double* __restrict tx = p.tx.data(), * __restrict ty = p.ty.data(), * __restrict tz = p.tz.data();
  const double* __restrict inv_inertia = p.inv_inertia.data();
#pragma omp simd
  for (std::size_t i = first; i < n; ++i) {
    const double bx = tx[i] * inv_inertia[i], by = ty[i] * inv_inertia[i],
                 bz = tz[i] * inv_inertia[i];
    wx[i] += half * bx, wy[i] += half * by, wz[i] += half * bz;
    view[i].wx = wx[i] + half * bx, view[i].wy = wy[i] + half * by, view[i].wz = wz[i] + half * bz;
  }
}

inline void kick_drift(ParticleStore& p, double dt, double gx, double gy, double gz) {
  p.columns().clumps ? kick_drift_of<true>(p, dt, gx, gy, gz)
                     : kick_drift_of<false>(p, dt, gx, gy, gz);
}

// Second half of particles first .. last-1, whose forces are final: v += a dt/2 with the new
// forces plus the contact-edge correction (e, from particle first on), which acts in this half
// only. Clumps as in kick_drift_of.
template <bool Clumps>
void kick_of(ParticleStore& p, std::size_t first, std::size_t last, const double* __restrict ex,
             const double* __restrict ey, const double* __restrict ez, double dt, double gx,
             double gy, double gz) {
  const double half = 0.5 * dt;
  const std::size_t n = last - first;
  const auto at = [first](auto& a) { return a.data() + first; };
  double* __restrict vx = at(p.vx), * __restrict vy = at(p.vy), * __restrict vz = at(p.vz);
  double* __restrict wx = at(p.wx), * __restrict wy = at(p.wy), * __restrict wz = at(p.wz);
  const double* __restrict fx = at(p.fx), * __restrict fy = at(p.fy), * __restrict fz = at(p.fz);
  const double* __restrict tx = at(p.tx), * __restrict ty = at(p.ty), * __restrict tz = at(p.tz);
  const double* __restrict mass = at(p.mass), * __restrict inv_inertia = at(p.inv_inertia);
  const std::int32_t* __restrict body = Clumps ? at(p.body) : nullptr;  // (no offset to null)
#pragma omp simd
  for (std::size_t k = 0; k < n; ++k) {
    const double inv_mass = inverse_mass(mass[k], Clumps ? body[k] : 0);
    vx[k] += half * ((fx[k] + ex[k]) * inv_mass + gx);
    vy[k] += half * ((fy[k] + ey[k]) * inv_mass + gy);
    vz[k] += half * ((fz[k] + ez[k]) * inv_mass + gz);
    wx[k] += half * tx[k] * inv_inertia[k];
    wy[k] += half * ty[k] * inv_inertia[k];
    wz[k] += half * tz[k] * inv_inertia[k];
  }
}

inline void kick(ParticleStore& p, std::size_t first, std::size_t last, const double* ex,
                 const double* ey, const double* ez, double dt, double gx, double gy, double gz) {
  p.columns().clumps ? kick_of<true>(p, first, last, ex, ey, ez, dt, gx, gy, gz)
                     : kick_of<false>(p, first, last, ex, ey, ez, dt, gx, gy, gz);
}

// Inside the box given as lower/upper (+-infinity on periodic axes).
inline bool inside_box(double x, double y, double z, const double lower[3], const double upper[3]) {
  return !((x < lower[0]) | (x > upper[0]) | (y < lower[1]) | (y > upper[1]) | (z < lower[2]) |
           (z > upper[2]));
}

// What the state looks like after the drift: anyone beyond half the skin since the last rebuild,
// outside the box (lower/upper: +-infinity on periodic axes), or not finite.
struct DriftCheck {
  bool moved_far = false, outside = false, not_finite = false;
};

inline DriftCheck check_drift(const ParticleStore& p, double rebuild_distance2,
                              const double lower[3], const double upper[3]) {
  const std::size_t first = p.first_owned, n = p.size();
  const double* __restrict x = p.x.data(), * __restrict y = p.y.data(), * __restrict z = p.z.data();
  const double *__restrict rx = p.ref_x.data(), *__restrict ry = p.ref_y.data(),
               *__restrict rz = p.ref_z.data();
  int moved_far = 0, outside = 0, not_finite = 0;  // int flags: or-reductions that vectorise
  for (std::size_t i = first; i < n; ++i) {
    const double dx = x[i] - rx[i], dy = y[i] - ry[i], dz = z[i] - rz[i];
    moved_far |= dx * dx + dy * dy + dz * dz > rebuild_distance2;
    outside |= !inside_box(x[i], y[i], z[i], lower, upper);
    // finite coordinates differ by less than infinity from themselves: NaN and inf fail
    not_finite |= !(std::fabs(x[i] + y[i] + z[i]) < INFINITY);
  }
  return {moved_far != 0, outside != 0, not_finite != 0};
}

// A particle's entry time onto the top deck, the time its centre first crosses deck-frame x = 0
// (on_top: it is on that deck; a lower deck is entered when its particle arrives,
// deck_levels.cpp), and where along its deck (s) its centre last went below it (h < 0: where it
// passed, if it does).
inline void note_entry_and_crossing(bool on_top, double x, double s, double h, double t,
                                    double& entry, double& cross) {
  entry = on_top & (entry != entry) & (x >= 0.0) ? t : entry;  // entry != entry: NaN, not entered
  cross = h < 0.0 ? (cross != cross ? s : cross) : NAN;
}

// Screen scenes of one flat deck, after the drift: note_entry_and_crossing for every particle.
inline void track_deck_crossings(ParticleStore& p, double t, double shift_x, double shift_z) {
  const std::size_t first = p.first_owned, n = p.size();
  const double* __restrict x = p.x.data(), * __restrict z = p.z.data();
  double* __restrict entry = p.entry_time.data(), * __restrict cross = p.cross_x.data();
#pragma omp simd
  for (std::size_t i = first; i < n; ++i) {
    const double xd = x[i] - shift_x;
    note_entry_and_crossing(true, xd, xd, z[i] - shift_z, t, entry[i], cross[i]);
  }
}

}  // namespace screendem
