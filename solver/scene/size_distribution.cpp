#include "solver/scene/size_distribution.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace screendem {
namespace {

// passing of the law itself, before truncation
double untruncated_passing(const SizeDistribution& s, double d) {
  using Kind = SizeDistribution::Kind;
  switch (s.kind) {
    case Kind::rosin_rammler:
      return 1.0 - std::exp(-std::pow(d / s.size, s.spread));
    case Kind::log_normal:
      return 0.5 * std::erfc(-std::log(d / s.size) / (s.spread * std::numbers::sqrt2));
    case Kind::sieve_table:
      break;
  }
  const auto& t = s.table;
  if (d <= t.front()[0]) return t.front()[1];
  if (d >= t.back()[0]) return t.back()[1];
  const auto above = std::upper_bound(
      t.begin(), t.end(), d, [](double v, const std::array<double, 2>& row) { return v < row[0]; });
  const auto& lo = *(above - 1);
  const auto& hi = *above;
  const double share = std::log(d / lo[0]) / std::log(hi[0] / lo[0]);
  return lo[1] + share * (hi[1] - lo[1]);
}

}  // namespace

double SizeDistribution::passing(double d) const {
  const double low = untruncated_passing(*this, smallest);
  const double high = untruncated_passing(*this, largest);
  const double p =
      (untruncated_passing(*this, std::clamp(d, smallest, largest)) - low) / (high - low);
  return std::clamp(p, 0.0, 1.0);
}

std::vector<SizeBin> size_bins(const SizeDistribution& distribution, int count) {
  std::vector<double> edges;
  if (count == 0 && distribution.kind == SizeDistribution::Kind::sieve_table) {
    for (const auto& row : distribution.table) edges.push_back(row[0]);
  } else {
    const int n = count > 0 ? count : 10;
    const double ratio = std::log(distribution.largest / distribution.smallest);
    for (int k = 0; k <= n; ++k)
      edges.push_back(k == n ? distribution.largest
                             : distribution.smallest * std::exp(ratio * k / n));
  }
  std::vector<SizeBin> bins;
  for (std::size_t k = 0; k + 1 < edges.size(); ++k) {
    const double share = distribution.passing(edges[k + 1]) - distribution.passing(edges[k]);
    if (share > 0.0) bins.push_back({edges[k], edges[k + 1], share});
  }
  return bins;
}

double bin_diameter(double smallest, double largest) {
  return std::round(std::sqrt(smallest * largest) * 1e6) * 1e-6;
}

double bin_particle_diameter(double smallest, double largest, double u) {
  // F(d) = (a^-3 - d^-3) / (a^-3 - b^-3), inverted
  const double a3 = 1.0 / (smallest * smallest * smallest);
  const double b3 = 1.0 / (largest * largest * largest);
  return std::clamp(1.0 / std::cbrt(a3 - u * (a3 - b3)), smallest, largest);
}

double bin_mean_particle_volume(double smallest, double largest) {
  // (pi/6) (integral of d^3 d^-3 over ln d) / (integral of d^-3 over ln d)
  const double a3 = 1.0 / (smallest * smallest * smallest);
  const double b3 = 1.0 / (largest * largest * largest);
  return std::numbers::pi / 6.0 * 3.0 * std::log(largest / smallest) / (a3 - b3);
}

}  // namespace screendem
