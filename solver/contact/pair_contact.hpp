#pragma once
// Particle-particle contacts (PHYSICS.md §2): geometry once, then the normal spring-dashpot, the
// tangential spring and rolling resistance read it.
//
// Every expression in pair_entry is written so that swapping i and j negates it exactly in floating
// point (a - b = -(b - a), products of negated factors, commutative sums): the pair's two sides get
// bit-identical, opposite forces whichever side computes them. Here each pair is computed once, by
// its upper entry (see NeighbourList), and the other side reads the result negated - the same bits
// it would have computed itself. Each particle then adds its partners' results one by one in its
// list's order, the partners' global-id order, so the sums do not depend on storage order or on
// which rank owns which particle (DESIGN.md §3).

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <vector>

#include "contact/contact_edges.hpp"
#include "contact/contact_law.hpp"
#include "contact/contact_sum.hpp"
#include "contact/force_parts.hpp"
#include "particles/neighbour_list.hpp"
#include "particles/particle_store.hpp"

namespace screendem {

struct PairConstants {
  ContactLaw law;
  double dt;
  std::array<double, 3> length;      // box lengths
  std::array<double, 3> inv_length;  // 1/L on periodic axes, else 0
};

// What one pair computation gives, from the computing (owner's) side.
struct PairEntryResult {
  double fx, fy, fz;     // force on the owner, N
  double cx, cy, cz;     // n x F_t; the torque on a side is -(a (n x F_t)), a = r - overlap/2
  double rx, ry, rz;     // rolling torque on the owner, N m
  double ex, ey, ez;     // contact-edge correction force on the owner, N
  double overlap;        // m (0 when not touching)
  double excess;         // overlap - half the smaller radius (> 0: runaway)
  double pad[2];         // a row is two cache lines
};

// One pair from pi's side, given its dashpot coefficient and its spring (updated in place).
template <bool Friction, bool Rolling>
inline PairEntryResult pair_entry(const PartnerView& pi, const PartnerView& pj, double damping,
                                  double& shear_x, double& shear_y, double& shear_z,
                                  const PairConstants& c) {
  const double kn = c.law.normal_stiffness, dt = c.dt;
  double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
  // minimum image (round half to even is odd-symmetric, like everything below)
  dx -= c.length[0] * std::nearbyint(dx * c.inv_length[0]);
  dy -= c.length[1] * std::nearbyint(dy * c.inv_length[1]);
  dz -= c.length[2] * std::nearbyint(dz * c.inv_length[2]);
  const double ri = pi.radius, rj = pj.radius;
  const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
  const double overlap = (ri + rj) - dist;
  const bool touching = overlap > 0.0;
  const double inv_dist = 1.0 / dist;
  const double nx = dx * inv_dist, ny = dy * inv_dist, nz = dz * inv_dist;
  // lever arms to the contact point, a = r - overlap/2
  const double ai = ri - 0.5 * overlap, aj = rj - 0.5 * overlap;
  const double wxi = pi.wx, wyi = pi.wy, wzi = pi.wz, wxj = pj.wx, wyj = pj.wy, wzj = pj.wz;
  // relative velocity at the contact point: (v_i - v_j) - (a_i w_i x n + a_j w_j x n)
  const double ux = (pi.vx - pj.vx) - (ai * (wyi * nz - wzi * ny) + aj * (wyj * nz - wzj * ny));
  const double uy = (pi.vy - pj.vy) - (ai * (wzi * nx - wxi * nz) + aj * (wzj * nx - wxj * nz));
  const double uz = (pi.vz - pj.vz) - (ai * (wxi * ny - wyi * nx) + aj * (wxj * ny - wyj * nx));
  const double vn = ux * nx + uy * ny + uz * nz;
  // normal: unclamped spring-dashpot
  const double spring = kn * overlap;
  const double fn = spring - damping * vn;
  const double edge = contact_edge_correction(overlap, vn, spring, damping, dt);
  double fx = fn * nx, fy = fn * ny, fz = fn * nz;
  double cx = 0.0, cy = 0.0, cz = 0.0, rx = 0.0, ry = 0.0, rz = 0.0;
  if constexpr (Friction) {
    double sx = shear_x, sy = shear_y, sz = shear_z, ftx, fty, ftz;
    tangential_spring(sx, sy, sz, nx, ny, nz, ux - vn * nx, uy - vn * ny, uz - vn * nz,
                      c.law.tangential_stiffness, c.law.friction * std::fabs(fn), dt, ftx, fty, ftz);
    shear_x = touching ? sx : 0.0;
    shear_y = touching ? sy : 0.0;
    shear_z = touching ? sz : 0.0;
    fx += ftx, fy += fty, fz += ftz;
    cx = ny * ftz - nz * fty, cy = nz * ftx - nx * ftz, cz = nx * fty - ny * ftx;
  }
  if constexpr (Rolling) {
    rolling_torque(wxi - wxj, wyi - wyj, wzi - wzj, nx, ny, nz,
                   c.law.rolling_friction * (ri * rj / (ri + rj)) * std::fabs(fn),
                   pi.inv_inertia + pj.inv_inertia, dt, rx, ry, rz);
  }
  PairEntryResult r;
  r.fx = touching ? fx : 0.0, r.fy = touching ? fy : 0.0, r.fz = touching ? fz : 0.0;
  r.cx = touching ? cx : 0.0, r.cy = touching ? cy : 0.0, r.cz = touching ? cz : 0.0;
  r.rx = touching ? rx : 0.0, r.ry = touching ? ry : 0.0, r.rz = touching ? rz : 0.0;
  r.ex = touching ? edge * nx : 0.0, r.ey = touching ? edge * ny : 0.0;
  r.ez = touching ? edge * nz : 0.0;
  r.overlap = touching ? overlap : 0.0;
  r.excess = touching ? overlap - 0.5 * std::min(ri, rj) : -1.0;
  return r;
}

// Work space of the pair phases, sized at the first steps and reused.
struct PairWork {
  std::vector<std::uint32_t> touches;  // per upper entry: 1 if it touches
  std::vector<std::uint32_t> computed; // the touching upper entries
  HotVector<std::uint32_t> slot;       // per entry: its row of results (0: the row of zeros)
  // results, one row per touching upper entry after row 0; rows, not columns, because phase 3
  // reads them in the partners' order
  HotVector<PairEntryResult> rows;
};

// Phases 1 and 2 for the whole list: find the upper entries that touch (and release the springs
// of those that do not), then compute those in one loop that vectorises (no branch, no reduction).
template <bool Friction, bool Rolling>
inline void compute_pair_forces(const ParticleStore& p, NeighbourList& list, const PairConstants& c,
                                PairWork& w) {
  const PartnerView* __restrict view = p.view.data();
  const std::uint32_t* __restrict owner = list.owner.data();
  const std::uint32_t* __restrict partner = list.partner.data();
  const std::uint32_t* __restrict upper = list.upper.data();
  const auto upper_count = static_cast<std::uint32_t>(list.upper.size());
  w.touches.resize(upper_count);
  w.computed.resize(upper_count + 1);
  w.slot.resize(list.entries());
  std::uint32_t* __restrict touches = w.touches.data();
  const double lx = c.length[0], ly = c.length[1], lz = c.length[2];
  const double ilx = c.inv_length[0], ily = c.inv_length[1], ilz = c.inv_length[2];
#pragma omp simd
  for (std::uint32_t u = 0; u < upper_count; ++u) {
    const std::uint32_t e = upper[u];
    const PartnerView& pi = view[owner[e]];
    const PartnerView& pj = view[partner[e]];
    double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
    dx -= lx * std::nearbyint(dx * ilx);
    dy -= ly * std::nearbyint(dy * ily);
    dz -= lz * std::nearbyint(dz * ilz);
    const double reach = pi.radius + pj.radius;
    touches[u] = dx * dx + dy * dy + dz * dz < reach * reach;
  }
  double *__restrict sx = list.shear_x.data(), *__restrict sy = list.shear_y.data(),
         *__restrict sz = list.shear_z.data();
  if constexpr (Friction) {
    // a spring whose contact ended is released; a mask, not a branch: about a third of the entries
    // of a resting bed do not touch, in no predictable pattern
#pragma omp simd
    for (std::uint32_t u = 0; u < upper_count; ++u) {
      const std::uint32_t e = upper[u];
      const std::uint64_t mask = 0 - static_cast<std::uint64_t>(touches[u]);
      sx[e] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(sx[e]) & mask);
      sy[e] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(sy[e]) & mask);
      sz[e] = std::bit_cast<double>(std::bit_cast<std::uint64_t>(sz[e]) & mask);
    }
  }
  std::uint32_t count = 0;
  std::uint32_t* __restrict computed = w.computed.data();
  std::uint32_t* __restrict slot = w.slot.data();
  const std::uint32_t* __restrict mirror = list.mirror.data();
  for (std::uint32_t u = 0; u < upper_count; ++u) {
    const std::uint32_t e = upper[u];
    computed[count] = e;
    count += touches[u];
    // both entries of the pair point at its row; branch-free: row 0 when it does not touch
    slot[e] = slot[mirror[e]] = touches[u] * count;
  }

  if (w.rows.size() < count + 1) w.rows.resize(count + 1 + count / 4);
  w.rows[0] = PairEntryResult{};
  w.rows[0].excess = -1.0;
  const double* __restrict damping = list.damping.data();
  PairEntryResult* __restrict rows = w.rows.data() + 1;
