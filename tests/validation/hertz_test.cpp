// The Hertz-Mindlin law (issue 19) through `screendem run`: Chung & Ooi's test 1 (two glass spheres
// head-on, elastic) against Hertz's closed form, the restitution independent of the impact speed,
// and oblique impacts on a plane against an independent fine-step (RK4) integration of the law
// (contact/hertz_mindlin.hpp: F_n = (4/3) E* a overlap - gamma v_n with a = sqrt(R* overlap),
// gamma = 2 sqrt(5/6) zeta sqrt(2 E* a m*), k_t = 8 G* a, the spring capped at mu |F_n|, the lever
// arm r - overlap/2).

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

constexpr double pi = std::numbers::pi;

double zeta_of(double e) {
  const double ln_e = std::log(e);
  return -ln_e / std::sqrt(pi * pi + ln_e * ln_e);
}

// H1: R = 10 mm glass, E* = E / (2 (1 - nu^2)), R* = R / 2, m* = m / 2, at 10 m/s
constexpr double radius = 0.01, density = 2800.0, youngs = 4.8e10, poisson = 0.2;

struct HeadOn {
  double max_overlap, max_force, duration, restitution;
};

// A head-on run of H1 at the relative speed `speed` (each sphere at speed / 2), its start gap 1 %
// of the closed form's largest overlap.
HeadOn head_on(double speed, double restitution, const std::string& tag) {
  const double m = density * 4.0 / 3.0 * pi * std::pow(radius, 3);
  const double e_star = youngs / (2.0 * (1.0 - poisson * poisson)), r_star = radius / 2;
  const double overlap =
      std::pow(15.0 * (m / 2) * speed * speed / (16.0 * e_star * std::sqrt(r_star)), 0.4);
  const double gap = 0.01 * overlap, duration = 3.0 * overlap / speed;
  const auto out = fresh_output_dir("H1_" + tag);
  const auto r = run_screendem(
      {"run", config_path("validation/H1.toml"), "--out", out.string(), "--quiet", "--set",
       fmt::format("contact.restitution={}", restitution), "--set",
       fmt::format("simulation.end_time={:.17g}", (gap / speed + 2.5 * duration)), "--set",
       fmt::format("particles.0.position=[{:.17g}, 0.0, 0.0]", -(radius + gap / 2)), "--set",
       fmt::format("particles.1.position=[{:.17g}, 0.0, 0.0]", radius + gap / 2), "--set",
       fmt::format("particles.0.velocity=[{:.17g}, 0.0, 0.0]", speed / 2), "--set",
       fmt::format("particles.1.velocity=[{:.17g}, 0.0, 0.0]", -speed / 2)});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto trace = read_csv(out / "trace.csv");
  // rows alternate: particle 0, particle 1 at each step
  std::vector<double> t, delta, v;
  for (std::size_t k = 0; k + 1 < trace.at("t").size(); k += 2) {
    t.push_back(trace.at("t")[k]);
    delta.push_back(2.0 * radius - (trace.at("x")[k + 1] - trace.at("x")[k]));
    v.push_back(trace.at("vx")[k]);
  }
  HeadOn h{};
  h.max_overlap = *std::max_element(delta.begin(), delta.end());
  // the force on sphere 0 from its velocity's change over each step (the mean over the step)
  for (std::size_t k = 0; k + 1 < v.size(); ++k)
    h.max_force = std::max(h.max_force, -m * (v[k + 1] - v[k]) / (t[k + 1] - t[k]));
  // contact from the first to the last zero of the overlap, each interpolated between two steps
  double start = 0.0, end = 0.0;
  for (std::size_t k = 0; k + 1 < delta.size(); ++k) {
    const double cross = t[k] + (t[k + 1] - t[k]) * delta[k] / (delta[k] - delta[k + 1]);
    if (delta[k] <= 0.0 && delta[k + 1] > 0.0) start = cross;
    if (delta[k] > 0.0 && delta[k + 1] <= 0.0) end = cross;
  }
  h.duration = end - start;
  const auto s = read_csv(out / "final_state.csv");
  h.restitution = (s.at("vx")[1] - s.at("vx")[0]) / speed;
  return h;
}

TEST(Hertz, HeadOnGlassSpheresMatchTheClosedForm) {
  // Chung & Ooi test 1: delta_max = (15 m* v^2 / (16 E* sqrt R*))^(2/5), F_max = (4/3) E* sqrt R*
  // delta_max^(3/2), t_c = 2.9432 delta_max / v
  const double m = density * 4.0 / 3.0 * pi * std::pow(radius, 3), v = 10.0;
  const double e_star = youngs / (2.0 * (1.0 - poisson * poisson)), r_star = radius / 2;
  const double overlap =
      std::pow(15.0 * (m / 2) * v * v / (16.0 * e_star * std::sqrt(r_star)), 0.4);
  const double force = 4.0 / 3.0 * e_star * std::sqrt(r_star) * std::pow(overlap, 1.5);
  const double duration =
      2.0 * 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9) * overlap / v;
  EXPECT_NEAR(overlap, 1.57436e-4, 1e-9);  // the numbers: 0.157 mm, 4.66 kN, 46.3 us
  const HeadOn h = head_on(v, 1.0, "closed_form");
  EXPECT_NEAR(h.max_overlap / overlap, 1.0, 0.01);
  EXPECT_NEAR(h.max_force / force, 1.0, 0.01);
  EXPECT_NEAR(h.duration / duration, 1.0, 0.01);
  EXPECT_NEAR(h.restitution, 1.0, 1e-3);
}

