#include "analysis/spatial_models.hpp"

#include <algorithm>
#include <cmath>

namespace screendem {
namespace {

// (1 - exp(-z)) / z, exact near 0
double relative_expm1(double z) {
  return z == 0.0 ? 1.0 : -std::expm1(-z) / z;
}

// What the data say of each class, for the starting values: the rate of a first-order decay
// through its last point, and the largest x.
struct DataHints {
  std::vector<double> first_order_rate;
  double x_max = 0.0;
};

DataHints hints_of(const ScreenClasses& screen, const ModelData& data) {
  DataHints h;
  const std::size_t classes = screen.classes();
  std::vector<double> last_x(classes, 0.0), last_r(classes, 1.0);
  const bool measured = data.values.size() == data.points.size();  // else points only
  for (std::size_t k = 0; k < data.size(); ++k) {
    const auto c = static_cast<std::size_t>(data.points[k].size_class);
    h.x_max = std::max(h.x_max, data.points[k].x);
    if (c < classes && data.points[k].x >= last_x[c]) {
      last_x[c] = data.points[k].x;
      last_r[c] = measured ? data.values[k] : 0.5;
    }
  }
  if (h.x_max <= 0.0) h.x_max = screen.deck_length > 0.0 ? screen.deck_length : 1.0;
  for (std::size_t c = 0; c < classes; ++c) {
    const double x = last_x[c] > 0.0 ? last_x[c] : h.x_max;
    h.first_order_rate.push_back(-std::log(std::clamp(last_r[c], 1e-3, 0.999)) / x);
  }
  return h;
}

std::string indexed(const std::string& name, std::size_t c) {
  return name + "_" + std::to_string(c + 1);
}

// (1 - d/w)^a, 0 for d >= w (the shared laws)
double open_fraction(double d, double w, double a) {
  return d >= w ? 0.0 : std::pow(1.0 - d / w, a);
}

// The conjugate two-step model in a form without cancellation when ks and kp are close:
// R = e^(-ks x) + ks x e^(-ks x) (1 - e^(-(kp - ks) x)) / ((kp - ks) x)
double two_step(double ks, double kp, double x) {
  if (kp < ks) std::swap(ks, kp);
  const double e = std::exp(-ks * x);
  return e + ks * x * e * relative_expm1((kp - ks) * x);
}

ProcessModel first_order(const ScreenClasses& s, const DataHints& h) {
  ProcessModel m{"K1", "first order", ModelFamily::spatial, {}, {}, {}};
  for (std::size_t c = 0; c < s.classes(); ++c)
    m.parameters.push_back({indexed("k", c), 0.0, unbounded, h.first_order_rate[c]});
  m.value = [](const Eigen::VectorXd& p, const ModelPoint& at) {
    return std::exp(-p[at.size_class] * at.x);
  };
  return m;
}

ProcessModel stretched_exponential(const ScreenClasses& s, const DataHints& h) {
  ProcessModel m{"K2", "stretched exponential (Weibull)", ModelFamily::spatial, {}, {}, {}};
  const auto n = static_cast<int>(s.classes());
  for (std::size_t c = 0; c < s.classes(); ++c)
    m.parameters.push_back({indexed("k", c), 0.0, unbounded, h.first_order_rate[c]});
  for (std::size_t c = 0; c < s.classes(); ++c)
    m.parameters.push_back({indexed("n", c), 0.05, 20.0, 1.0});
  m.value = [n](const Eigen::VectorXd& p, const ModelPoint& at) {
    return std::exp(-p[at.size_class] * std::pow(at.x, p[n + at.size_class]));
  };
  return m;
}

ProcessModel conjugate_two_step(const ScreenClasses& s, const DataHints& h) {
  ProcessModel m{"K3", "conjugate two-step (stratification, passage)", ModelFamily::spatial, {}, {},
                 {}};
  const auto n = static_cast<int>(s.classes());
  for (std::size_t c = 0; c < s.classes(); ++c)
    m.parameters.push_back({indexed("ks", c), 0.0, unbounded, 1.5 * h.first_order_rate[c]});
  for (std::size_t c = 0; c < s.classes(); ++c)
    m.parameters.push_back({indexed("kp", c), 0.0, unbounded, 6.0 * h.first_order_rate[c]});
  m.value = [n](const Eigen::VectorXd& p, const ModelPoint& at) {
    return two_step(p[at.size_class], p[n + at.size_class], at.x);
  };
  m.canonical = [n](Eigen::VectorXd& p) {
    for (int c = 0; c < n; ++c)
      if (p[c] > p[n + c]) std::swap(p[c], p[n + c]);
  };
  return m;
}

// K4 and K4s share the regimes; rates(p) gives the crowded and separated rates and x* of p
template <class Rates>
std::function<double(const Eigen::VectorXd&, const ModelPoint&)> ferrara_value(
    const ScreenClasses& s, Rates rates) {
  return [f = s.feed_fractions, rates](const Eigen::VectorXd& p, const ModelPoint& at) {
    std::vector<double> k, k_separated;
    double x_star = 0.0;
    rates(p, k, k_separated, x_star);
    return ferrara_retained(f, k, k_separated, x_star,
                            at.x)[static_cast<std::size_t>(at.size_class)];
  };
}

ProcessModel crowded_separated(const ScreenClasses& s, const DataHints& h) {
  ProcessModel m{"K4", "crowded then separated (Ferrara)", ModelFamily::spatial, {}, {}, {}};
  const std::size_t n = s.classes();
  for (std::size_t c = 0; c < n; ++c)
    m.parameters.push_back({indexed("k", c), 0.0, unbounded, 0.5 * h.first_order_rate[c]});
  for (std::size_t c = 0; c < n; ++c)
    m.parameters.push_back({indexed("k_sep", c), 0.0, unbounded, h.first_order_rate[c]});
  m.parameters.push_back({"x_star", 0.0, 2.0 * h.x_max, 0.3 * h.x_max});
  m.value = ferrara_value(s, [n](const Eigen::VectorXd& p, std::vector<double>& k,
                                 std::vector<double>& k_sep, double& x_star) {
    k.assign(p.data(), p.data() + n);
    k_sep.assign(p.data() + n, p.data() + 2 * n);
    x_star = p[static_cast<int>(2 * n)];
  });
  return m;
}

ProcessModel linear_then_exponential(const ScreenClasses& s, const DataHints& h) {
  ProcessModel m{"K7", "linear then exponential", ModelFamily::spatial, {}, {}, {}};
  const auto n = static_cast<int>(s.classes());
  for (std::size_t c = 0; c < s.classes(); ++c)
    m.parameters.push_back({indexed("x_star", c), 0.0, 2.0 * h.x_max, 0.3 * h.x_max});
  for (std::size_t c = 0; c < s.classes(); ++c)
    m.parameters.push_back(
        {indexed("R_star", c), 0.0, 1.0,
         std::clamp(std::exp(-0.3 * h.x_max * h.first_order_rate[c]), 0.05, 0.95)});
  m.value = [n](const Eigen::VectorXd& p, const ModelPoint& at) {
    const double x_star = p[at.size_class], r_star = p[n + at.size_class];
    const double c = (1.0 - r_star) / x_star;
    if (at.x <= x_star) return 1.0 - c * at.x;
    return r_star * std::exp(-c / r_star * (at.x - x_star));  // same value and slope at x*
  };
  return m;
}

ProcessModel first_order_shared(const ScreenClasses& s, const DataHints& h) {
  ProcessModel m{"K1s", "first order, shared law k0 (1 - d/w)^a", ModelFamily::spatial, {}, {}, {}};
  const double k0 = *std::max_element(h.first_order_rate.begin(), h.first_order_rate.end());
  m.parameters = {{"k0", 0.0, unbounded, 2.0 * k0}, {"a", 0.05, 20.0, 1.0}};
  m.value = [d = s.diameters, w = s.aperture](const Eigen::VectorXd& p, const ModelPoint& at) {
    return std::exp(-p[0] * open_fraction(d[at.size_class], w, p[1]) * at.x);
  };
  return m;
}

ProcessModel stretched_exponential_shared(const ScreenClasses& s, const DataHints& h) {
  ProcessModel m{"K2s",
                 "stretched exponential, shared law k0 (1 - d/w)^a, one n",
                 ModelFamily::spatial,
                 {},
                 {},
                 {}};
  const double k0 = *std::max_element(h.first_order_rate.begin(), h.first_order_rate.end());
  m.parameters = {{"k0", 0.0, unbounded, 2.0 * k0}, {"a", 0.05, 20.0, 1.0}, {"n", 0.05, 20.0, 1.0}};
  m.value = [d = s.diameters, w = s.aperture](const Eigen::VectorXd& p, const ModelPoint& at) {
    return std::exp(-p[0] * open_fraction(d[at.size_class], w, p[1]) * std::pow(at.x, p[2]));
  };
  return m;
}

ProcessModel crowded_separated_shared(const ScreenClasses& s, const DataHints& h) {
  ProcessModel m{
      "K4s", "crowded then separated, shared law (1 - d/w)^nu", ModelFamily::spatial, {}, {}, {}};
  const double k0 = *std::max_element(h.first_order_rate.begin(), h.first_order_rate.end());
  m.parameters = {{"k", 0.0, unbounded, k0},
                  {"k_sep", 0.0, unbounded, 2.0 * k0},
                  {"nu", 0.05, 20.0, 1.0},
                  {"x_star", 0.0, 2.0 * h.x_max, 0.3 * h.x_max}};
  m.value = ferrara_value(
      s, [d = s.diameters, w = s.aperture](const Eigen::VectorXd& p, std::vector<double>& k,
                                           std::vector<double>& k_sep, double& x_star) {
        for (double di : d) {
          k.push_back(p[0] * open_fraction(di, w, p[2]));
          k_sep.push_back(p[1] * open_fraction(di, w, p[2]));
        }
        x_star = p[3];
      });
  return m;
}

}  // namespace

std::vector<double> ferrara_retained(const std::vector<double>& f, const std::vector<double>& k,
                                     const std::vector<double>& k_separated, double x_star,
                                     double x) {
  const std::size_t n = f.size();
  // crowded: R_i = e^(-k_i s) with x(s) = sum_j f_j s (1 - e^(-k_j s)) / (k_j s), increasing
  // and concave, x(s) <= s; Newton from s = x (left of the root) climbs to it monotonically
  const double crowded_x = std::min(x, x_star);
  double reach = 0.0;  // x(infinity): where all that can pass has passed
  bool unbounded_reach = false;
  for (std::size_t j = 0; j < n; ++j) {
    if (f[j] <= 0.0) continue;  // a tracer: carried along, no part of the bed
    if (k[j] > 0.0)
      reach += f[j] / k[j];
    else
      unbounded_reach = true;
  }
  std::vector<double> r(n, 0.0);
  if (!unbounded_reach && crowded_x >= reach) {
    // the passing classes are gone before x* (and stay gone); the others keep their flow
    for (std::size_t j = 0; j < n; ++j) r[j] = k[j] > 0.0 ? 0.0 : 1.0;
    return r;
  }
  double s = crowded_x;
  for (int iteration = 0; iteration < 200; ++iteration) {
    double distance = 0.0, slope = 0.0;  // x(s), and dx/ds = sum_j f_j e^(-k_j s)
    for (std::size_t j = 0; j < n; ++j) {
      distance += f[j] * s * relative_expm1(k[j] * s);
      slope += f[j] * std::exp(-k[j] * s);
    }
    const double step = (crowded_x - distance) / slope;
    s += step;
    if (!(std::abs(step) > 1e-15 * s)) break;
  }
  for (std::size_t j = 0; j < n; ++j)
    r[j] = std::exp(-k[j] * s - (x > x_star ? k_separated[j] * (x - x_star) : 0.0));
  return r;
}

std::vector<double> ferrara_flows(const std::vector<double>& f, const std::vector<double>& k,
                                  const std::vector<double>& k_separated, double x_star, double x) {
  std::vector<double> m = ferrara_retained(f, k, k_separated, x_star, x);
  for (std::size_t j = 0; j < m.size(); ++j) m[j] *= f[j];
  return m;
}

std::vector<ProcessModel> spatial_models(const ScreenClasses& screen, const ModelData& retained) {
  const DataHints h = hints_of(screen, retained);
  return {first_order(screen, h),
          stretched_exponential(screen, h),
          conjugate_two_step(screen, h),
          crowded_separated(screen, h),
          linear_then_exponential(screen, h),
          first_order_shared(screen, h),
          stretched_exponential_shared(screen, h),
          crowded_separated_shared(screen, h)};
}

ProcessModel spatial_model(const std::string& key, const ScreenClasses& screen,
                           const ModelData& retained) {
  return model_of_key(spatial_models(screen, retained), key);
}

}  // namespace screendem
