#pragma once
// The Hertz-Mindlin (no-slip) law as the normal force of one contact once its geometry is known,
// with the stiffnesses its tangential spring uses (Mindlin 1949 without slip, as EDEM, Rocky and
// LIGGGHTS' gran/hertz/history have it):
//   a = sqrt(R* overlap) (the contact radius), F_n = (4/3) E* a overlap - gamma_n v_n,
//   S_n = 2 E* a = dF_n/d(overlap), gamma_n = 2 sqrt(5/6) zeta sqrt(S_n m*), k_t = 8 G* a,
// zeta = -ln e / sqrt(pi^2 + ln^2 e) (Tsuji, Tanaka and Ishida 1992; the EDEM Theory Reference
// Guide's form). The dashpot grows as overlap^(1/4) with the spring as overlap^(3/2), so that the
// rebound's restitution does not depend on the impact speed (it is not e itself: check and the
// README give the law's own). The tangential spring (linear_spring_dashpot.hpp, its history the
// tangential displacement) is capped at mu |F_n| as for the linear law; rolling resistance is the
// same. A contact's damping per sqrt(m*) sqrt(a) comes from the list (damping_per_sqrt_mass).

#include "solver/contact/contact_edges.hpp"
#include "solver/contact/contact_law.hpp"
#include "solver/contact/lanes.hpp"
#include "solver/contact/linear_spring_dashpot.hpp"

namespace screendem {

// reduced_radius: R* (a sphere on a wall, wire or plate: its own radius).
template <class T>
[[gnu::always_inline]] inline auto hertz_normal(T overlap, T vn, T damping, T reduced_radius,
                                                const ContactLaw& law, double dt) {
  const T zero = splat<T>(0.0), one = splat<T>(1.0), tiny = splat<T>(1e-300);
  const T a = sqrt_of(max_of(reduced_radius * overlap, zero));
  const T spring = (4.0 / 3.0 * law.effective_modulus) * a * overlap;
  const T stiffness = (2.0 * law.effective_modulus) * a;
  const T gamma = damping * sqrt_of(a);
  const T force = spring - gamma * vn;
  const auto at_edge = contact_edge(overlap, vn, dt);
  const T share =
      contact_edge_share(at_edge, overlap, vn, force, one / max_of(stiffness, tiny), dt);
  // spring ~ overlap^(3/2), dashpot ~ overlap^(1/4): their impulses over the part of the step
  const T edge =
      contact_edge_correction(at_edge, select(at_edge, share, one), vn, spring, gamma, hertz_edges);
  return LawNormal<T, decltype(at_edge), T>{
      {spring, force, at_edge, share, edge}, stiffness, (8.0 * law.effective_shear_modulus) * a};
}

}  // namespace screendem
