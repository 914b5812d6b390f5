#pragma once
// Velocity Verlet integrates a force by the trapezoid rule over each step. A contact that begins
// or ends inside a step breaks that: the dashpot force jumps from 0 to -gamma v_n at the instant of
// contact, and the trapezoid charges it for half the step whatever the instant was - an impulse
// error of up to gamma v_n dt / 2, first order in dt and dependent on the onset phase (3 % of the
// rebound speed for N3 at e = 0.2, dt = T_c/50).
//
// The fraction f of the step the contact really covers follows from the overlap and the normal
// speed: a contact is new (or ends within the next step) when overlap < |v_n| dt, and then
// f = overlap / (|v_n| dt). With the spring rising linearly from zero and the dashpot constant over
// that fraction, the exact impulse is f dt (k overlap / 2 - gamma v_n) where the trapezoid gave
// dt/2 (k overlap - gamma v_n). The difference is returned as a force applied in the second
// half-kick only (impulse dt/2 times it), which makes the rebound error second order. The
// tangential force is corrected at the same edges (linear_spring_dashpot.hpp, tangential_spring).

#include "solver/contact/lanes.hpp"

namespace screendem {

// Whether a contact begins or ends within this step (a mask per lane).
template <class T>
[[gnu::always_inline]] inline auto contact_edge(T overlap, T vn, double dt) {
  // "<=" with a little slack: a contact that starts exactly at the step (a sphere placed touching)
  // is new too, and its overlap equals the swept distance only up to round-off
  return overlap <= (abs_of(vn) * dt) * (1.0 + 1e-9);
}

// At an edge, the fraction of the step the contact covers, overlap / (|v_n| dt); elsewhere the
// part of the step since the normal force fn went through zero, if it did (|fn| / (k |v_n| dt),
// k the normal force's stiffness dF/d(overlap): the friction spring restarts there,
// linear_spring_dashpot.hpp). One division for both. K: double, or T for a law whose stiffness
// changes with the overlap.
template <class T, class Mask, class K>
[[gnu::always_inline]] inline T contact_edge_share(Mask edge, T overlap, T vn, T fn, K inverse_kn,
                                                   double dt) {
  return select(edge, overlap, abs_of(fn) * inverse_kn) / (abs_of(vn) * dt);
}

// How a law's forces grow over the part of a step a contact covers at its edges, the overlap
// changing linearly there: a spring force ~ overlap^p and a dashpot ~ overlap^q have the impulses
// f dt / (p + 1) and f dt / (q + 1) times their values at the step (spring = 2 / (p + 1), dashpot
// = 2 / (q + 1)); the tangential force k_t u of a new spring (u ~ t, k_t ~ overlap^s) has f dt
// (start = 1 / (s + 2)), a held spring's force until the contact ends f dt (end = 1 / (s + 1)),
// and mu |F_n| of a capped one f dt times following = spring times the normal force's mean shape
// (linear_spring_dashpot.hpp, tangential_spring).
struct EdgeWeights {
  double spring, dashpot, start, end, following;
};
// the linear law: p = 1, q = 0, s = 0; Hertz-Mindlin: p = 3/2, q = 1/4, s = 1/2
constexpr EdgeWeights linear_edges{1.0, 2.0, 0.5, 1.0, 1.0};
constexpr EdgeWeights hertz_edges{0.8, 1.6, 0.4, 2.0 / 3.0, 0.8};

// Normal correction force (scalar along n) for a contact at an edge covering the fraction f of
// the step, normal speed v_n (negative approaching), spring force (k overlap for the linear law)
// and dashpot coefficient gamma.
template <class T, class Mask>
[[gnu::always_inline]] inline T contact_edge_correction(Mask edge, T f, T vn, T spring_force,
                                                        T gamma,
                                                        const EdgeWeights& w = linear_edges) {
  return select(edge, (w.spring * f - 1.0) * spring_force + (w.dashpot * f - 1.0) * (-gamma * vn),
                splat<T>(0.0));
}

}  // namespace screendem
