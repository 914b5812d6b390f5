// A feed's size distribution (scene/size_distribution.hpp): the laws' passing, the bins and their
// mass fractions, and the diameter rule within a bin.
#include "solver/scene/size_distribution.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace screendem {
namespace {

SizeDistribution rosin_rammler(double d63, double n, double smallest, double largest) {
  SizeDistribution s;
  s.kind = SizeDistribution::Kind::rosin_rammler;
  s.size = d63, s.spread = n, s.smallest = smallest, s.largest = largest;
  return s;
}

TEST(SizeDistribution, RosinRammlerPasses63PercentAtD63) {
  // truncated far out, the rescaling is invisible
  const SizeDistribution s = rosin_rammler(0.01, 2.5, 1e-6, 1.0);
  EXPECT_NEAR(s.passing(0.01), 1.0 - std::exp(-1.0), 1e-9);  // (1e-4)^2.5 below
  EXPECT_EQ(s.passing(1e-6), 0.0);
  EXPECT_EQ(s.passing(1.0), 1.0);
  // truncated: rescaled between the ends
  const SizeDistribution t = rosin_rammler(0.01, 2.5, 0.005, 0.02);
  const auto law = [](double d) { return 1.0 - std::exp(-std::pow(d / 0.01, 2.5)); };
  EXPECT_NEAR(t.passing(0.01), (law(0.01) - law(0.005)) / (law(0.02) - law(0.005)), 1e-12);
  EXPECT_EQ(t.passing(0.001), 0.0);
  EXPECT_EQ(t.passing(0.05), 1.0);
}

TEST(SizeDistribution, LogNormalPassesHalfAtItsMedianAndSigmaAboveIt) {
  SizeDistribution s;
  s.kind = SizeDistribution::Kind::log_normal;
  s.size = 0.008, s.spread = 0.3;
  s.smallest = 0.008 / 4.0, s.largest = 0.008 * 4.0;  // symmetric in ln d
  EXPECT_NEAR(s.passing(0.008), 0.5, 1e-12);
  const double cut = 0.5 * std::erfc(std::log(4.0) / (0.3 * std::numbers::sqrt2));
  EXPECT_NEAR(s.passing(0.008 * std::exp(0.3)), (0.8413447460685429 - cut) / (1.0 - 2.0 * cut),
              1e-9);
}

TEST(SizeDistribution, ASieveTableIsInterpolatedLinearlyInLnD) {
  SizeDistribution s;
  s.table = {{0.004, 0.0}, {0.008, 0.4}, {0.016, 1.0}};
  s.smallest = 0.004, s.largest = 0.016;
  EXPECT_DOUBLE_EQ(s.passing(0.008), 0.4);
  EXPECT_NEAR(s.passing(0.004 * std::sqrt(2.0)), 0.2, 1e-12);
  EXPECT_NEAR(s.passing(0.008 * std::pow(2.0, 0.25)), 0.4 + 0.25 * 0.6, 1e-12);
  // its own intervals by default, equal in ln d when counted
  const auto own = size_bins(s, 0);
  ASSERT_EQ(own.size(), 2u);
  EXPECT_DOUBLE_EQ(own[0].mass_fraction, 0.4);
  EXPECT_DOUBLE_EQ(own[1].largest, 0.016);
  const auto four = size_bins(s, 4);
  ASSERT_EQ(four.size(), 4u);
  EXPECT_NEAR(four[0].mass_fraction, 0.2, 1e-12);
  EXPECT_NEAR(four[3].mass_fraction, 0.3, 1e-12);
  EXPECT_NEAR(four[1].largest, 0.008, 1e-15);
}

TEST(SizeDistribution, BinsWithoutMassAreLeftOutAndTheRestSumToOne) {
  SizeDistribution s;
  s.table = {{0.004, 0.0}, {0.005, 0.0}, {0.008, 0.5}, {0.010, 1.0}, {0.012, 1.0}};
  s.smallest = 0.004, s.largest = 0.012;
  const auto bins = size_bins(s, 0);
  ASSERT_EQ(bins.size(), 2u);
  EXPECT_EQ(bins[0].smallest, 0.005);
  EXPECT_EQ(bins[1].largest, 0.010);
  double total = 0.0;
  for (const auto& b : size_bins(rosin_rammler(0.01, 2.0, 0.002, 0.03), 0))
    total += b.mass_fraction;
  EXPECT_NEAR(total, 1.0, 1e-12);
  EXPECT_EQ(size_bins(rosin_rammler(0.01, 2.0, 0.002, 0.03), 0).size(), 10u);
}

TEST(SizeDistribution, TheDiameterRuleFillsTheBinWithTheNumberDensityOfAMassUniformInLnD) {
  const double a = 0.004, b = 0.008;
  EXPECT_DOUBLE_EQ(bin_particle_diameter(a, b, 0.0), a);
  EXPECT_NEAR(bin_particle_diameter(a, b, 1.0), b, 1e-15);
  // the mass between a and the rule's median number is the integral of d^3 d^-3 over ln d: the
  // median diameter m solves (a^-3 - m^-3) = (a^-3 - b^-3) / 2
  const double median = bin_particle_diameter(a, b, 0.5);
  EXPECT_NEAR(std::pow(a, -3) - std::pow(median, -3), 0.5 * (std::pow(a, -3) - std::pow(b, -3)),
              1e-3);
  // the mean volume over u in [0, 1) by the midpoint rule against the closed form
  double sum = 0.0;
  const int n = 100000;
  for (int k = 0; k < n; ++k) sum += std::pow(bin_particle_diameter(a, b, (k + 0.5) / n), 3);
  EXPECT_NEAR(std::numbers::pi / 6.0 * sum / n / bin_mean_particle_volume(a, b), 1.0, 1e-6);
  EXPECT_DOUBLE_EQ(bin_diameter(a, b), std::round(std::sqrt(a * b) * 1e6) * 1e-6);
}

}  // namespace
}  // namespace screendem