#pragma omp simd
  for (std::uint32_t k = 0; k < count; ++k) {
    const std::uint32_t e = computed[k];
    rows[k] = pair_entry<Friction, Rolling>(view[owner[e]], view[partner[e]], damping[e], sx[e],
                                            sy[e], sz[e], c);
  }
}

// Phase 3 for particle i: its partners' results, one by one in the partners' global-id order.
template <bool Friction, bool Rolling>
inline void gather_pair_sum(std::uint32_t i, const ParticleStore& p, const NeighbourList& list,
                            const PairWork& w, ContactSum& sum) {
  const double ri = p.view[i].radius;
  double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0, ex = 0.0, ey = 0.0, ez = 0.0;
  double worst = -1.0;
  const std::uint32_t end = list.offset[i + 1];
  for (std::uint32_t e = list.offset[i]; e < end; ++e) {
    const PairEntryResult& r = w.rows[w.slot[e]];
    const double sign = list.orientation[e];  // exact: -x is x * -1
    fx += sign * r.fx, fy += sign * r.fy, fz += sign * r.fz;
    if constexpr (Friction) {
      const double a = ri - 0.5 * r.overlap;
      tx += -(a * r.cx), ty += -(a * r.cy), tz += -(a * r.cz);
    }
    if constexpr (Rolling) tx += sign * r.rx, ty += sign * r.ry, tz += sign * r.rz;
    ex += sign * r.ex, ey += sign * r.ey, ez += sign * r.ez;
    worst = std::max(worst, r.excess);
  }
  sum.fx += fx, sum.fy += fy, sum.fz += fz;
  sum.tx += tx, sum.ty += ty, sum.tz += tz;
  sum.ex += ex, sum.ey += ey, sum.ez += ez;
  sum.runaway |= worst > 0.0;
}

// One particle's pair sums after computing every pair of the list (tests and single calls).
template <bool Friction, bool Rolling>
inline void pair_contacts(std::uint32_t i, const ParticleStore& p, NeighbourList& list,
                          const PairConstants& c, ContactSum& sum) {
  thread_local PairWork work;
  compute_pair_forces<Friction, Rolling>(p, list, c, work);
  gather_pair_sum<Friction, Rolling>(i, p, list, work, sum);
}

}  // namespace screendem
