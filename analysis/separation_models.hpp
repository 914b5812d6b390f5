#pragma once
// The separation-curve models of PHYSICS.md §5, fitted to the partition numbers T(d_i) (the
// fraction of class i that goes to the overflow), with x = d / d50:
//   S1  Whiten                     T = (e^(alpha x) - 1) / (e^(alpha x) + e^alpha - 2)
//   S2  Plitt (Rosin-Rammler)      T = 1 - exp(-0.693 x^m)
//   S3  Molerus-Hoffmann           T = 1 / (1 + x^-2 exp(kappa (1 - x^2)))
//   S4  Karra form                 T = 1 - exp(-0.693 x^5.9), d50 only
//   S6  Gaudin                     T = (1 - p)^n, p = ((w - d)/(w + d_w))^2 for d < w, else 0
//   S8  log-normal (Trawinski)     T = Phi(ln(x) / sigma)
//   S9  logistic                   T = 1 / (1 + x^-lambda)
// S10 (T_i = R_i(L) of the fitted K4) is not fitted to T: see fit_command.

#include <string>
#include <vector>

#include "analysis/process_model.hpp"

namespace screendem {

// Every fitted separation curve, with d50 started where the data cross T = 0.5.
std::vector<ProcessModel> separation_models(const ScreenClasses& screen,
                                            const ModelData& partition);

// One of them by key; throws std::invalid_argument if unknown.
ProcessModel separation_model(const std::string& key, const ScreenClasses& screen,
                              const ModelData& partition);

}  // namespace screendem
