#pragma once
// Particle-particle contacts of one particle against all partners in its list (PHYSICS.md §2):
// geometry once, then the normal spring-dashpot, the tangential spring and rolling resistance read it.
//
// Every expression is written so that swapping i and j negates it exactly in floating point
// (a - b = -(b - a), products of negated factors, commutative sums). Both sides of a pair therefore
// compute bit-identical, opposite forces without talking to each other, which is what makes the
// result independent of which rank owns which particle. The loop has no data-dependent branch: a
// list entry that does not touch contributes an exact zero.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "contact/contact_edges.hpp"
#include "contact/contact_law.hpp"
#include "contact/contact_sum.hpp"
#include "particles/neighbour_list.hpp"
#include "particles/particle_store.hpp"

namespace screendem {

struct PairConstants {
  ContactLaw law;
  double dt;
  std::array<double, 3> length;      // box lengths
  std::array<double, 3> inv_length;  // 1/L on periodic axes, else 0
};

// Per-entry results of one particle's partners, kept in L1 between the two passes below.
struct PairScratch {
  static constexpr std::size_t capacity = 256;  // partners of one particle, far above any packing
  alignas(64) double fx[capacity], fy[capacity], fz[capacity];
  alignas(64) double tx[capacity], ty[capacity], tz[capacity];
  alignas(64) double ex[capacity], ey[capacity], ez[capacity];
  alignas(64) double overlap_ratio[capacity];
};

// Pass 1 computes every entry independently (the loop vectorises: no branch, no reduction);
// pass 2 adds them up one by one in the list's order, the partners' global-id order.
template <bool Friction, bool Rolling>
inline void pair_contacts(std::uint32_t i, const ParticleStore& p, NeighbourList& list,
                          const PairConstants& c, ContactSum& sum) {
  thread_local PairScratch scratch;
  constexpr double tiny = 1e-300;
  const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
  const double vxi = p.pvx[i], vyi = p.pvy[i], vzi = p.pvz[i];
  const double wxi = p.pwx[i], wyi = p.pwy[i], wzi = p.pwz[i];
  const double inv_inertia_i = p.inv_inertia[i];
  const double kn = c.law.normal_stiffness, kt = c.law.tangential_stiffness, mu = c.law.friction;
  const double mu_roll = c.law.rolling_friction, dt = c.dt;
  const double lx = c.length[0], ly = c.length[1], lz = c.length[2];
  const double ilx = c.inv_length[0], ily = c.inv_length[1], ilz = c.inv_length[2];
  const std::uint32_t begin = list.offset[i];
  const std::size_t count = list.offset[i + 1] - begin;
  if (count > PairScratch::capacity) throw std::length_error("more than 256 partners within the skin");
  const std::uint32_t* __restrict partner = list.partner.data() + begin;
  const double* __restrict damping = list.damping.data() + begin;
  double* __restrict shear_x = list.shear_x.data() + begin;
  double* __restrict shear_y = list.shear_y.data() + begin;
  double* __restrict shear_z = list.shear_z.data() + begin;
  const PartnerView* __restrict view = p.view.data();
  PairScratch& o = scratch;

#pragma omp simd
  for (std::size_t k = 0; k < count; ++k) {
    const PartnerView& pj = view[partner[k]];
    double dx = xi - pj.x, dy = yi - pj.y, dz = zi - pj.z;
    // minimum image (round half to even is odd-symmetric, like the rest)
    dx -= lx * std::nearbyint(dx * ilx);
    dy -= ly * std::nearbyint(dy * ily);
    dz -= lz * std::nearbyint(dz * ilz);
    const double rj = pj.radius;
    const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double overlap = (ri + rj) - dist;
    const bool touching = overlap > 0.0;
    const double inv_dist = 1.0 / dist;
    const double nx = dx * inv_dist, ny = dy * inv_dist, nz = dz * inv_dist;
    // lever arms to the contact point, a = r - overlap/2
    const double ai = ri - 0.5 * overlap, aj = rj - 0.5 * overlap;
    const double wxj = pj.wx, wyj = pj.wy, wzj = pj.wz;
    // relative velocity at the contact point: (v_i - v_j) - (a_i w_i x n + a_j w_j x n)
    const double rx = (vxi - pj.vx) - (ai * (wyi * nz - wzi * ny) + aj * (wyj * nz - wzj * ny));
    const double ry = (vyi - pj.vy) - (ai * (wzi * nx - wxi * nz) + aj * (wzj * nx - wxj * nz));
    const double rz = (vzi - pj.vz) - (ai * (wxi * ny - wyi * nx) + aj * (wxj * ny - wyj * nx));
    const double vn = rx * nx + ry * ny + rz * nz;
    // normal: unclamped spring-dashpot
    const double spring = kn * overlap;
    const double fn = spring - damping[k] * vn;
    const double edge = contact_edge_correction(overlap, vn, spring, damping[k], dt);
    double cx = fn * nx, cy = fn * ny, cz = fn * nz;
    double mx = 0.0, my = 0.0, mz = 0.0;
    if constexpr (Friction) {
      // the spring is first turned into the current tangent plane, keeping its length
      double sx = shear_x[k], sy = shear_y[k], sz = shear_z[k];
      const double along = sx * nx + sy * ny + sz * nz;
      const double length2 = sx * sx + sy * sy + sz * sz;
      sx -= along * nx, sy -= along * ny, sz -= along * nz;
      const double keep = std::sqrt(length2 / std::max(sx * sx + sy * sy + sz * sz, tiny));
      sx *= keep, sy *= keep, sz *= keep;
      sx += (rx - vn * nx) * dt, sy += (ry - vn * ny) * dt, sz += (rz - vn * nz) * dt;
      double ftx = -kt * sx, fty = -kt * sy, ftz = -kt * sz;
      // Coulomb: slide back to |F_t| = mu |F_n|
      const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
      const double limit = mu * std::fabs(fn);
      const double scale = ft2 > limit * limit ? limit / std::sqrt(ft2) : 1.0;
      sx *= scale, sy *= scale, sz *= scale;
      ftx *= scale, fty *= scale, ftz *= scale;
      shear_x[k] = touching ? sx : 0.0;
      shear_y[k] = touching ? sy : 0.0;
      shear_z[k] = touching ? sz : 0.0;
      cx += ftx, cy += fty, cz += ftz;
      // M_i = (-a_i n) x F_t
      mx = -(ai * (ny * ftz - nz * fty));
      my = -(ai * (nz * ftx - nx * ftz));
      mz = -(ai * (nx * fty - ny * ftx));
    }
    if constexpr (Rolling) {
      // constant torque against the rolling part of w_i - w_j, at most what stops it in one step
      double ux = wxi - wxj, uy = wyi - wyj, uz = wzi - wzj;
      const double along = ux * nx + uy * ny + uz * nz;
      ux -= along * nx, uy -= along * ny, uz -= along * nz;
      const double speed = std::sqrt(ux * ux + uy * uy + uz * uz);
      const double r_eff = ri * rj / (ri + rj);
      const double stop = speed / ((inv_inertia_i + pj.inv_inertia) * dt + tiny);
      const double torque = std::min(mu_roll * r_eff * std::fabs(fn), stop);
      const double factor = -torque / std::max(speed, tiny);
      mx += factor * ux, my += factor * uy, mz += factor * uz;
    }
    o.fx[k] = touching ? cx : 0.0, o.fy[k] = touching ? cy : 0.0, o.fz[k] = touching ? cz : 0.0;
    o.tx[k] = touching ? mx : 0.0, o.ty[k] = touching ? my : 0.0, o.tz[k] = touching ? mz : 0.0;
    o.ex[k] = touching ? edge * nx : 0.0, o.ey[k] = touching ? edge * ny : 0.0;
    o.ez[k] = touching ? edge * nz : 0.0;
    o.overlap_ratio[k] = touching ? overlap / std::min(ri, rj) : 0.0;
  }

  double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0, ex = 0.0, ey = 0.0, ez = 0.0;
  double worst = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    fx += o.fx[k], fy += o.fy[k], fz += o.fz[k];
    if constexpr (Friction || Rolling) tx += o.tx[k], ty += o.ty[k], tz += o.tz[k];
    ex += o.ex[k], ey += o.ey[k], ez += o.ez[k];
    worst = std::max(worst, o.overlap_ratio[k]);
  }
  sum.fx += fx, sum.fy += fy, sum.fz += fz;
  sum.tx += tx, sum.ty += ty, sum.tz += tz;
  sum.ex += ex, sum.ey += ey, sum.ez += ez;
  sum.worst_overlap = std::max(sum.worst_overlap, worst);
}

}  // namespace screendem
