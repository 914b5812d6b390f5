#pragma once
// The force parts that read a contact's geometry (PHYSICS.md §2), shared by particle-particle and
// particle-wall contacts. Plain inline arithmetic, so they vectorise inside the callers' loops.

#include <algorithm>
#include <cmath>

namespace screendem {

// Tangential spring: turns the spring s into the tangent plane of n keeping its length, adds the
// tangential velocity times dt, caps the force -k_t s at `limit` = mu |F_n| (sliding), and returns
// the force in f. s is updated in place.
inline void tangential_spring(double& sx, double& sy, double& sz, double nx, double ny, double nz,
                              double vtx, double vty, double vtz, double kt, double limit,
                              double dt, double& fx, double& fy, double& fz) {
  constexpr double tiny = 1e-300;
  const double along = sx * nx + sy * ny + sz * nz;
  const double length2 = sx * sx + sy * sy + sz * sz;
  sx -= along * nx, sy -= along * ny, sz -= along * nz;
  const double keep = std::sqrt(length2 / std::max(sx * sx + sy * sy + sz * sz, tiny));
  sx *= keep, sy *= keep, sz *= keep;
  sx += vtx * dt, sy += vty * dt, sz += vtz * dt;
  fx = -kt * sx, fy = -kt * sy, fz = -kt * sz;
  const double f2 = fx * fx + fy * fy + fz * fz;
  const double scale = f2 > limit * limit ? limit / std::sqrt(f2) : 1.0;
  sx *= scale, sy *= scale, sz *= scale;
  fx *= scale, fy *= scale, fz *= scale;
}

// Rolling resistance: a constant torque max_torque = mu_r r_eff |F_n| against the rolling part of
// the relative angular velocity u (its component normal to n), at most what stops it within one
// step (inv_inertia_sum = 1/I_i + 1/I_j). Added to m.
inline void rolling_torque(double ux, double uy, double uz, double nx, double ny, double nz,
                           double max_torque, double inv_inertia_sum, double dt, double& mx,
                           double& my, double& mz) {
  constexpr double tiny = 1e-300;
  const double along = ux * nx + uy * ny + uz * nz;
  ux -= along * nx, uy -= along * ny, uz -= along * nz;
  const double speed = std::sqrt(ux * ux + uy * uy + uz * uz);
  const double stop = speed / (inv_inertia_sum * dt + tiny);
  const double factor = -std::min(max_torque, stop) / std::max(speed, tiny);
  mx += factor * ux, my += factor * uy, mz += factor * uz;
}

}  // namespace screendem
