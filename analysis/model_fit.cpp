#include "analysis/model_fit.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <unsupported/Eigen/LevenbergMarquardt>
#include <unsupported/Eigen/NumericalDiff>

namespace screendem {
namespace {

// The bounded parameter of a free variable u, and back.
double bounded(const ModelParameter& b, double u) {
  u = std::clamp(u, -300.0, 300.0);
  const bool lower = std::isfinite(b.lower), upper = std::isfinite(b.upper);
  if (lower && upper) return b.lower + (b.upper - b.lower) / (1.0 + std::exp(-u));
  if (lower) return b.lower + std::exp(u);
  if (upper) return b.upper - std::exp(u);
  return u;
}

double free_of(const ModelParameter& b, double p) {
  const bool lower = std::isfinite(b.lower), upper = std::isfinite(b.upper);
  if (lower && upper) {
    const double t = std::clamp((p - b.lower) / (b.upper - b.lower), 1e-12, 1.0 - 1e-12);
    return std::log(t / (1.0 - t));
  }
  if (lower) return std::log(std::max(p - b.lower, 1e-300));
  if (upper) return std::log(std::max(b.upper - p, 1e-300));
  return p;
}

// dp/du at u
double slope(const ModelParameter& b, double p) {
  const bool lower = std::isfinite(b.lower), upper = std::isfinite(b.upper);
  if (lower && upper) return (p - b.lower) * (b.upper - p) / (b.upper - b.lower);
  if (lower) return p - b.lower;
  if (upper) return b.upper - p;
  return 1.0;
}

Eigen::VectorXd parameters_of(const ProcessModel& m, const Eigen::VectorXd& u) {
  Eigen::VectorXd p(u.size());
  for (Eigen::Index j = 0; j < u.size(); ++j) p[j] = bounded(m.parameters[j], u[j]);
  return p;
}

struct Residuals : Eigen::DenseFunctor<double> {
  Residuals(const ProcessModel& m, const ModelData& d)
      : Eigen::DenseFunctor<double>(static_cast<int>(m.parameters.size()),
                                    static_cast<int>(d.size())),
        model(&m),
        data(&d) {}
  int operator()(const Eigen::VectorXd& u, Eigen::VectorXd& r) const {
    const Eigen::VectorXd p = parameters_of(*model, u);
    for (std::size_t k = 0; k < data->size(); ++k) {
      const double e = model->value(p, data->points[k]) - data->values[k];
      r[static_cast<Eigen::Index>(k)] = std::isfinite(e) ? e : 1e3;  // far off, but finite
    }
    return 0;
  }
  const ProcessModel* model;
  const ModelData* data;
};
using NumericalResiduals = Eigen::NumericalDiff<Residuals, Eigen::Central>;

double sum_of_squares(const NumericalResiduals& f, const Eigen::VectorXd& u) {
  Eigen::VectorXd r(f.values());
  f(u, r);
  return r.squaredNorm();
}

// One Levenberg-Marquardt run from u; returns how it ended.
Eigen::LevenbergMarquardtSpace::Status minimise(NumericalResiduals& f, Eigen::VectorXd& u) {
  Eigen::LevenbergMarquardt<NumericalResiduals> lm(f);
  lm.setMaxfev(400 * (u.size() + 1));
  lm.setXtol(1e-14);
  lm.setFtol(1e-16);
  return lm.minimize(u);
}

const char* status_text(Eigen::LevenbergMarquardtSpace::Status s) {
  using namespace Eigen::LevenbergMarquardtSpace;
  switch (s) {
    case RelativeReductionTooSmall:
      return "converged (relative reduction)";
    case RelativeErrorTooSmall:
      return "converged (relative step)";
    case RelativeErrorAndReductionTooSmall:
      return "converged";
    case CosinusTooSmall:
      return "converged (gradient)";
    case TooManyFunctionEvaluation:
      return "stopped at the evaluation limit";
    case FtolTooSmall:
    case XtolTooSmall:
    case GtolTooSmall:
      return "converged (at round-off)";
    default:
      return "did not converge";
  }
}

// Cov_p = s^2 (J_p^T J_p)^-1, s^2 = SSE / dof, with J_p = J_u D^-1 (D = dp/du) and its columns
// scaled to unit length, so that parameters of different units, or a rate pressed against its
// bound, do not make the matrix look singular. Parameters the data do not determine (a column of
// zeros, or a part of a direction the data cannot see, e.g. the exponent of a class that never
// passes) get NaN; the others their errors from the rest of the matrix.
void standard_errors(const NumericalResiduals& f, const ProcessModel& model,
                     const Eigen::VectorXd& u, const Eigen::VectorXd& p, ModelFit& fit) {
  const auto count = static_cast<int>(u.size());
  Eigen::MatrixXd jacobian(f.values(), count);
  f.df(u, jacobian);
  Eigen::VectorXd scale(count);
  std::vector<int> kept;
  for (int j = 0; j < count; ++j) {
    jacobian.col(j) /= slope(model.parameters[static_cast<std::size_t>(j)], p[j]);
    scale[j] = jacobian.col(j).norm();
    if (scale[j] > 0.0 && std::isfinite(scale[j])) {
      jacobian.col(j) /= scale[j];
      kept.push_back(j);
    }
  }
  for (int pass = 0; pass < count && !kept.empty(); ++pass) {
    Eigen::MatrixXd columns(jacobian.rows(), static_cast<Eigen::Index>(kept.size()));
    for (std::size_t k = 0; k < kept.size(); ++k)
      columns.col(static_cast<Eigen::Index>(k)) = jacobian.col(kept[k]);
    const Eigen::MatrixXd normal = columns.transpose() * columns;
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(normal);
    const Eigen::VectorXd& values = eigen.eigenvalues();  // ascending
    if (values[0] > 1e-12 * values[values.size() - 1]) {
      const Eigen::MatrixXd covariance = normal.inverse() * (fit.sse / fit.degrees_of_freedom);
      for (std::size_t k = 0; k < kept.size(); ++k) {
        const double variance =
            covariance(static_cast<Eigen::Index>(k), static_cast<Eigen::Index>(k));
        fit.parameters[static_cast<std::size_t>(kept[k])].standard_error =
            variance >= 0.0 ? std::sqrt(variance) / scale[kept[k]] : std::nan("");
      }
      return;
    }
    // leave out the parameters of the direction the data cannot see
    std::vector<int> rest;
    for (std::size_t k = 0; k < kept.size(); ++k)
      if (std::abs(eigen.eigenvectors()(static_cast<Eigen::Index>(k), 0)) < 1e-3)
        rest.push_back(kept[k]);
    if (rest.size() == kept.size()) return;
    kept = std::move(rest);
  }
}

}  // namespace

ModelFit score_model(const ProcessModel& model, const Eigen::VectorXd& parameters,
                     const ModelData& data, int fitted_parameters) {
  ModelFit fit;
  fit.key = model.key;
  fit.name = model.name;
  fit.family = model.family;
  fit.values = parameters;
  fit.points = data.size();
  fit.parameter_count = fitted_parameters;
  const auto n = static_cast<double>(data.size());
  const double p = fitted_parameters;
  fit.degrees_of_freedom = static_cast<int>(data.size()) - fitted_parameters;
  const double mean = std::accumulate(data.values.begin(), data.values.end(), 0.0) / n;
  double sst = 0.0;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const double e = model.value(parameters, data.points[k]) - data.values[k];
    fit.sse += e * e;
    fit.max_abs_error = std::max(fit.max_abs_error, std::abs(e));
    if (!std::isfinite(e)) fit.max_abs_error = e;
    sst += (data.values[k] - mean) * (data.values[k] - mean);
  }
  fit.rmse = std::sqrt(fit.sse / n);
  fit.r_squared = sst > 0.0 ? 1.0 - fit.sse / sst : std::nan("");
  fit.aicc = n - p - 1.0 > 0.0 ? n * std::log(std::max(fit.sse, 1e-300) / n) + 2.0 * p +
                                     2.0 * p * (p + 1.0) / (n - p - 1.0)
                               : std::nan("");
  for (std::size_t j = 0; j < model.parameters.size(); ++j)
    fit.parameters.push_back(
        {model.parameters[j].name, parameters[static_cast<Eigen::Index>(j)], std::nan("")});
  fit.fitted = std::isfinite(fit.sse);
  return fit;
}

