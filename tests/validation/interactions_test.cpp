// Laws per material pair (issue 19, [[interactions]]) through `screendem run`: each wall and the
// deck meet the particles with the law of their two materials (contact.wall's when the pair is
// not given): the restitution of each pair's linear law, and with Hertz-Mindlin each pair's E*
// from its two materials (the contact time by Hertz's closed form); particles of two materials
// meet each other by their pair's law ([contact]'s when the pair is not given), and the stiffest
// pair sets the automatic time step.

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

constexpr double pi = std::numbers::pi;

std::filesystem::path run(const std::string& name, const std::string& config) {
  const auto out = fresh_output_dir(name);
  const auto r = run_screendem({"run", config_path(config), "--out", out.string(), "--quiet"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

using Trace = std::map<std::string, std::vector<double>>;

// A contact's duration from a trace of every step whose rows run through `beads` beads: from the
// first to the last zero of overlap_at(k) (k a step's first row), each interpolated between steps.
template <class Overlap>
double duration_in_trace(const Trace& trace, std::size_t beads, Overlap overlap_at) {
  std::vector<double> t, overlap;
  for (std::size_t k = 0; k + beads <= trace.at("t").size(); k += beads) {
    t.push_back(trace.at("t")[k]);
    overlap.push_back(overlap_at(k));
  }
  double start = 0.0, end = 0.0;
  for (std::size_t k = 0; k + 1 < t.size(); ++k) {
    const double cross = t[k] + (t[k + 1] - t[k]) * overlap[k] / (overlap[k] - overlap[k + 1]);
    if (overlap[k] <= 0.0 && overlap[k + 1] > 0.0) start = cross;
    if (overlap[k] > 0.0 && overlap[k + 1] <= 0.0) end = cross;
  }
  return end - start;
}

// Hertz's elastic contact time 2.943 overlap_max / v.
double hertz_duration(double e_star, double reduced_mass, double reduced_radius, double v) {
  return 2.943 *
         std::pow(15.0 * reduced_mass * v * v / (16.0 * e_star * std::sqrt(reduced_radius)), 0.4) /
         v;
}

double e_star(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}

TEST(Interactions, EachWallReboundsWithItsOwnPairsRestitution) {
  // bead 0 on the steel floor (contact.wall: e = 0.8), bead 1 on the rubber wall (its pair's
  // [[interactions]]: e = 0.3, k_n = 2e4 N/m), both at 1 m/s: the linear law's e to 1e-3
  const auto s =
      read_csv(run("interactions_walls", "validation/surface_materials.toml") / "final_state.csv");
  EXPECT_NEAR(s.at("vz")[0], 0.8, 1e-3);
  EXPECT_NEAR(s.at("vx")[1], 0.3, 1e-3);
}

TEST(Interactions, TheDeckMeetsTheParticlesWithItsMaterialsLaw) {
  // a bead on the plate of a polyurethane deck: glass on polyurethane's e = 0.3, not 0.8
  const auto s =
      read_csv(run("interactions_deck", "validation/deck_material.toml") / "final_state.csv");
  EXPECT_NEAR(s.at("vz")[0], 0.3, 3e-3);
}

TEST(Interactions, EachPairsHertzModuliComeFromItsTwoMaterials) {
  // glass (48 GPa, 0.2) on steel (210 GPa, 0.3) and on polyurethane (30 MPa, 0.45), elastic at
  // 1 m/s: the contact time 2.943 overlap_max / v with each pair's E*, within 1 %
  const auto out = run("interactions_hertz", "validation/surface_materials_hertz.toml");
  const auto trace = read_csv(out / "trace.csv");
  const double r = 0.005, m = 2500.0 * 4.0 / 3.0 * pi * r * r * r, v = 1.0;
  struct Case {
    std::size_t bead;
    const char* axis;
    double youngs, poisson;
  };
  std::vector<double> durations;
  for (const Case& c : {Case{0, "z", 2.1e11, 0.3}, Case{1, "x", 3.0e7, 0.45}}) {
    // rows alternate: bead 0, bead 1 at each step; the overlap r - (its distance from the wall)
    const double duration = duration_in_trace(
        trace, 2, [&](std::size_t k) { return r - trace.at(c.axis)[k + c.bead]; });
    EXPECT_NEAR(duration / hertz_duration(e_star(4.8e10, 0.2, c.youngs, c.poisson), m, r, v), 1.0,
                0.01)
        << c.axis;
    durations.push_back(duration);
  }
  EXPECT_GT(durations[1] / durations[0], 10.0);  // the soft wall's contact is the long one
}

TEST(ParticleMaterials, EachPairOfMaterialsPartsWithItsOwnLawsRestitution) {
  // head-on at 1 m/s relative: glass on glass by [contact] (e = 0.9), glass on rubber and rubber
  // on rubber by their [[interactions]] entries (glass on rubber's e defaults to [contact]'s 0.9,
  // not [contact.wall]'s 0.2; rubber on rubber's 0.3): e = (v_b' - v_a') / 1 m/s, the linear
  // law's restitution to 1e-3 as against the walls above
  const auto s =
      read_csv(run("particle_materials", "validation/particle_materials.toml") / "final_state.csv");
  struct Pair {
    std::size_t a, b;
    double restitution;
  };
  for (const Pair& p : {Pair{0, 1, 0.9}, Pair{2, 3, 0.9}, Pair{4, 5, 0.3}})
    EXPECT_NEAR(s.at("vx")[p.b] - s.at("vx")[p.a], p.restitution, 1e-3) << "ids " << p.a;
  // and the steel floor by each bead's material: glass by [contact.wall] (e = 0.2), rubber by the
  // rubber-steel entry (e = 0.7)
  EXPECT_NEAR(s.at("vz")[6], 0.2, 1e-3);
  EXPECT_NEAR(s.at("vz")[7], 0.7, 1e-3);
}

TEST(ParticleMaterials, TheStiffestPairOfMaterialsSetsTheTimeStep) {
  // rubber on rubber 1000 times stiffer: its contact (T_c = pi / sqrt(k/m* - zeta^2 k/m*)) is the
  // shortest, and the automatic step is its T_c / 50
  std::string text = file_text(config_path("validation/particle_materials.toml"));
  const std::string soft = "normal_stiffness = 1.0e4";
  ASSERT_NE(text.find(soft), std::string::npos);
  text.replace(text.find(soft), soft.size(), "normal_stiffness = 1.0e7");
  const auto check = run_screendem({"check", write_config("stiff_pair", text), "--json"});
  ASSERT_EQ(check.exit_code, 0) << check.output;
  const auto j = nlohmann::json::parse(check.output);
  const double m = 1100.0 * 4.0 / 3.0 * pi * 0.005 * 0.005 * 0.005 / 2.0;  // rubber on rubber
  const double zeta = -std::log(0.3) / std::sqrt(pi * pi + std::log(0.3) * std::log(0.3));
  const double duration = pi / (std::sqrt(1.0e7 / m) * std::sqrt(1.0 - zeta * zeta));
  EXPECT_NEAR(j["shortest_contact_duration_s"].get<double>() / duration, 1.0, 1e-9);
  EXPECT_NEAR(j["time_step_s"].get<double>() / (duration / 50.0), 1.0, 1e-9);
}

TEST(ParticleMaterials, EachHertzContactTakesItsOwnPairsModuli) {
  // glass (48 GPa, 0.2) and steel (210 GPa, 0.3), elastic at 1 m/s: glass and steel on the steel
  // floor, and glass on steel head-on; each contact lasts 2.943 overlap_max / v with its own E*,
  // R* and m*, within 1 %
  const auto out = run("particle_materials_hertz", "validation/particle_materials_hertz.toml");
  const auto trace = read_csv(out / "trace.csv");
  const double r = 0.005, v = 1.0, volume = 4.0 / 3.0 * pi * r * r * r;
  const double glass = 2500.0 * volume, steel = 7800.0 * volume;
  const double glass_steel = e_star(4.8e10, 0.2, 2.1e11, 0.3);
  const double steel_steel = e_star(2.1e11, 0.3, 2.1e11, 0.3);
  // the rows run through the four beads at every step
  auto duration = [&](auto overlap_at) { return duration_in_trace(trace, 4, overlap_at); };
  auto hertz = [&](double es, double reduced_mass, double reduced_radius) {
    return hertz_duration(es, reduced_mass, reduced_radius, v);
  };
  const auto& z = trace.at("z");
  const auto& x = trace.at("x");
  EXPECT_NEAR(duration([&](std::size_t k) { return r - z[k]; }) / hertz(glass_steel, glass, r), 1.0,
              0.01);
  EXPECT_NEAR(duration([&](std::size_t k) { return r - z[k + 1]; }) / hertz(steel_steel, steel, r),
              1.0, 0.01);
  EXPECT_NEAR(duration([&](std::size_t k) { return 2.0 * r - (x[k + 3] - x[k + 2]); }) /
                  hertz(glass_steel, glass * steel / (glass + steel), 0.5 * r),
              1.0, 0.01);
}

TEST(MixedLaws, EachPairMeetsByItsOwnKindOfLaw) {
  // Hertz-Mindlin particles ([contact], elastic) with linear entries against a polyurethane wall
  // (e = 0.3) and between glass and rubber (e = 0.5), at 1 m/s: the linear ones' restitution to
  // 1e-3, and the glass bead on the steel floor Hertz's contact time within 1 %
  const auto out = run("mixed_laws", "validation/mixed_laws.toml");
  const auto s = read_csv(out / "final_state.csv");
  EXPECT_NEAR(s.at("vx")[1], 0.3, 1e-3);
  EXPECT_NEAR(s.at("vx")[3] - s.at("vx")[2], 0.5, 1e-3);
  EXPECT_NEAR(s.at("vz")[0], 1.0, 1e-3);  // elastic
  const auto trace = read_csv(out / "trace.csv");
  const double r = 0.005, m = 2500.0 * 4.0 / 3.0 * pi * r * r * r;
  const double duration =
      duration_in_trace(trace, 4, [&](std::size_t k) { return r - trace.at("z")[k]; });
  EXPECT_NEAR(duration / hertz_duration(e_star(4.8e10, 0.2, 2.1e11, 0.3), m, r, 1.0), 1.0, 0.01);
}

}  // namespace
}  // namespace screendem::testing
