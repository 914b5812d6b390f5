#pragma once
// One particle-particle contact (PHYSICS.md §2): geometry once, then the normal spring-dashpot,
// the tangential spring and rolling resistance read it. Written once over a lane type T: double
// (one contact), or four contacts at once with AVX2 (see lanes.hpp); the same operations in the
// same order either way, so both give the same bits.
//
// Every expression is written so that swapping i and j negates it exactly in floating point
// (a - b = -(b - a), products of negated factors, commutative sums). Both sides of a pair therefore
// compute bit-identical, opposite forces without talking to each other, which is what makes the
// result independent of which rank owns which particle, and lets one side of a pair compute it for
// both. There is no data-dependent branch.

#include "solver/contact/contact_edges.hpp"
#include "solver/contact/contact_law.hpp"
#include "solver/contact/hertz_mindlin.hpp"
#include "solver/contact/lanes.hpp"
#include "solver/contact/linear_spring_dashpot.hpp"
#include "solver/contact/pair_laws.hpp"
#include "solver/contact/touch_test.hpp"

namespace screendem {

struct PairConstants {
  ContactLaw law;
  double dt;
  PeriodicBox box;  // the minimum image
  // particles of several materials whose pairs meet by different laws: each entry's law from its
  // two materials (pair_contact.hpp computes each law's entries with law set to it); else null
  const PairLaws* laws = nullptr;
  // law's dashpot per sqrt(m*) (damping_per_sqrt_mass in contact_law.hpp; set with law), and
  // with several laws each one's, by the law's index in laws (set up once per run)
  double damping_per_sqrt_mass = 0.0;
  const double* law_damping = nullptr;
};

// gamma_n of a pair (per sqrt(a) for Hertz): the law's damping per sqrt(m*) times sqrt(m*),
// m* = m_i m_j / (m_i + m_j) from the masses in the two views, symmetric in i and j. Computed per
// contact rather than kept per list entry (8 B each): a division and a square root, on lanes that
// already hold the masses, cost no more than the entry's load (README, Memory).
template <class T>
[[gnu::always_inline]] inline T pair_damping(T mi, T mj, const PairConstants& c) {
  return c.damping_per_sqrt_mass * sqrt_of(mi * mj / (mi + mj));
}

// What one side of a pair reads of a particle (PartnerView has these fields, for T = double).
template <class T>
struct PairSide {
  T x, y, z, radius, vx, vy, vz, wx, wy, wz, inv_inertia, contact_mass;
};

// A contact's results, zero where the spheres do not touch.
template <class T>
struct PairResult {
  T fx, fy, fz;     // force on i
  T tx, ty, tz;     // torque on i
  T ptx, pty, ptz;  // torque on j (the force on j is -f)
  T ex, ey, ez;     // contact-edge correction on i (see contact_edges.hpp)
  T excess;         // overlap minus half the smaller radius (> 0: runaway), -1 if not touching
};

// The contact of i with j by the linear law, or Hertz-Mindlin's (Hertz); the spring (sx, sy, sz),
// kept from the step before, is updated (and released where they do not touch).
template <bool Friction, bool Rolling, bool Hertz = false, class T, class Side>
[[gnu::always_inline]] inline PairResult<T> pair_force(const Side& pi, const Side& pj, T damping,
                                                       T& sx, T& sy, T& sz,
                                                       const PairConstants& c) {
  const double mu = c.law.friction;
  const double mu_roll = c.law.rolling_friction, dt = c.dt;
  const T zero = splat<T>(0.0);
  T dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
  minimum_image(dx, dy, dz, c.box);
  const T ri = pi.radius, rj = pj.radius;
  const T dist = sqrt_of(dx * dx + dy * dy + dz * dz);
  const T overlap = (ri + rj) - dist;
  const auto touching = overlap > 0.0;
  const T inv_dist = 1.0 / dist;
  const T nx = dx * inv_dist, ny = dy * inv_dist, nz = dz * inv_dist;
  // lever arms to the contact point, a = r - overlap/2
  const T ai = ri - 0.5 * overlap, aj = rj - 0.5 * overlap;
  const T wxi = pi.wx, wyi = pi.wy, wzi = pi.wz, wxj = pj.wx, wyj = pj.wy, wzj = pj.wz;
  // relative velocity at the contact point: (v_i - v_j) - (a_i w_i x n + a_j w_j x n)
  const T rx = (pi.vx - pj.vx) - (ai * (wyi * nz - wzi * ny) + aj * (wyj * nz - wzj * ny));
  const T ry = (pi.vy - pj.vy) - (ai * (wzi * nx - wxi * nz) + aj * (wzj * nx - wxj * nz));
  const T rz = (pi.vz - pj.vz) - (ai * (wxi * ny - wyi * nx) + aj * (wxj * ny - wyj * nx));
  const T vn = rx * nx + ry * ny + rz * nz;
  const auto law = [&] {
    if constexpr (Hertz)  // R* = r_i r_j / (r_i + r_j), symmetric in i and j
      return hertz_normal(overlap, vn, damping, ri * rj / (ri + rj), c.law, dt);
    else
      return linear_normal(overlap, vn, damping, c.law, dt);
  }();
  const auto& normal = law.normal;
  const T spring = normal.spring, fn = normal.force, share = normal.share, edge = normal.edge;
  const auto at_edge = normal.at_edge;
  T cx = fn * nx, cy = fn * ny, cz = fn * nz;
  T mx = zero, my = zero, mz = zero, pmx = zero, pmy = zero, pmz = zero;
  if constexpr (Friction) {
    T ftx, fty, ftz;
    tangential_spring(sx, sy, sz, nx, ny, nz, rx - vn * nx, ry - vn * ny, rz - vn * nz,
                      law.tangential_stiffness, mu, law.stiffness, fn, spring, at_edge, share, vn,
                      dt, ftx, fty, ftz, Hertz ? hertz_edges : linear_edges);
    sx = select(touching, sx, zero), sy = select(touching, sy, zero);
    sz = select(touching, sz, zero);
    cx += ftx, cy += fty, cz += ftz;
    // M_i = (-a_i n) x F_t
    mx = -(ai * (ny * ftz - nz * fty));
    my = -(ai * (nz * ftx - nx * ftz));
    mz = -(ai * (nx * fty - ny * ftx));
    // and on j, (-a_j (-n)) x (-F_t) = -(a_j n x F_t)
    pmx = -(aj * (ny * ftz - nz * fty));
    pmy = -(aj * (nz * ftx - nx * ftz));
    pmz = -(aj * (nx * fty - ny * ftx));
  }
  if constexpr (Rolling) {
    T rmx = zero, rmy = zero, rmz = zero;
    rolling_torque(wxi - wxj, wyi - wyj, wzi - wzj, nx, ny, nz,
                   mu_roll * (ri * rj / (ri + rj)) * abs_of(fn), pi.inv_inertia + pj.inv_inertia,
                   dt, rmx, rmy, rmz);
    mx += rmx, my += rmy, mz += rmz;
    pmx -= rmx, pmy -= rmy, pmz -= rmz;  // the rolling torque is antisymmetric
  }
  PairResult<T> r;
  r.fx = select(touching, cx, zero), r.fy = select(touching, cy, zero);
  r.fz = select(touching, cz, zero);
  r.tx = select(touching, mx, zero), r.ty = select(touching, my, zero);
  r.tz = select(touching, mz, zero);
  r.ptx = select(touching, pmx, zero), r.pty = select(touching, pmy, zero);
  r.ptz = select(touching, pmz, zero);
  r.ex = select(touching, edge * nx, zero), r.ey = select(touching, edge * ny, zero);
  r.ez = select(touching, edge * nz, zero);
  r.excess = select(touching, overlap - 0.5 * min_of(ri, rj), splat<T>(-1.0));
  return r;
}

}  // namespace screendem
