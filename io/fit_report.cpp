#include "io/fit_report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "analysis/spatial_models.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_table.hpp"
#include "io/results_output.hpp"

namespace screendem {
namespace {

namespace fs = std::filesystem;

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

nlohmann::json fit_entry(const ModelFit& f) {
  nlohmann::json parameters = nlohmann::json::array();
  for (const auto& p : f.parameters)
    parameters.push_back({{"name", p.name},
                          {"value", number_or_null(p.value)},
                          {"standard_error", number_or_null(p.standard_error)}});
  return {{"key", f.key},
          {"name", f.name},
          {"fitted", f.fitted},
          {"note", f.note},
          {"parameters", parameters},
          {"points", f.points},
          {"parameter_count", f.parameter_count},
          {"degrees_of_freedom", f.degrees_of_freedom},
          {"sse", number_or_null(f.sse)},
          {"rmse", number_or_null(f.rmse)},
          {"r_squared", number_or_null(f.r_squared)},
          {"aicc", number_or_null(f.aicc)},
          {"max_abs_error", number_or_null(f.max_abs_error)}};
}

nlohmann::json keys_in(const std::vector<ModelFit>& fits, const std::vector<std::size_t>& order) {
  nlohmann::json keys = nlohmann::json::array();
  for (std::size_t k : order)
    if (fits[k].fitted) keys.push_back(fits[k].key);
  return keys;
}

// n points from a to b
std::vector<double> grid(double a, double b, int n) {
  std::vector<double> v;
  for (int k = 0; k < n; ++k) v.push_back(a + (b - a) * k / (n - 1));
  return v;
}

double curve_end(const ScreeningData& data, const ScreeningFit& fit) {
  return std::max(data.screen.deck_length, fit.prediction ? fit.prediction->deck_length : 0.0);
}

std::vector<double> diameter_grid(const ScreeningData& data) {
  const auto& d = data.screen.diameters;
  const double lo = 0.5 * *std::min_element(d.begin(), d.end());
  const double hi = 1.25 * std::max(*std::max_element(d.begin(), d.end()), data.screen.aperture);
  return grid(lo, hi, 121);
}

void write_curve(const fs::path& file, const std::string& x_name,
                 const std::vector<std::string>& names, const std::vector<double>& x,
                 const std::function<double(std::size_t column, double x)>& value) {
  write_atomically(file, [&](std::ostream& s) {
    s << x_name;
    for (const auto& n : names) s << "," << n;
    s << "\n";
    for (double v : x) {
      s << csv_number(v);
      for (std::size_t c = 0; c < names.size(); ++c) s << "," << csv_number(value(c, v));
      s << "\n";
    }
  });
}

// The shared law of a fitted model at any diameter: the classes of the run, and tracers (fed with
// fraction 0) at the given diameters, at x = L
std::vector<double> shared_law_partition(const ScreeningData& data, const ModelFit& fit,
                                         const std::vector<double>& diameters, double length) {
  ScreenClasses extended = data.screen;
  for (double d : diameters) {
    extended.diameters.push_back(d);
    extended.feed_fractions.push_back(0.0);
  }
  const ProcessModel model = spatial_model(fit.key, extended, data.retained);
  std::vector<double> t;
  for (std::size_t k = 0; k < diameters.size(); ++k)
    t.push_back(model.value(fit.values, {static_cast<int>(data.screen.classes() + k), length}));
  return t;
}

std::string label(const ScreeningData& data, std::size_t c) {
  return class_label(data.screen.diameters[c]);
}

}  // namespace

nlohmann::json fit_json(const ScreeningData& data, const ScreeningFit& fit) {
  nlohmann::json j;
  j["aperture_m"] = data.screen.aperture;
  j["wire_diameter_m"] = data.screen.wire_diameter;
  j["deck_length_m"] = data.screen.deck_length;
  j["fit_length_m"] = fit.fit_length;
  j["classes"] = nlohmann::json::array();
  for (std::size_t c = 0; c < data.screen.classes(); ++c)
    j["classes"].push_back({{"diameter_m", data.screen.diameters[c]},
                            {"feed_fraction", data.screen.feed_fractions[c]}});
  j["spatial"] = nlohmann::json::array();
  for (const auto& f : fit.spatial) j["spatial"].push_back(fit_entry(f));
  j["separation"] = nlohmann::json::array();
  for (const auto& f : fit.separation) j["separation"].push_back(fit_entry(f));
  j["ranking"] = {{"spatial",
                   {{"by_rmse", keys_in(fit.spatial, fit.spatial_by_rmse)},
                    {"by_aicc", keys_in(fit.spatial, fit.spatial_by_aicc)}}},
                  {"separation",
                   {{"by_rmse", keys_in(fit.separation, fit.separation_by_rmse)},
                    {"by_aicc", keys_in(fit.separation, fit.separation_by_aicc)}}}};
  j["prediction"] = nullptr;
  if (fit.prediction) {
    const Prediction& p = *fit.prediction;
    nlohmann::json models = nlohmann::json::array();
    for (const auto& m : p.models) {
      nlohmann::json retained = nlohmann::json::array(), difference = nlohmann::json::array();
      for (std::size_t c = 0; c < m.retained.size(); ++c) {
        retained.push_back(number_or_null(m.retained[c]));
        difference.push_back(number_or_null(m.retained[c] - p.simulated[c]));
      }
      models.push_back({{"key", m.key},
                        {"shared_law", m.shared_law},
                        {"partition_numbers", retained},
                        {"difference_from_simulated", difference}});
    }
    nlohmann::json simulated = nlohmann::json::array();
    for (double v : p.simulated) simulated.push_back(number_or_null(v));
    j["prediction"] = {
        {"deck_length_m", p.deck_length}, {"simulated_retained", simulated}, {"models", models}};
  }
  return j;
}

void write_fit_files(const fs::path& directory, const ScreeningData& data,
                     const ScreeningFit& fit) {
  const fs::path dir = directory / "fit";
  fs::create_directories(dir);
  std::vector<std::string> retained_names;
  for (std::size_t c = 0; c < data.screen.classes(); ++c)
    retained_names.push_back("retained_" + label(data, c));
  const std::vector<double> x = grid(0.0, curve_end(data, fit), 101);
  for (std::size_t k = 0; k < fit.spatial.size(); ++k) {
    if (!fit.spatial[k].fitted) continue;
    const ProcessModel& m = fit.spatial_models[k];
    const Eigen::VectorXd& p = fit.spatial[k].values;
    write_curve(dir / (m.key + ".csv"), "x_m", retained_names, x, [&](std::size_t c, double at) {
      return m.value(p, {static_cast<int>(c), at});
    });
  }
  const std::vector<double> d = diameter_grid(data);
  for (std::size_t k = 0; k < fit.separation.size(); ++k) {
    if (!fit.separation[k].fitted) continue;
    const ProcessModel& m = fit.separation_models[k];
    const Eigen::VectorXd& p = fit.separation[k].values;
    if (m.key == "S10") {  // K4 per class: at the classes' diameters only
      write_atomically(dir / "S10.csv", [&](std::ostream& s) {
        s << "diameter_m,partition_number\n";
        for (std::size_t c = 0; c < data.screen.classes(); ++c)
          s << csv_number(data.screen.diameters[c]) << ","
            << csv_number(m.value(p, {static_cast<int>(c), data.screen.diameters[c]})) << "\n";
      });
      continue;
    }
    write_curve(dir / (m.key + ".csv"), "diameter_m", {"partition_number"}, d,
                [&](std::size_t, double at) {
                  return m.value(p, {0, at});
                });
  }
  if (fit.prediction) {
    const Prediction& p = *fit.prediction;
    write_atomically(dir / "prediction.csv", [&](std::ostream& s) {
      s << "diameter_m,simulated";
      for (const auto& m : p.models) s << "," << m.key;
      s << "\n";
      for (std::size_t c = 0; c < data.screen.classes(); ++c) {
        s << csv_number(data.screen.diameters[c]) << "," << csv_number(p.simulated[c]);
        for (const auto& m : p.models) s << "," << csv_number(m.retained[c]);
        s << "\n";
      }
    });
    std::vector<std::string> shared;
    std::vector<std::vector<double>> curves;
    for (std::size_t k = 0; k < fit.spatial.size(); ++k)
      if (fit.spatial[k].fitted && is_shared_law(fit.spatial[k].key)) {
        shared.push_back(fit.spatial[k].key);
        curves.push_back(shared_law_partition(data, fit.spatial[k], d, p.deck_length));
      }
    write_atomically(dir / "prediction_partition.csv", [&](std::ostream& s) {
      s << "diameter_m";
      for (const auto& key : shared) s << "," << key;
      s << "\n";
      for (std::size_t k = 0; k < d.size(); ++k) {
        s << csv_number(d[k]);
        for (const auto& curve : curves) s << "," << csv_number(curve[k]);
        s << "\n";
      }
    });
  }
  write_atomically(directory / "fit.json",
                   [&](std::ostream& s) { s << fit_json(data, fit).dump(2) << "\n"; });
}

std::string fit_table(const fs::path& directory, const ScreeningData& data,
                      const ScreeningFit& fit) {
  std::string out;
  auto line = [&](const std::string& s) { out += s + "\n"; };
  std::vector<std::string> labels;
  for (std::size_t c = 0; c < data.screen.classes(); ++c) labels.push_back(label(data, c));
  line(fmt::format(
      "screendem fit {}: {} size classes ({}), aperture {:g} mm, wire {:g} mm, deck "
      "{:g} m",
      directory.string(), data.screen.classes(), fmt::join(labels, ", "),
      data.screen.aperture * 1e3, data.screen.wire_diameter * 1e3, data.screen.deck_length));
  auto family = [&](const std::string& title, const std::vector<ModelFit>& fits,
                    const std::vector<std::size_t>& by_rmse,
                    const std::vector<std::size_t>& by_aicc) {
    line("");
    line(title);
    line(fmt::format("  {:<4} {:<58} {:>3} {:>4} {:>10} {:>10} {:>9} {:>10} {:>10}", "key", "model",
                     "p", "dof", "SSE", "RMSE", "R2", "AICc", "max|e|"));
    for (const auto& f : fits) {
      if (!f.fitted) {
        line(fmt::format("  {:<4} {:<58} {}", f.key, f.name, f.note));
        continue;
      }
      line(
          fmt::format("  {:<4} {:<58} {:>3} {:>4} {:>10.3e} {:>10.3e} {:>9.5f} {:>10.2f} {:>10.3e}",
                      f.key, f.name, f.parameter_count, f.degrees_of_freedom, f.sse, f.rmse,
                      f.r_squared, f.aicc, f.max_abs_error));
    }
    std::vector<std::string> a, b;
    for (std::size_t k : by_rmse)
      if (fits[k].fitted) a.push_back(fits[k].key);
    for (std::size_t k : by_aicc)
      if (fits[k].fitted && std::isfinite(fits[k].aicc)) b.push_back(fits[k].key);
    line(fmt::format("  ranked by RMSE: {}", fmt::join(a, " ")));
    line(fmt::format("  ranked by AICc: {}", fmt::join(b, " ")));
  };
  family(fmt::format("spatial models, fitted to R_i(x): {} points on 0 < x <= {:g} m",
                     fit.spatial.empty() ? 0 : fit.spatial.front().points, fit.fit_length),
         fit.spatial, fit.spatial_by_rmse, fit.spatial_by_aicc);
  family(fmt::format("separation curves, fitted to T(d_i): {} points", data.partition.size()),
         fit.separation, fit.separation_by_rmse, fit.separation_by_aicc);
  if (data.partition.size() <= 10)
    line(
        fmt::format("  note: {} points; a curve of p parameters keeps {} - p degrees of freedom, "
                    "and with one or two of them a close fit says little",
                    data.partition.size(), data.partition.size()));
  line("");
  line("parameters (value +- standard error)");
  for (const auto* fits : {&fit.spatial, &fit.separation})
    for (const auto& f : *fits) {
      if (!f.fitted || f.parameter_count == 0) continue;  // S10: K4's
      std::vector<std::string> values;
      for (const auto& p : f.parameters)
        values.push_back(
            std::isfinite(p.standard_error)
                ? fmt::format("{} = {:.6g} +- {:.2g}", p.name, p.value, p.standard_error)
                : fmt::format("{} = {:.6g}", p.name, p.value));
      line(fmt::format("  {}: {}", f.key, fmt::join(values, ", ")));
    }
  if (fit.prediction) {
    const Prediction& p = *fit.prediction;
    line("");
    line(fmt::format(
        "prediction for a deck of {:g} m: partition numbers T_i = R_i(L) of the spatial "
        "models fitted on x <= {:g} m",
        p.deck_length, fit.fit_length));
    std::string header = fmt::format("  {:<8} {:>10}", "class", "simulated");
    for (const auto& m : p.models) header += fmt::format(" {:>9}", m.key);
    line(header);
    for (std::size_t c = 0; c < data.screen.classes(); ++c) {
      std::string row =
          fmt::format("  {:<8} {:>10}", labels[c],
                      std::isfinite(p.simulated[c]) ? fmt::format("{:.4f}", p.simulated[c]) : "-");
      for (const auto& m : p.models) row += fmt::format(" {:>9.4f}", m.retained[c]);
      line(row);
    }
    const bool compared = std::any_of(p.simulated.begin(), p.simulated.end(),
                                      [](double v) { return std::isfinite(v); });
    if (compared) {
      std::string row = fmt::format("  {:<19}", "max |difference|");
      for (const auto& m : p.models) {
        double worst = 0.0;
        for (std::size_t c = 0; c < m.retained.size(); ++c)
          if (std::isfinite(p.simulated[c]))
            worst = std::max(worst, std::abs(m.retained[c] - p.simulated[c]));
        row += fmt::format(" {:>9.4f}", worst);
      }
      line(row);
    } else {
      line("  (the simulated deck is shorter: no simulated values to compare with)");
    }
  }
  return out;
}

}  // namespace screendem
