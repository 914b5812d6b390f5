#include "study/accuracy_sweep.hpp"

#include <fmt/format.h>

#include <cmath>

#include "io/scene_config.hpp"

namespace screendem {
namespace {

bool same(double a, double b) {
  return std::abs(a - b) <= 1e-12 * std::abs(b);
}

bool same(const NumericalSettings& a, const NumericalSettings& b) {
  return same(a.time_step_fraction, b.time_step_fraction) &&
         same(a.stiffness_factor, b.stiffness_factor) && same(a.skin, b.skin);
}

std::string step_name(double fraction) {
  return fmt::format("dt=Tc_{:g}", 1.0 / fraction);
}

}  // namespace

std::vector<AccuracyCase> accuracy_cases(const SweepBasis& basis) {
  const NumericalSettings configured{basis.time_step_fraction, 1.0, basis.skin};
  std::vector<AccuracyCase> cases;
  auto add = [&](std::string name, NumericalSettings s) {
    for (const auto& c : cases)
      if (same(c.settings, s)) return;
    cases.push_back({std::move(name), s});
  };
  add("reference", {reference_time_step_fraction, 1.0, basis.skin});
  add(step_name(basis.time_step_fraction), configured);
  for (double n : {10.0, 20.0, 30.0, 50.0, 100.0})
    add(step_name(1.0 / n), {1.0 / n, 1.0, basis.skin});
  // softening, the common practice to afford big screens: the automatic step grows as 1/sqrt(k)
  for (double fraction : {basis.time_step_fraction, 0.1})
    for (double soft : {0.3, 0.1, 0.03, 0.01}) {
      std::string name = fmt::format("soft={:g}", soft);
      if (!same(fraction, basis.time_step_fraction)) name += "_" + step_name(fraction);
      add(name, {fraction, soft, basis.skin});
    }
  // the skin changes the cost (rebuilds against pairs checked), not the physics
  for (double factor : {0.5, 2.0}) {
    const double skin = factor * basis.skin;
    add(fmt::format("skin={:g}mm", skin * 1e3), {basis.time_step_fraction, 1.0, skin});
  }
  return cases;
}

nlohmann::json sweep_json(const SweepBasis& basis, const std::vector<AccuracyCase>& cases) {
  nlohmann::json j;
  j["config"] = std::filesystem::absolute(basis.config).string();
  j["time_step_fraction"] = basis.time_step_fraction;
  j["normal_stiffness"] = basis.normal_stiffness;
  j["wall_normal_stiffness"] =
      basis.wall_stiffness ? nlohmann::json(*basis.wall_stiffness) : nlohmann::json();
  j["youngs_moduli"] = basis.youngs_moduli;
  nlohmann::json pairs = nlohmann::json::array();
  for (const auto& k : basis.interaction_stiffness)
    pairs.push_back(k ? nlohmann::json(*k) : nlohmann::json());
  j["interaction_normal_stiffness"] = pairs;
  j["skin"] = basis.skin;
  j["overrides"] = basis.overrides;
  j["replicates"] = basis.replicates;
  for (const AccuracyCase& c : cases)
    j["cases"].push_back({{"name", c.name},
                          {"time_step_fraction", c.settings.time_step_fraction},
                          {"stiffness_factor", c.settings.stiffness_factor},
                          {"skin", c.settings.skin}});
  return j;
}

void read_sweep_json(const nlohmann::json& j, SweepBasis& basis, std::vector<AccuracyCase>& cases) {
  try {
    basis.config = j.at("config").get<std::string>();
    basis.time_step_fraction = j.at("time_step_fraction").get<double>();
    basis.normal_stiffness = j.at("normal_stiffness").get<double>();
    basis.wall_stiffness.reset();
    if (!j.at("wall_normal_stiffness").is_null())
      basis.wall_stiffness = j.at("wall_normal_stiffness").get<double>();
    basis.youngs_moduli = j.value("youngs_moduli", std::vector<double>{});
    basis.interaction_stiffness.clear();
    for (const auto& k : j.value("interaction_normal_stiffness", nlohmann::json::array()))
      basis.interaction_stiffness.push_back(k.is_null() ? std::nullopt
                                                        : std::optional(k.get<double>()));
    basis.skin = j.at("skin").get<double>();
    basis.overrides = j.at("overrides").get<std::vector<std::string>>();
    basis.replicates = j.at("replicates").get<int>();
    cases.clear();
    for (const auto& c : j.at("cases"))
      cases.push_back({c.at("name").get<std::string>(),
                       {c.at("time_step_fraction").get<double>(),
                        c.at("stiffness_factor").get<double>(), c.at("skin").get<double>()}});
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(std::string("not an accuracy sweep's description: ") + e.what());
  }
}

bool same_settings(const SweepBasis& a, const SweepBasis& b) {
  return a.time_step_fraction == b.time_step_fraction && a.normal_stiffness == b.normal_stiffness &&
         a.wall_stiffness == b.wall_stiffness && a.youngs_moduli == b.youngs_moduli &&
         a.interaction_stiffness == b.interaction_stiffness && a.skin == b.skin;
}

void apply_settings(toml::table& config, const SweepBasis& basis,
                    const NumericalSettings& settings) {
  const std::string origin = "accuracy";
  assign_value(config, "simulation.time_step", toml::value<std::string>("auto"), origin);
  assign_value(config, "simulation.time_step_fraction",
               toml::value<double>(settings.time_step_fraction), origin);
  assign_value(config, "simulation.skin", toml::value<double>(settings.skin), origin);
  // Hertz-Mindlin laws soften with the materials' moduli, linear ones with their stiffnesses (a
  // scene may have both kinds, pair by pair)
  for (std::size_t m = 0; m < basis.youngs_moduli.size(); ++m)
    if (basis.youngs_moduli[m] > 0.0)
      assign_value(config, fmt::format("materials.{}.youngs_modulus", m),
                   toml::value<double>(basis.youngs_moduli[m] * settings.stiffness_factor), origin);
  if (basis.normal_stiffness > 0.0)  // [contact] is linear
    assign_value(config, "contact.normal_stiffness",
                 toml::value<double>(basis.normal_stiffness * settings.stiffness_factor), origin);
  if (basis.wall_stiffness)
    assign_value(config, "contact.wall.normal_stiffness",
                 toml::value<double>(*basis.wall_stiffness * settings.stiffness_factor), origin);
  for (std::size_t k = 0; k < basis.interaction_stiffness.size(); ++k)
    if (basis.interaction_stiffness[k])
      assign_value(config, fmt::format("interactions.{}.normal_stiffness", k),
                   toml::value<double>(*basis.interaction_stiffness[k] * settings.stiffness_factor),
                   origin);
}

toml::table accuracy_study(const SweepBasis& basis, const std::vector<AccuracyCase>& cases,
                           const std::string& name) {
  toml::table study;
  study.insert("name", name);
  study.insert("base", std::filesystem::absolute(basis.config).string());
  study.insert("out", ".");
  study.insert("replicates", static_cast<std::int64_t>(basis.replicates));
  toml::table set;
  // the sweep compares the screen's results: no snapshots, no fits of its own
  assign_value(set, "output.snapshot_interval", toml::value<double>(0.0), name);
  assign_value(set, "analysis.fit", toml::value<bool>(false), name);
  for (const auto& assignment : basis.overrides) apply_override(set, assignment, "--set");
  if (basis.end_time)
    assign_value(set, "simulation.end_time", toml::value<double>(*basis.end_time), name);
  study.insert("set", std::move(set));
  toml::array entries;
  for (const AccuracyCase& c : cases) {
    toml::table values;
    apply_settings(values, basis, c.settings);
    toml::table entry;
    entry.insert("name", c.name);
    entry.insert("set", std::move(values));
    entries.push_back(std::move(entry));
  }
  study.insert("cases", std::move(entries));
  return study;
}

}  // namespace screendem
