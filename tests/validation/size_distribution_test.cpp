// Feeds by a size distribution (issue 19) through `screendem run`: a measured sieve table is fed
// as it reads, by mass per sieve interval, and in finer size bins by its interpolation, with the
// particle diameters inside each bin following the documented rule (scene/size_distribution.hpp);
// a restart continues bit for bit (the feeder's mass fed and next diameters follow from its
// counters).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <vector>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

const std::string config = "validation/sieve_table.toml";
constexpr double density = 2500.0;

// Every particle the run fed, as (diameter, mass): those that left (events.csv) and those still in
// the scene at the end (final_state.csv).
std::vector<std::pair<double, double>> fed_particles(const std::filesystem::path& out) {
  std::vector<std::pair<double, double>> fed;
  const auto events = read_csv(out / "results" / "events.csv");
  for (const double m : events.at("mass_kg"))
    fed.emplace_back(std::cbrt(6.0 * m / (std::numbers::pi * density)), m);
  const auto state = read_csv(out / "final_state.csv");
  for (std::size_t k = 0; k < state.at("radius").size(); ++k)
    fed.emplace_back(2.0 * state.at("radius")[k], state.at("mass")[k]);
  return fed;
}

struct Interval {
  double from, to, mass_fraction;
};

// The mass fed in each interval against its share, relative; and the particle count in each
// against mass / (density x the rule's mean particle volume), relative.
void expect_fed_as(const std::filesystem::path& out, const std::vector<Interval>& intervals,
                   double mass_tolerance, double count_tolerance) {
  const auto fed = fed_particles(out);
  double total = 0.0;
  for (const auto& [d, m] : fed) total += m;
  ASSERT_GT(total, 1.4);  // 1 kg/s for 1.5 s
  for (const auto& [d, m] : fed) {
    EXPECT_GE(d, intervals.front().from * (1 - 1e-9));
    EXPECT_LE(d, intervals.back().to * (1 + 1e-9));
  }
  for (const Interval& k : intervals) {
    double mass = 0.0, count = 0.0;
    for (const auto& [d, m] : fed)
      if (d >= k.from * (1 - 1e-9) && d < k.to * (1 - 1e-9)) mass += m, count += 1.0;
    EXPECT_NEAR(mass / total / k.mass_fraction, 1.0, mass_tolerance)
        << k.from << " .. " << k.to << " m";
    const double a3 = std::pow(k.from, -3.0), b3 = std::pow(k.to, -3.0);
    const double mean_volume = std::numbers::pi / 6.0 * 3.0 * std::log(k.to / k.from) / (a3 - b3);
    EXPECT_NEAR(count / (mass / (density * mean_volume)), 1.0, count_tolerance)
        << k.from << " .. " << k.to << " m";
  }
}

// the config's table: openings 4 mm x 2^(k/4), passing 0, 0.20, 0.45, 0.75, 1
double opening(int k) {
  return 0.004 * std::pow(2.0, k / 4.0);
}
const std::vector<double> interval_shares{0.20, 0.25, 0.30, 0.25};

TEST(SieveFeed, ReproducesItsTableByMassPerSieveInterval) {
  const auto out = run_config("sieve_table", config);
  std::vector<Interval> intervals;
  for (int k = 0; k < 4; ++k) intervals.push_back({opening(k), opening(k + 1), interval_shares[k]});
  // 1 % per interval (the feeder keeps each bin within one particle of its mass due); the counts
  // within 5 % (the rule's d^-3 within a bin; about 1.5 % one standard deviation here)
  expect_fed_as(out, intervals, 0.01, 0.05);
  // the results' classes are the table's intervals, named by their geometric mean
  const auto partition = read_csv(out / "results" / "partition.csv");
  ASSERT_EQ(partition.at("diameter_m").size(), 4u);
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(partition.at("diameter_m")[k], std::sqrt(opening(k) * opening(k + 1)), 1e-6);
}