TEST(Hertz, RestitutionDoesNotDependOnTheImpactSpeed) {
  for (double e : {0.3, 0.6, 0.9}) {
    std::vector<double> measured;
    for (double v : {0.1, 1.0, 10.0})
      measured.push_back(head_on(v, e, fmt::format("e{}_v{}", e, v)).restitution);
    const auto [low, high] = std::minmax_element(measured.begin(), measured.end());
    EXPECT_LT(*high / *low - 1.0, 0.01) << "e = " << e;
    RecordProperty(fmt::format("restitution_{}", e), fmt::format("{:.4f}", measured[1]));
  }
}

// A sphere on the plane z = 0 by the law, RK4 at h = T_c / 20000: the rebound.
struct Rebound {
  double e_n, e_t, spin;
};

constexpr double small = 0.005, normal_speed = 2.0, friction = 0.3, wall_e = 0.6;

Rebound reference(double tangential_speed) {
  const double m = density * 4.0 / 3.0 * pi * std::pow(small, 3), inertia = 0.4 * m * small * small;
  // glass on steel
  const double es = 2.1e11, nus = 0.3;
  const double e_star = 1.0 / ((1 - poisson * poisson) / youngs + (1 - nus * nus) / es);
  const double g = youngs / (2 * (1 + poisson)), gs = es / (2 * (1 + nus));
  const double g_star = 1.0 / ((2 - poisson) / g + (2 - nus) / gs);
  const double damping = 2.0 * std::sqrt(5.0 / 6.0) * zeta_of(wall_e) * std::sqrt(2.0 * e_star * m);
  struct State {
    double z, vz, vx, w, xi;
  };
  auto normal = [&](const State& s, double& a) {
    const double overlap = small - s.z;
    a = std::sqrt(small * overlap);
    return 4.0 / 3.0 * e_star * a * overlap - damping * std::sqrt(a) * s.vz;
  };
  auto rate = [&](const State& s) {
    const double overlap = small - s.z;
    State d{s.vz, 0.0, 0.0, 0.0, 0.0};
    if (!(overlap > 0.0)) return d;
    double a;
    const double fn = normal(s, a);
    const double lever = small - 0.5 * overlap;
    const double vt = s.vx - lever * s.w;
    const double ft = -8.0 * g_star * a * s.xi;
    d.vz = fn / m, d.vx = ft / m, d.w = -lever * ft / inertia, d.xi = vt;
    return d;
  };
  const double overlap_max =
      std::pow(15.0 * m * normal_speed * normal_speed / (16.0 * e_star * std::sqrt(small)), 0.4);
  const double h = 2.94 * overlap_max / normal_speed / 20000.0;
  State s{small, -normal_speed, tangential_speed, 0.0, 0.0};
  bool started = false;
  for (int step = 0; !(started && s.z > small) && step < 1000000; ++step) {
    auto add = [](const State& a, const State& b, double f) {
      return State{a.z + f * b.z, a.vz + f * b.vz, a.vx + f * b.vx, a.w + f * b.w, a.xi + f * b.xi};
    };
    const State k1 = rate(s), k2 = rate(add(s, k1, h / 2)), k3 = rate(add(s, k2, h / 2)),
                k4 = rate(add(s, k3, h));
    s.z += h / 6 * (k1.z + 2 * k2.z + 2 * k3.z + k4.z);
    s.vz += h / 6 * (k1.vz + 2 * k2.vz + 2 * k3.vz + k4.vz);
    s.vx += h / 6 * (k1.vx + 2 * k2.vx + 2 * k3.vx + k4.vx);
    s.w += h / 6 * (k1.w + 2 * k2.w + 2 * k3.w + k4.w);
    s.xi += h / 6 * (k1.xi + 2 * k2.xi + 2 * k3.xi + k4.xi);
    if (small - s.z > 0.0) {
      started = true;
      double a;
      const double fn = normal(s, a);
      const double cap = friction * std::fabs(fn) / (8.0 * g_star * a);
      if (std::fabs(s.xi) > cap) s.xi = std::copysign(cap, s.xi);
    } else {
      s.xi = 0.0;
    }
  }
  return {s.vz / normal_speed, (s.vx - small * s.w) / tangential_speed, s.w};
}

double oblique_contact_duration() {
  const double m = density * 4.0 / 3.0 * pi * std::pow(small, 3);
  const double e_star = 1.0 / ((1 - poisson * poisson) / youngs + (1 - 0.09) / 2.1e11);
  return 2.9432 *
         std::pow(15.0 * m * normal_speed * normal_speed / (16.0 * e_star * std::sqrt(small)),
                  0.4) /
         normal_speed;
}

