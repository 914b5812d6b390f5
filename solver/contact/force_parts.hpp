#pragma once
// The force parts that read a contact's geometry (PHYSICS.md §2), shared by particle-particle and
// particle-wall contacts. Plain inline arithmetic over a lane type T (double, or four lanes: see
// lanes.hpp), so they vectorise inside the callers' loops.

#include "contact/lanes.hpp"

namespace screendem {

// Tangential spring: turns the spring s into the tangent plane of n keeping its length, adds the
// tangential velocity times dt, caps the force -k_t s at `limit` = mu |F_n| (sliding), and returns
// the force in f. s is updated in place.
template <class T>
[[gnu::always_inline]]
inline void tangential_spring(T& sx, T& sy, T& sz, T nx, T ny, T nz, T vtx, T vty, T vtz, double kt,
                              T limit, double dt, T& fx, T& fy, T& fz) {
  const T tiny = splat<T>(1e-300);
  const T along = sx * nx + sy * ny + sz * nz;
  const T length2 = sx * sx + sy * sy + sz * sz;
  sx -= along * nx, sy -= along * ny, sz -= along * nz;
  const T keep = sqrt_of(length2 / max_of(sx * sx + sy * sy + sz * sz, tiny));
  sx *= keep, sy *= keep, sz *= keep;
  sx += vtx * dt, sy += vty * dt, sz += vtz * dt;
  fx = -kt * sx, fy = -kt * sy, fz = -kt * sz;
  const T f2 = fx * fx + fy * fy + fz * fz;
  const T scale = select(f2 > limit * limit, limit / sqrt_of(f2), splat<T>(1.0));
  sx *= scale, sy *= scale, sz *= scale;
  fx *= scale, fy *= scale, fz *= scale;
}

// Rolling resistance: a constant torque max_torque = mu_r r_eff |F_n| against the rolling part of
// the relative angular velocity u (its component normal to n), at most what stops it within one
// step (inv_inertia_sum = 1/I_i + 1/I_j). Added to m.
template <class T>
[[gnu::always_inline]]
inline void rolling_torque(T ux, T uy, T uz, T nx, T ny, T nz, T max_torque, T inv_inertia_sum,
                           double dt, T& mx, T& my, T& mz) {
  const T tiny = splat<T>(1e-300);
  const T along = ux * nx + uy * ny + uz * nz;
  ux -= along * nx, uy -= along * ny, uz -= along * nz;
  const T speed = sqrt_of(ux * ux + uy * uy + uz * uz);
  const T stop = speed / (inv_inertia_sum * dt + tiny);
  const T factor = -min_of(max_torque, stop) / max_of(speed, tiny);
  mx += factor * ux, my += factor * uy, mz += factor * uz;
}

}  // namespace screendem
