#pragma once
// The linear spring-dashpot law with a Coulomb-capped tangential spring and rolling resistance
// (PHYSICS.md §2), as the forces of one contact once its geometry is known: the normal
// spring-dashpot (with its contact-edge correction), the tangential spring and the rolling torque.
// Particle pairs (pair_force.hpp), plane walls, wires and the feed plate (surface_contact in
// wall_contact.hpp) all call these; the law's coefficients and what follows from them (damping,
// contact duration, stability limit) are contact_law.hpp. Plain inline arithmetic over a lane type
// T (double, or four lanes: see lanes.hpp), so it vectorises inside the callers' loops.

#include "solver/contact/contact_edges.hpp"
#include "solver/contact/contact_law.hpp"
#include "solver/contact/lanes.hpp"

namespace screendem {

// The normal force of a contact: spring k_n overlap and dashpot -gamma v_n, unclamped (it may pull
// as the spheres part), and at a contact's edge the correction for the part of the step in contact
// (contact_edges.hpp).
template <class T, class Mask>
struct NormalForce {
  T spring;  // k_n overlap, N
  T force;   // spring - gamma v_n, N
  Mask at_edge;
  T share;  // contact_edge_share
  T edge;   // the edge correction along n, N
};

template <class T>
[[gnu::always_inline]] inline auto normal_spring_dashpot(T overlap, T vn, T damping, double kn,
                                                         double dt) {
  const T spring = kn * overlap;
  const T force = spring - damping * vn;
  const auto at_edge = contact_edge(overlap, vn, dt);
  const T share = contact_edge_share(at_edge, overlap, vn, force, 1.0 / kn, dt);
  const T edge =
      contact_edge_correction(at_edge, select(at_edge, share, splat<T>(1.0)), vn, spring, damping);
  return NormalForce<T, decltype(at_edge)>{spring, force, at_edge, share, edge};
}

// A law's normal force with the stiffnesses the tangential spring needs: dF_n/d(overlap) and
// k_t. K: double for a law whose stiffnesses are constants, T where they change with the overlap.
template <class T, class Mask, class K>
struct LawNormal {
  NormalForce<T, Mask> normal;
  K stiffness, tangential_stiffness;
};

// The linear law's: its constants.
template <class T>
[[gnu::always_inline]] inline auto linear_normal(T overlap, T vn, T damping, const ContactLaw& law,
                                                 double dt) {
  const auto normal = normal_spring_dashpot(overlap, vn, damping, law.normal_stiffness, dt);
  return LawNormal<T, decltype(normal.at_edge), double>{normal, law.normal_stiffness,
                                                        law.tangential_stiffness};
}

// Tangential spring, staggered by half a step so that it is second order in dt. The history s is
// the spring half a step behind the force's time, s(t - dt/2): turned into the tangent plane of n
// keeping its length, the spring at t is s + v_t dt/2, i.e. the spring of the step before plus the
// mean of the two steps' v_t times dt (the trapezoid rule, as velocity Verlet integrates
// positions; s += v_t dt with the spring at the end of the step was first order: 5 % in e_t at
// dt = T_c/50). Its force -k_t times it is capped at mu |F_n| (sliding), and the capped spring
// advanced by v_t dt/2 into s (now half a step ahead of t, i.e. behind the next step's t).
// At a contact's edges (contact_edges.hpp) the force stands for the part of the step in contact,
// as the normal force's correction does: a new spring starts from v_t times that part of the step
// and rises linearly, a held spring stays until the contact ends, and a capped force follows
// mu |F_n|, whose spring part falls to zero. Without that, the cap mu |F_n| of the unclamped normal
// force (mu gamma v_n at separation) was charged for a whole step whatever the phase: a first-order
// error. fn: the normal force; spring: its spring part k overlap (kn: k); share: see
// contact_edge_share. kt, kn: constants (double) or per contact (T; the Hertz law's k_t and
// dF_n/d(overlap)); w: how the law's forces grow at the edges (contact_edges.hpp).
template <class T, class Mask, class K>
[[gnu::always_inline]] inline void tangential_spring(T& sx, T& sy, T& sz, T nx, T ny, T nz, T vtx,
                                                     T vty, T vtz, K kt, double mu, K kn, T fn,
                                                     T spring, Mask edge, T share, T vn, double dt,
                                                     T& fx, T& fy, T& fz,
                                                     const EdgeWeights& w = linear_edges) {
  const T tiny = splat<T>(1e-300), one = splat<T>(1.0);
  const double half = 0.5 * dt;
  const T along = sx * nx + sy * ny + sz * nz;
  const T length2 = sx * sx + sy * sy + sz * sz;
  sx -= along * nx, sy -= along * ny, sz -= along * nz;
  const T keep = sqrt_of(length2 / max_of(sx * sx + sy * sy + sz * sz, tiny));
  sx *= keep, sy *= keep, sz *= keep;
  // the spring now: a new contact's over the part of the step it covers; where the normal force
  // went through zero since the last step (the unclamped force turning attractive before the
  // spheres part), the cap mu |F_n| held the spring at zero there, and it starts again from that
  // instant (found from the spring part a step ago, k (overlap + v_n dt); near the zero the
  // dashpot's change is small); else half a step on
  const T before = fn + kn * vn * dt;
  // (as numbers: GCC branched on a mask of masks, and then left the portable loop scalar)
  const T zero = splat<T>(0.0);
  const auto restart = select(edge, select(length2 == 0.0, -vn, zero), -(fn * before)) > 0.0;
  const T start = share * dt;
  const T ux = select(restart, vtx * start, sx + vtx * half);
  const T uy = select(restart, vty * start, sy + vty * half);
  const T uz = select(restart, vtz * start, sz + vtz * half);
  const T limit = mu * abs_of(fn);
  const T f2 = kt * kt * (ux * ux + uy * uy + uz * uz);
  const auto capped = f2 > limit * limit;
  const T inverse = 1.0 / sqrt_of(f2);  // 1 / |k_t u|
  const T scale = select(capped, limit * inverse, one);
  sx = ux * scale + vtx * half, sy = uy * scale + vty * half, sz = uz * scale + vtz * half;
  // the force, at an edge for its part of the step
  const T f = select(edge, share, one);
  const T held = select(vn < 0.0, 0.5 + w.start * f, 0.5 + w.end * f);
  const T following =
      (mu * inverse) * (0.5 * abs_of(fn) + (w.following * f) * abs_of(fn - 0.5 * spring));
  const T factor = -kt * select(edge, select(capped, following, held), scale);
  fx = factor * ux, fy = factor * uy, fz = factor * uz;
}

// Rolling resistance: a constant torque max_torque = mu_r r_eff |F_n| against the rolling part of
// the relative angular velocity u (its component normal to n), at most what stops it within one
// step (inv_inertia_sum = 1/I_i + 1/I_j). Added to m.
template <class T>
[[gnu::always_inline]] inline void rolling_torque(T ux, T uy, T uz, T nx, T ny, T nz, T max_torque,
                                                  T inv_inertia_sum, double dt, T& mx, T& my,
                                                  T& mz) {
  const T tiny = splat<T>(1e-300);
  const T along = ux * nx + uy * ny + uz * nz;
  ux -= along * nx, uy -= along * ny, uz -= along * nz;
  const T speed = sqrt_of(ux * ux + uy * uy + uz * uz);
  const T stop = speed / (inv_inertia_sum * dt + tiny);
  const T factor = -min_of(max_torque, stop) / max_of(speed, tiny);
  mx += factor * ux, my += factor * uy, mz += factor * uz;
}

}  // namespace screendem