ModelFit fit_model(const ProcessModel& model, const ModelData& data) {
  const auto count = static_cast<int>(model.parameters.size());
  auto refuse = [&](std::string why) {
    ModelFit fit;
    fit.key = model.key;
    fit.name = model.name;
    fit.family = model.family;
    fit.points = data.size();
    fit.parameter_count = count;
    fit.degrees_of_freedom = static_cast<int>(data.size()) - count;
    fit.note = std::move(why);
    for (const auto& b : model.parameters)
      fit.parameters.push_back({b.name, std::nan(""), std::nan("")});
    return fit;
  };
  if (data.size() <= static_cast<std::size_t>(count))
    return refuse("not fitted: " + std::to_string(data.size()) + " points for " +
                  std::to_string(count) + " parameters");

  NumericalResiduals f(Residuals(model, data));
  // the starting points, as free variables
  std::vector<Eigen::VectorXd> starts;
  for (double scale : {1.0, 0.3, 3.0}) {
    Eigen::VectorXd u(count);
    for (int j = 0; j < count; ++j) {
      const ModelParameter& b = model.parameters[static_cast<std::size_t>(j)];
      u[j] = free_of(b, scale * b.start);
    }
    starts.push_back(u);
  }
  starts.push_back(Eigen::VectorXd::Zero(count));  // the middle of the bounds
  Eigen::VectorXd best;
  double best_sse = std::numeric_limits<double>::infinity();
  for (Eigen::VectorXd u : starts) {
    minimise(f, u);
    const double sse = sum_of_squares(f, u);
    if (sse < best_sse) best_sse = sse, best = u;
  }
  if (!std::isfinite(best_sse)) return refuse("not fitted: no start reached a finite error");
  const auto status = minimise(f, best);  // polish the best
  Eigen::VectorXd p = parameters_of(model, best);
  if (model.canonical) {
    model.canonical(p);
    for (int j = 0; j < count; ++j)
      best[j] = free_of(model.parameters[static_cast<std::size_t>(j)], p[j]);
  }
  ModelFit fit = score_model(model, p, data, count);
  fit.note = status_text(status);
  if (!fit.fitted) return refuse("not fitted: the error is not finite at the solution");

  if (fit.degrees_of_freedom > 0) standard_errors(f, model, best, p, fit);
  return fit;
}

std::vector<std::size_t> ranking(const std::vector<ModelFit>& fits, bool by_aicc) {
  auto metric = [&](const ModelFit& f) {
    const double m = by_aicc ? f.aicc : f.rmse;
    return f.fitted && std::isfinite(m) ? m : std::numeric_limits<double>::infinity();
  };
  std::vector<std::size_t> order(fits.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return metric(fits[a]) < metric(fits[b]); });
  return order;
}

}  // namespace screendem