Rebound simulated(double tangential_speed, double dt, double phi, const std::string& tag) {
  const auto out = fresh_output_dir("oblique_hertz_" + tag);
  const auto r = run_screendem(
      {"run", config_path("validation/oblique_hertz.toml"), "--out", out.string(), "--quiet",
       "--set", fmt::format("simulation.time_step={:.17g}", dt), "--set",
       fmt::format("particles.0.velocity=[{:.17g}, 0.0, {:.17g}]", tangential_speed, -normal_speed),
       "--set",
       fmt::format("particles.0.position=[0.0, 0.0, {:.17g}]", small + phi * normal_speed * dt)});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto s = read_csv(out / "final_state.csv");
  const double vx = s.at("vx")[0], wy = s.at("wy")[0];
  return {s.at("vz")[0] / normal_speed, (vx - small * wy) / tangential_speed, wy};
}

class HertzOblique : public ::testing::TestWithParam<double> {};

TEST_P(HertzOblique, ReboundMatchesTheFineStepLawAndConverges) {
  const double tangential_speed = GetParam();
  const Rebound ref = reference(tangential_speed);
  const double tc = oblique_contact_duration();
  double worst[2][3] = {};  // T_c/50, T_c/100 x e_n, e_t, spin
  for (int k = 0; k < 2; ++k)
    for (double phi : {0.0, 0.3, 0.6, 0.9}) {
      const int divisions = k == 0 ? 50 : 100;
      const Rebound m = simulated(tangential_speed, tc / divisions, phi,
                                  fmt::format("{}_{}_{}", tangential_speed, divisions, phi));
      worst[k][0] = std::max(worst[k][0], std::fabs(m.e_n / ref.e_n - 1.0));
      worst[k][1] = std::max(worst[k][1], std::fabs(m.e_t / ref.e_t - 1.0));
      worst[k][2] = std::max(worst[k][2], std::fabs(m.spin / ref.spin - 1.0));
    }
  // measured (README, Numerical choices): e_n 8.8e-4 and 3.6e-4; sticking e_t 3.6e-2 and 1.2e-2,
  // spin 2.6e-2 and 8.3e-3; sliding e_t 6.2e-3 and 2.8e-3, spin 6.3e-4 and 2.9e-4 (then 1.5e-3
  // and 2e-4 at T_c/400 sticking and sliding). The tangential mode is 1.75 times as fast as the
  // normal one for glass on steel (k_t / S_n = 4 G* / E*), and the law's k_t ~ overlap^(1/2) and
  // dashpot ~ overlap^(1/4) are not smooth where a contact starts: order 1.2 for e_n, 1.6 for e_t.
  const bool sliding = tangential_speed > 1.0;
  const double bound[2][3] = {{1.5e-3, sliding ? 1e-2 : 4.5e-2, sliding ? 1.5e-3 : 3.5e-2},
                              {6e-4, sliding ? 4.5e-3 : 1.5e-2, sliding ? 6e-4 : 1.1e-2}};
  for (int q = 0; q < 3; ++q) {
    std::printf("v_t = %g: %s error %.3g at T_c/50, %.3g at T_c/100\n", tangential_speed,
                std::array{"e_n", "e_t", "spin"}[q], worst[0][q], worst[1][q]);
    EXPECT_LT(worst[0][q], bound[0][q]) << q;
    EXPECT_LT(worst[1][q], bound[1][q]) << q;
    EXPECT_LT(worst[1][q], 0.6 * worst[0][q]) << q;  // converging
  }
}

INSTANTIATE_TEST_SUITE_P(Impacts, HertzOblique, ::testing::Values(0.3, 3.0),
                         [](const auto& param_info) {
                           return param_info.param < 1.0 ? "Sticking" : "Sliding";
                         });

// The Hertz law on a screen: the section's deck and feed with glass on glass and on steel wires.
TEST(HertzScreen, SievesWithTheExactBalanceAndNothingTooLargePasses) {
  const auto out = run_config("hertz_section", "validation/hertz_section.toml",
                              {"simulation.end_time=1.2", "analysis.steady_state=0.6"});
  const auto b = expect_exact_balance_at_every_sample(out);
  EXPECT_EQ(b.at("escaped").back(), 0);
  const auto events = read_csv(out / "results" / "events.csv");
  const auto kinds = read_csv_text(out / "results" / "events.csv", "kind");
  int under = 0, over = 0;
  for (std::size_t e = 0; e < kinds.size(); ++e) {
    const double d = std::cbrt(6.0 * events.at("mass_kg")[e] / (pi * 2500.0));
    if (kinds[e] == "underflow") {
      ++under;
      EXPECT_LT(d, 0.006) << "a " << d << " m sphere through 6 mm apertures";
    }
    over += kinds[e] == "overflow";
  }
  EXPECT_GT(under, 100);
  EXPECT_GT(over, 0);
  const auto summary = read_json(out / "summary.json");
  EXPECT_NE(summary["kernel_variant"].get<std::string>().find("hertz_mindlin"), std::string::npos);
}

}  // namespace
}  // namespace screendem::testing
