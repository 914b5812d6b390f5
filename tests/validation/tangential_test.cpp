// The tangential spring's order in dt (issue 15): an oblique impact on a fixed plane, head-on,
// sticking for most of the contact and sliding, at dt = T_c/25, /50, /100, /200 and every onset
// phase, through `screendem run`, against an independent fine-step (RK4, T_c/20000) integration of
// PHYSICS.md §2's law with the lever arm a = r - overlap/2. The spring that gained v_t dt with the
// velocity at the end of the step was first order (e_t off by 4.7 % at T_c/50 when sticking); the
// staggered spring with its contact-edge and normal-force-zero handling is second order down to a
// floor of a few 1e-4 (contacts starting and ending inside a step).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

constexpr double radius = 0.0025, density = 4000.0, kn = 1e6, restitution = 0.6, mu = 0.5;
constexpr double normal_speed = 3.9;

struct Rebound {
  double e_n, e_t, spin, duration;  // vz'/|vz|, contact-point velocity ratio, w_y after, s
};

// PHYSICS.md §2 for a sphere on the plane z = 0: x, z, v, w_y and the spring xi along x, by RK4;
// the spring is cut back to mu |F_n| / k_t after each step where it exceeds it.
Rebound reference(double tangential_speed) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double inertia = 0.4 * m * radius * radius, kt = 2.0 / 7.0 * kn;
  const double ln_e = std::log(restitution);
  const double zeta = -ln_e / std::sqrt(std::numbers::pi * std::numbers::pi + ln_e * ln_e);
  const double gamma = 2.0 * zeta * std::sqrt(m * kn);
  const double tc = std::numbers::pi / std::sqrt(kn / m - std::pow(gamma / (2 * m), 2));
  const double h = tc / 20000.0;
  struct State {
    double z, vz, vx, w, xi;
  };
  auto rate = [&](const State& s) {
    const double overlap = radius - s.z;
    State d{s.vz, 0.0, 0.0, 0.0, 0.0};
    if (!(overlap > 0.0)) return d;
    const double a = radius - 0.5 * overlap;
    const double fn = kn * overlap - gamma * s.vz;
    const double vt = s.vx - a * s.w;  // contact point: v + w x (-a z)
    const double ft = -kt * s.xi;
    d.vz = fn / m;
    d.vx = ft / m;
    d.w = -a * ft / inertia;  // (-a z) x (F_t x) = -a F_t y
    d.xi = vt;
    return d;
  };
  State s{radius, -normal_speed, tangential_speed, 0.0, 0.0};
  double t = 0.0, contact_time = 0.0;
  bool started = false;
  while (!(started && s.z > radius) && t < 10 * tc) {
    const State k1 = rate(s);
    auto add = [](const State& a, const State& b, double f) {
      return State{a.z + f * b.z, a.vz + f * b.vz, a.vx + f * b.vx, a.w + f * b.w, a.xi + f * b.xi};
    };
    const State k2 = rate(add(s, k1, h / 2));
    const State k3 = rate(add(s, k2, h / 2));
    const State k4 = rate(add(s, k3, h));
    s.z += h / 6 * (k1.z + 2 * k2.z + 2 * k3.z + k4.z);
    s.vz += h / 6 * (k1.vz + 2 * k2.vz + 2 * k3.vz + k4.vz);
    s.vx += h / 6 * (k1.vx + 2 * k2.vx + 2 * k3.vx + k4.vx);
    s.w += h / 6 * (k1.w + 2 * k2.w + 2 * k3.w + k4.w);
    s.xi += h / 6 * (k1.xi + 2 * k2.xi + 2 * k3.xi + k4.xi);
    t += h;
    const double overlap = radius - s.z;
    if (overlap > 0.0) {
      started = true;
      contact_time += h;
      const double fn = kn * overlap - gamma * s.vz;
      const double cap = mu * std::fabs(fn) / kt;
      if (std::fabs(s.xi) > cap) s.xi = std::copysign(cap, s.xi);
    } else {
      s.xi = 0.0;
    }
  }
  return {s.vz / normal_speed, (s.vx - radius * s.w) / tangential_speed, s.w, contact_time};
}

