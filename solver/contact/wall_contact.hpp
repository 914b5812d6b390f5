#pragma once
// Particle-plane contacts: the same law as between particles, the wall an infinite mass moving with
// its prescribed (analytic) velocity (PHYSICS.md §2). The lever arm is a = r - overlap/2, as for
// pairs.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "solver/contact/contact_edges.hpp"
#include "solver/contact/contact_law.hpp"
#include "solver/contact/contact_sum.hpp"
#include "solver/contact/hertz_mindlin.hpp"
#include "solver/contact/linear_spring_dashpot.hpp"
#include "solver/geometry/deck_pose.hpp"
#include "solver/geometry/plane_wall.hpp"
#include "solver/particles/particle_store.hpp"

namespace screendem {

// A surface's law against the particles of one material: [contact.wall]'s, or the surface's own
// ([[interactions]]). Its dashpot: gamma_n = damping_per_sqrt_mass sqrt(m), m the mass the
// particle's contacts see (its clump's for a member; PartnerView::contact_mass).
struct WallConstants {
  ContactLaw law;
  double dt;
  double damping_per_sqrt_mass = 0.0;
};

// A wall's position and velocity at the current time, for the contact loop. A rocking deck's wall
// also turns: at rate spin about the y-parallel axis through (centre_x, centre_z), so that the
// velocity of a point q of it is u + spin (q_z - centre_z, 0, centre_x - q_x).
struct WallState {
  double px = 0, py = 0, pz = 0;  // a point on the plane, m
  double nx = 0, ny = 0, nz = 1;  // unit normal
  double ux = 0, uy = 0, uz = 0;  // velocity, m/s
  double spin = 0, centre_x = 0, centre_z = 0;
  static WallState at(const PlaneWall& wall, double t) {
    if (wall.rocking.moves()) return turned_at(wall, t);
    const Eigen::Vector3d p = wall.point + wall.motion.displacement(t);
    const Eigen::Vector3d u = wall.motion.velocity(t);
    return {p.x(), p.y(), p.z(), wall.normal.x(), wall.normal.y(), wall.normal.z(),
            u.x(), u.y(), u.z()};
  }
  static WallState turned_at(const PlaneWall& wall, double t) {
    const DeckPose pose = DeckPose::at(wall.motion, wall.rocking, t);
    const Eigen::Vector3d p = wall.point + pose.displacement_of(wall.point.x(), wall.point.z());
    double nx = wall.normal.x(), nz = wall.normal.z();
    pose.turn_to_lab(nx, nz);
    WallState s{p.x(),           p.y(),           p.z(),          nx, wall.normal.y(), nz,
                pose.velocity_x, pose.velocity_y, pose.velocity_z};
    s.spin = pose.angular_velocity;
    s.centre_x = pose.shift_x + pose.pivot_x, s.centre_z = pose.shift_z + pose.pivot_z;
    return s;
  }
};

// The contact of particle i with an infinite-mass surface moving at u, once its geometry is known:
// unit normal n from the surface toward the particle's centre, overlap > 0, and the particle's
// tangential spring against this surface in shear[0..2].
template <bool Friction, bool Rolling, bool Hertz>
void surface_contact_of_other_kind(std::uint32_t i, double nx, double ny, double nz, double overlap,
                                   double ux, double uy, double uz, double* shear,
                                   const ParticleStore& p, const WallConstants& c, ContactSum& sum);

template <bool Friction, bool Rolling, bool Hertz = false>
inline void surface_contact(std::uint32_t i, double nx, double ny, double nz, double overlap,
                            double ux, double uy, double uz, double* shear, const ParticleStore& p,
                            const WallConstants& c, ContactSum& sum) {
  // a surface whose law is of the other kind than the particles' (its [[interactions]] entry or
  // [contact.wall] names its own law): out of line, so that the common case stays as it was
  if (c.law.hertz() != Hertz) [[unlikely]] {
    surface_contact_of_other_kind<Friction, Rolling, Hertz>(i, nx, ny, nz, overlap, ux, uy, uz,
                                                            shear, p, c, sum);
    return;
  }
  const double ri = p.radius[i];
  const double a = ri - 0.5 * overlap;
  const PartnerView& own = p.view[i];  // the predicted velocities
  const double wx = own.wx, wy = own.wy, wz = own.wz;
  const double rx = (own.vx - ux) - a * (wy * nz - wz * ny);
  const double ry = (own.vy - uy) - a * (wz * nx - wx * nz);
  const double rz = (own.vz - uz) - a * (wx * ny - wy * nx);
  const double vn = rx * nx + ry * ny + rz * nz;
  const double damping = c.damping_per_sqrt_mass * std::sqrt(own.contact_mass);
  // Hertz: R* = r, the surface flat or, for a wire, taken as flat (as DEM codes treat mesh walls)
  const auto law = [&] {
    if constexpr (Hertz)
      return hertz_normal(overlap, vn, damping, ri, c.law, c.dt);
    else
      return linear_normal(overlap, vn, damping, c.law, c.dt);
  }();
  const auto& normal = law.normal;
  const double spring = normal.spring, fn = normal.force, share = normal.share, edge = normal.edge;
  const bool at_edge = normal.at_edge;
  sum.fx += fn * nx, sum.fy += fn * ny, sum.fz += fn * nz;
  sum.ex += edge * nx, sum.ey += edge * ny, sum.ez += edge * nz;
  sum.runaway |= overlap > 0.5 * ri;
  if constexpr (Friction) {
    double ftx, fty, ftz;
    tangential_spring(shear[0], shear[1], shear[2], nx, ny, nz, rx - vn * nx, ry - vn * ny,
                      rz - vn * nz, law.tangential_stiffness, c.law.friction, law.stiffness, fn,
                      spring, at_edge, share, vn, c.dt, ftx, fty, ftz,
                      Hertz ? hertz_edges : linear_edges);
    sum.fx += ftx, sum.fy += fty, sum.fz += ftz;
    sum.tx += -(a * (ny * ftz - nz * fty));
    sum.ty += -(a * (nz * ftx - nx * ftz));
    sum.tz += -(a * (nx * fty - ny * ftx));
  }
  if constexpr (Rolling) {
    rolling_torque(wx, wy, wz, nx, ny, nz, c.law.rolling_friction * ri * std::fabs(fn),
                   p.inv_inertia[i], c.dt, sum.tx, sum.ty, sum.tz);
  }
}

template <bool Friction, bool Rolling, bool Hertz>
[[gnu::noinline]] void surface_contact_of_other_kind(std::uint32_t i, double nx, double ny,
                                                     double nz, double overlap, double ux,
                                                     double uy, double uz, double* shear,
                                                     const ParticleStore& p, const WallConstants& c,
                                                     ContactSum& sum) {
  surface_contact<Friction, Rolling, !Hertz>(i, nx, ny, nz, overlap, ux, uy, uz, shear, p, c, sum);
}

// The contacts of particles first .. last-1 with every plane wall, as the time step runs them:
// each wall's overlaps for the whole block in one loop that vectorises, then the few that touch
// one by one, adding into sums[k] for particle first + k (walls in order). A particle's first wall
// contact takes a block of springs from the pool (ParticleStore::wall_springs); a wall that no
// longer touches forgets its spring, and a particle that touches none gives its block back. c:
// each wall's law against each of the scene's `materials` (c[w * materials + m]); overlap and
// touched: scratch for last - first values. Turning: the scene's deck rocks, so its walls turn
// (WallState::spin; chosen once per block, as the deck's contacts are: a scene without it has no
// per-contact test of it).
template <bool Friction, bool Rolling, bool Hertz = false, bool Turning = false>
inline void wall_contacts(std::uint32_t first, std::uint32_t last,
                          const std::vector<WallState>& walls, ParticleStore& p,
                          const WallConstants* c, std::size_t materials, double* __restrict overlap,
                          std::uint8_t* __restrict touched, ContactSum* sums) {
  if (walls.empty()) return;
  const std::uint32_t n = last - first;
  const double* __restrict x = p.x.data() + first;
  const double* __restrict y = p.y.data() + first;
  const double* __restrict z = p.z.data() + first;
  const double* __restrict radius = p.radius.data() + first;
  [[maybe_unused]] std::uint32_t* block = p.wall_block.data() + first;
  if constexpr (Friction) std::fill(touched, touched + n, std::uint8_t{0});
  for (std::size_t w = 0; w < walls.size(); ++w) {
    const WallState& s = walls[w];
#pragma omp simd
    for (std::uint32_t k = 0; k < n; ++k)
      overlap[k] = radius[k] - ((x[k] - s.px) * s.nx + (y[k] - s.py) * s.ny + (z[k] - s.pz) * s.nz);
    for (std::uint32_t k = 0; k < n; ++k) {
      if (overlap[k] > 0.0) {
        double* shear = nullptr;
        if constexpr (Friction) {
          if (block[k] == SpringPool::no_block) block[k] = p.wall_springs.take();
          shear = p.wall_springs.springs(block[k]) + 3 * w;
          touched[k] = 1;
        }
        double ux = s.ux, uz = s.uz;
        if constexpr (Turning) {  // at the point touched (spin 0 on a wall that does not turn)
          const double arm = radius[k] - 0.5 * overlap[k];
          ux += s.spin * (z[k] - arm * s.nz - s.centre_z);
          uz -= s.spin * (x[k] - arm * s.nx - s.centre_x);
        }
        surface_contact<Friction, Rolling, Hertz>(
            first + k, s.nx, s.ny, s.nz, overlap[k], ux, s.uy, uz, shear, p,
            c[w * materials + p.material_of(first + k)], sums[k]);
      } else if constexpr (Friction) {
        if (block[k] != SpringPool::no_block) {
          p.wall_springs.free_slot(block[k], w);
          if (w + 1 == walls.size() && touched[k] == 0) {  // it touches none: its slots all free
            p.wall_springs.give_back(block[k]);
            block[k] = SpringPool::no_block;
          }
        }
      }
    }
  }
}

}  // namespace screendem