TEST(SieveFeed, FinerSizeBinsSplitTheTableByItsInterpolation) {
  const auto out = run_config("sieve_table_8", config, {"analysis.size_bins=8"});
  // linear in ln d between the sieves: each half of a sieve interval (a ratio 2^(1/8)) has half
  // its mass
  std::vector<Interval> halves;
  for (int k = 0; k < 8; ++k)
    halves.push_back({0.004 * std::pow(2.0, k / 8.0), 0.004 * std::pow(2.0, (k + 1) / 8.0),
                      0.5 * interval_shares[k / 2]});
  expect_fed_as(out, halves, 0.01, 0.05);
  EXPECT_EQ(read_csv(out / "results" / "partition.csv").at("diameter_m").size(), 8u);
}

// The config with its sieve table replaced by an analytic law.
std::string with_distribution(const std::string& name, const std::string& law) {
  std::string text = file_text(config_path(config));
  const auto from = text.find("kind = \"sieve_table\"");
  const auto to = text.find("[analysis]");
  return write_config(name, text.replace(from, to - from, law + "\n\n"));
}

// `screendem run` of a config file at `path`; its output folder.
std::filesystem::path run_file(const std::string& name, const std::string& path,
                               const std::vector<std::string>& sets = {}) {
  const auto out = fresh_output_dir(name);
  std::vector<std::string> args{"run", path, "--out", out.string(), "--quiet"};
  for (const auto& set : sets) args.insert(args.end(), {"--set", set});
  const auto r = run_screendem(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

// A law's passing, truncated to [a, b] and scaled to 0..1.
template <class Passing>
std::vector<Interval> law_bins(Passing passing, double a, double b, int bins) {
  std::vector<Interval> list;
  for (int k = 0; k < bins; ++k) {
    const double from = a * std::pow(b / a, double(k) / bins);
    const double to = a * std::pow(b / a, double(k + 1) / bins);
    list.push_back({from, to, (passing(to) - passing(from)) / (passing(b) - passing(a))});
  }
  return list;
}

TEST(SieveFeed, RosinRammlerAndLogNormalFeedTheirLawsByMassPerBin) {
  {
    const auto path = with_distribution("rosin_rammler",
                                        "kind = \"rosin_rammler\"\nd63 = 0.006\nuniformity = 3.0\n"
                                        "smallest = 0.004\nlargest = 0.008");
    const auto out = run_file("rosin_rammler_run", path, {"analysis.size_bins=6"});
    const auto rr = [](double d) { return 1.0 - std::exp(-std::pow(d / 0.006, 3.0)); };
    // within a bin the rule's d^-3 number density is the documented approximation of the law:
    // the counts are checked against the rule, the masses against the law
    expect_fed_as(out, law_bins(rr, 0.004, 0.008, 6), 0.01, 0.05);
  }
  {
    const auto path = with_distribution("log_normal",
                                        "kind = \"log_normal\"\nd50 = 0.0055\nsigma = 0.25\n"
                                        "smallest = 0.004\nlargest = 0.008");
    const auto out = run_file("log_normal_run", path);  // 10 bins unless told
    const auto ln = [](double d) {
      return 0.5 * std::erfc(-std::log(d / 0.0055) / (0.25 * std::numbers::sqrt2));
    };
    expect_fed_as(out, law_bins(ln, 0.004, 0.008, 10), 0.01, 0.05);
  }
}

TEST(SieveFeed, ARestartContinuesBitForBit) {
  const auto whole = run_config("sieve_whole", config, {"simulation.end_time=0.6"});
  const auto first = run_config("sieve_first", config, {"simulation.end_time=0.3"});
  const auto out = fresh_output_dir("sieve_second");
  const auto r =
      run_screendem({"run", config_path(config), "--out", out.string(), "--quiet", "--end-time",
                     "0.6", "--restart", (first / "checkpoint.h5").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(out / "summary.json")["state_digest"],
            read_json(whole / "summary.json")["state_digest"]);
  EXPECT_EQ(file_text(out / "results" / "events.csv"), file_text(whole / "results" / "events.csv"));
}

}  // namespace
}  // namespace screendem::testing
