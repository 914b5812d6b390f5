#pragma once
// The spatially resolved screening models of PHYSICS.md §5, fitted to the fractions retained
// R_i(x) of all size classes at once (x from the start of the mesh):
//   K1  first order                R_i = exp(-k_i x)
//   K2  stretched exponential      R_i = exp(-k_i x^n_i)
//   K3  conjugate two-step         R_i = (kp_i e^(-ks_i x) - ks_i e^(-kp_i x)) / (kp_i - ks_i)
//       (symmetric in ks and kp: reported with ks <= kp)
//   K4  crowded then separated (Ferrara): dm_i/dx = -k_i m_i / sum_j m_j for x < x*, then
//       dm_i/dx = -k'_i m_i, continuous at x*; m_i are the flows per unit total feed (so k_i is the
//       passage capacity per unit feed rate, 1/m) starting at the feed fractions
//   K7  linear then exponential    R_i = 1 - c_i x up to x*_i, then the exponential that joins it
//       with the same value and slope; fitted as x*_i and R*_i = R_i(x*_i), c_i = (1 - R*_i)/x*_i
// and the shared laws across classes, which predict any size from a few parameters:
//   K1s  k_i = k0 (1 - d_i/w)^a
//   K2s  k_i = k0 (1 - d_i/w)^a, one exponent n
//   K4s  k_i = k (1 - d_i/w)^nu, k'_i = k' (1 - d_i/w)^nu, x*
// (a class with d_i >= w has k_i = 0 in a shared law: it never passes).

#include <string>
#include <vector>

#include "analysis/process_model.hpp"

namespace screendem {

// Every spatial model, with starting values taken from the data (its points: size class, x).
std::vector<ProcessModel> spatial_models(const ScreenClasses& screen, const ModelData& retained);

// Whether the model of this key is a shared law (K1s, K2s, K4s): it predicts any diameter.
inline bool is_shared_law(const std::string& key) {
  return !key.empty() && key.back() == 's';
}

// One of them by key (for tests and synthetic data); throws std::invalid_argument if unknown.
ProcessModel spatial_model(const std::string& key, const ScreenClasses& screen,
                           const ModelData& retained);

// K4's fractions retained at x (R_i for every class), from the feed fractions f, the crowded
// rates k, the separated rates k_separated and x*. Exact: the crowded regime has the closed form
// R_i = exp(-k_i s), x = sum_j f_j (1 - exp(-k_j s)) / k_j, solved for s by Newton's method. A
// class fed with f_i = 0 is a tracer: what a particle of that size would do in this bed.
std::vector<double> ferrara_retained(const std::vector<double>& f, const std::vector<double>& k,
                                     const std::vector<double>& k_separated, double x_star,
                                     double x);
// The flows per unit total feed, m_i = f_i R_i.
std::vector<double> ferrara_flows(const std::vector<double>& f, const std::vector<double>& k,
                                  const std::vector<double>& k_separated, double x_star, double x);

}  // namespace screendem
