// V (VALIDATION.md): a sphere on a plane vibrating along a stroke 45 degrees from the plane,
// through `screendem run` and its trace.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

constexpr double frequency = 15.0, radius = 0.005, stroke = std::numbers::pi / 4;

struct Trace {
  std::vector<double> t, z, vx;
};

Trace run_v(const std::string& name, double amplitude) {
  const auto out = fresh_output_dir(name);
  const auto r =
      run_screendem({"run", config_path("validation/V.toml"), "--out", out.string(), "--quiet",
                     "--set", "walls.0.vibration.amplitude=" + std::to_string(amplitude)});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto columns = read_csv(out / "trace.csv");
  return {columns.at("t"), columns.at("z"), columns.at("vx")};
}

// Gap between the sphere and the plane, which is at A sin(w t) sin(beta) above z = 0.
double gap(const Trace& trace, std::size_t i, double amplitude) {
  const double w = 2 * std::numbers::pi * frequency;
  return trace.z[i] - radius - amplitude * std::sin(w * trace.t[i]) * std::sin(stroke);
}

TEST(V, TransportVelocityOnAThrowingDeck) {
  const double amplitude = 0.004;  // K_v = 2.5611: v = 0.2472 m/s (PHYSICS.md §3)
  const Trace trace = run_v("V_throw", amplitude);
  const double t0 = 10 / frequency, t1 = 60 / frequency;  // 50 periods after 10 to settle
  double sum = 0.0;
  int count = 0, flights = 0;
  for (std::size_t i = 1; i < trace.t.size(); ++i) {
    if (trace.t[i] < t0 || trace.t[i] >= t1) continue;
    sum += trace.vx[i], ++count;
    flights += gap(trace, i - 1, amplitude) <= 0.0 && gap(trace, i, amplitude) > 0.0;
  }
  EXPECT_NEAR(sum / count, 0.2472, 0.1 * 0.2472);
  EXPECT_GE(flights, 50);  // it leaves the deck every period
}

TEST(V, BelowThrowNumberOneTheSphereNeverLeavesTheDeck) {
  const double amplitude = 0.001;  // K_v = 0.640
  const Trace trace = run_v("V_no_throw", amplitude);
  for (std::size_t i = 0; i < trace.t.size(); ++i) {
    if (trace.t[i] > 1 / frequency) {
      ASSERT_LE(gap(trace, i, amplitude), 0.0) << "airborne at t = " << trace.t[i];
    }
  }
}

}  // namespace
}  // namespace screendem::testing