double automatic_contact_duration() {
  const auto c = run_screendem({"check", config_path("validation/oblique_wall.toml"), "--json"});
  return nlohmann::json::parse(c.output)["shortest_contact_duration_s"].get<double>();
}

Rebound simulated(double tangential_speed, double dt, double phi, const std::string& tag) {
  const auto out = fresh_output_dir("oblique_" + tag);
  const auto r = run_screendem(
      {"run", config_path("validation/oblique_wall.toml"), "--out", out.string(), "--quiet",
       "--set", fmt::format("simulation.time_step={:.17g}", dt), "--set",
       fmt::format("particles.0.velocity=[{:.17g}, 0.0, {:.17g}]", tangential_speed, -normal_speed),
       "--set",
       fmt::format("particles.0.position=[0.0, 0.0, {:.17g}]", radius + phi * normal_speed * dt)});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_csv(out / "final_state.csv");
  const auto trace = read_csv(out / "trace.csv");
  const auto& z = trace.at("z");
  const double steps =
      static_cast<double>(std::count_if(z.begin(), z.end(), [](double zi) { return zi < radius; }));
  const double vx = s.at("vx")[0], wy = s.at("wy")[0];
  return {s.at("vz")[0] / normal_speed,
          tangential_speed == 0.0 ? 0.0 : (vx - radius * wy) / tangential_speed, wy, steps * dt};
}

struct Errors {
  double e_n = 0, e_t = 0, spin = 0, duration = 0;
};

// the worst relative error over the onset phases at dt = T_c / divisions
Errors worst_errors(double tangential_speed, const Rebound& ref, double tc, int divisions) {
  Errors w;
  const double dt = tc / divisions;
  for (double phi : {0.0, 0.3, 0.6, 0.9}) {
    const Rebound m = simulated(tangential_speed, dt, phi,
                                fmt::format("{}_{}_{}", tangential_speed, divisions, phi));
    w.e_n = std::max(w.e_n, std::fabs(m.e_n - ref.e_n) / ref.e_n);
    if (tangential_speed > 0.0) {
      w.e_t = std::max(w.e_t, std::fabs(m.e_t - ref.e_t) / std::fabs(ref.e_t));
      w.spin = std::max(w.spin, std::fabs(m.spin - ref.spin) / std::fabs(ref.spin));
    }
    // a measured duration is a whole number of steps
    w.duration = std::max(w.duration, (std::fabs(m.duration - ref.duration) - dt) / ref.duration);
  }
  return w;
}

class ObliqueImpact : public ::testing::TestWithParam<double> {};

