#pragma once
// Least-squares fits of the process models (PHYSICS.md §5) by Eigen's Levenberg-Marquardt
// (unsupported module) with central-difference Jacobians. Bounds hold by construction: the
// solver moves free variables u, and a parameter is lower + (upper - lower) / (1 + e^-u) between
// two bounds, lower + e^u above one. Several starting points (the model's, scaled by 0.3 and by 3,
// and the middle of the bounds); the best is polished by a second run. A model that cannot be
// fitted (too few points, no finite solution) comes back with fitted = false and the reason, so
// that one failure does not stop the table.

#include <string>
#include <vector>

#include "analysis/process_model.hpp"

namespace screendem {

struct ParameterEstimate {
  std::string name;
  double value = 0.0;
  // sqrt of the diagonal of s^2 (J^T J)^-1, s^2 = SSE / (N - p); NaN where the parameters are not
  // determined (a singular J^T J, no degrees of freedom)
  double standard_error = 0.0;
};

struct ModelFit {
  std::string key, name;
  ModelFamily family = ModelFamily::spatial;
  bool fitted = false;
  std::string note;  // why it was not fitted, or how the solver ended
  std::vector<ParameterEstimate> parameters;
  Eigen::VectorXd values;  // the parameters, as the model takes them
  std::size_t points = 0;
  int parameter_count = 0;  // fitted to these points (0 for a curve derived from another fit)
  int degrees_of_freedom = 0;
  double sse = 0.0, rmse = 0.0, r_squared = 0.0, max_abs_error = 0.0;
  // N ln(SSE/N) + 2p + 2p(p+1)/(N-p-1); NaN when N - p - 1 <= 0
  double aicc = 0.0;
};

ModelFit fit_model(const ProcessModel& model, const ModelData& data);

// The metrics of the given parameters against the data; fitted_parameters counts in the AICc and
// the degrees of freedom.
ModelFit score_model(const ProcessModel& model, const Eigen::VectorXd& parameters,
                     const ModelData& data, int fitted_parameters);

// Indices of the fits, best first by RMSE (by_aicc = false) or by AICc; those without the metric
// (not fitted, AICc undefined) last, in their order.
std::vector<std::size_t> ranking(const std::vector<ModelFit>& fits, bool by_aicc);

}  // namespace screendem