TEST_P(ObliqueImpact, ReboundIsSecondOrderInTheTimeStep) {
  const double tangential_speed = GetParam();
  const double tc = automatic_contact_duration();
  const Rebound ref = reference(tangential_speed);
  EXPECT_NEAR(ref.e_n, restitution, 1e-4);  // the law's restitution, independent of friction
  Errors errors[4];
  const int divisions[4] = {25, 50, 100, 200};
  for (int k = 0; k < 4; ++k) {
    errors[k] = worst_errors(tangential_speed, ref, tc, divisions[k]);
    std::printf(
        "v_t = %.1f m/s, dt = T_c/%d: worst relative errors e_n %.2e, e_t %.2e, spin %.2e, "
        "duration %.2e\n",
        tangential_speed, divisions[k], errors[k].e_n, errors[k].e_t, errors[k].spin,
        errors[k].duration);
  }
  // at T_c/50 (the documented bound; the goal is 0.1 %, reached at T_c/100)
  EXPECT_LT(errors[1].e_n, 2e-3);
  EXPECT_LT(errors[1].e_t, 5e-3);
  EXPECT_LT(errors[1].spin, 5e-3);
  EXPECT_LT(errors[2].e_t, 1e-3);
  EXPECT_LT(errors[2].spin, 1e-3);
  EXPECT_LT(errors[1].duration, 0.02);
  // second order: a quarter of the step, a sixteenth of the error (first order would give a
  // quarter); ten times smaller at least
  EXPECT_LT(errors[2].e_n, errors[0].e_n / 10.0);
  if (tangential_speed > 0.0) {
    EXPECT_LT(errors[2].e_t, errors[0].e_t / 10.0);
    EXPECT_LT(errors[2].spin, errors[0].spin / 10.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Wall, ObliqueImpact, ::testing::Values(0.0, 0.5, 3.0),
                         [](const auto& param_info) {
                           return param_info.param == 0.0  ? std::string("HeadOn")
                                  : param_info.param < 1.0 ? std::string("Sticking")
                                                           : std::string("Sliding");
                         });

// Two spheres sliding past each other as they meet (the normal turns during the contact): the
// sliding contact point's velocity ratio and spin of the first sphere at every onset phase but
// the measure-zero one of spheres touching exactly at a step (see README, Numerical choices),
// against the same scene at T_c/3200. Second order: a quarter of the step, less than a tenth of
// the error.
TEST(PairImpact, ObliqueReboundIsSecondOrderInTheTimeStep) {
  const double sideways = 0.25;  // m/s each, 0.5 m/s relative
  const double tc = [] {
    const auto c = run_screendem({"check", config_path("validation/oblique_pair.toml"), "--json"});
    return nlohmann::json::parse(c.output)["shortest_contact_duration_s"].get<double>();
  }();
  auto run = [&](int divisions, double phi) {
    const double dt = tc / divisions, half_gap = 0.5 * phi * normal_speed * dt;
    // aligned at the onset of contact whatever dt and phi: they slide sideways while approaching
    const double x = sideways * phi * dt;
    const auto out = fresh_output_dir(fmt::format("oblique_pair_{}_{}", divisions, phi));
    const auto r = run_screendem(
        {"run", config_path("validation/oblique_pair.toml"), "--out", out.string(), "--quiet",
         "--set", fmt::format("simulation.time_step={:.17g}", dt), "--set",
         fmt::format("particles.0.position=[{:.17g}, 0.0, {:.17g}]", -x, radius + half_gap),
         "--set",
         fmt::format("particles.1.position=[{:.17g}, 0.0, {:.17g}]", x, -radius - half_gap)});
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto s = read_csv(out / "final_state.csv");
    return std::pair{s.at("vx")[0] - radius * s.at("wy")[0], s.at("wy")[0]};
  };
  const auto reference = run(3200, 0.5);
  double worst_contact[3] = {0, 0, 0}, worst_spin[3] = {0, 0, 0};
  const int divisions[3] = {25, 50, 100};
  for (int k = 0; k < 3; ++k) {
    for (double phi : {0.15, 0.3, 0.6, 0.9}) {
      const auto m = run(divisions[k], phi);
      worst_contact[k] = std::max(
          worst_contact[k], std::fabs(m.first - reference.first) / std::fabs(reference.first));
      worst_spin[k] = std::max(
          worst_spin[k], std::fabs(m.second - reference.second) / std::fabs(reference.second));
    }
    std::printf("pair, dt = T_c/%d: worst relative errors contact-point velocity %.2e, spin %.2e\n",
                divisions[k], worst_contact[k], worst_spin[k]);
  }
  EXPECT_LT(worst_contact[1], 5e-3);
  EXPECT_LT(worst_spin[1], 5e-3);
  EXPECT_LT(worst_contact[2], worst_contact[0] / 10.0);
  EXPECT_LT(worst_spin[2], worst_spin[0] / 10.0);
}

}  // namespace
}  // namespace screendem::testing
