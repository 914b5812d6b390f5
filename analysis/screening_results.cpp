#include "analysis/screening_results.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "analysis/fixed_point.hpp"

namespace screendem {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

double sum(const std::vector<double>& v) {
  return std::accumulate(v.begin(), v.end(), 0.0);
}
double kg(std::int64_t units) {
  return mass_kg(units);
}
double kg(const std::vector<std::int64_t>& v) {
  return mass_kg(std::accumulate(v.begin(), v.end(), std::int64_t{0}));
}

double standard_deviation(const std::vector<double>& values) {
  std::vector<double> v;
  for (double x : values)
    if (std::isfinite(x)) v.push_back(x);
  if (v.size() < 2) return nan;
  const double mean = sum(v) / static_cast<double>(v.size());
  double s = 0.0;
  for (double x : v) s += (x - mean) * (x - mean);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

// (max - min) / mean of three values; infinite when the mean is 0.
double variation(double a, double b, double c) {
  const double mean = (a + b + c) / 3.0;
  if (!(mean > 0.0)) return std::numeric_limits<double>::infinity();
  return (std::max({a, b, c}) - std::min({a, b, c})) / mean;
}

// The diameter where the partition curve (T over ascending d) first reaches `level`, linear
// between classes.
double diameter_at(const std::vector<ClassResult>& c, double level) {
  for (std::size_t k = 1; k < c.size(); ++k) {
    const double t0 = c[k - 1].partition, t1 = c[k].partition;
    if ((t0 - level) * (t1 - level) <= 0.0 && t0 != t1)
      return c[k - 1].diameter + (level - t0) / (t1 - t0) * (c[k].diameter - c[k - 1].diameter);
  }
  return nan;
}

}  // namespace

std::optional<std::size_t> steady_state_block(const std::vector<Block>& blocks) {
  auto holdup = [](const Block& b) {
    return b.samples ? kg(b.holdup_sum) / static_cast<double>(b.samples) : 0.0;
  };
  for (std::size_t k = 0; k + 3 <= blocks.size(); ++k) {
    const Block &a = blocks[k], &b = blocks[k + 1], &c = blocks[k + 2];
    bool balanced = true;
    for (const Block* x : {&a, &b, &c}) {
      const double fed = kg(x->fed);
      balanced &= fed > 0.0 && std::fabs(fed - kg(x->overflow) - kg(x->underflow)) / fed < 0.02;
    }
    if (balanced && variation(holdup(a), holdup(b), holdup(c)) < 0.02 &&
        variation(kg(a.underflow), kg(b.underflow), kg(c.underflow)) < 0.05 &&
        variation(kg(a.overflow), kg(b.overflow), kg(c.overflow)) < 0.05)
      return k;
  }
  return std::nullopt;
}

ScreeningResults screening_results(const ScreeningRecord& record, std::optional<double> steady_from,
                                   double end_time) {
  const ScreenLayout& layout = record.layout();
  const std::size_t classes = record.classes();
  const auto bins = static_cast<std::size_t>(layout.bins);
  const double T = layout.block_duration;
  // whole blocks only: the last block counts when the run reached its end
  const auto complete = static_cast<std::size_t>(std::min<double>(
      static_cast<double>(record.blocks().size()), std::floor(end_time / T * (1.0 + 1e-12))));
  const std::vector<Block> blocks(record.blocks().begin(), record.blocks().begin() + complete);

  ScreeningResults r;
  std::size_t first = 0;
  if (steady_from) {
    r.steady = true;
    first = static_cast<std::size_t>(std::ceil(*steady_from / T * (1.0 - 1e-12)));
  } else if (auto k = steady_state_block(blocks)) {
    r.steady = true;
    first = *k;
  } else {
    first = blocks.size() / 2;  // not steady: the second half, flagged
  }
  first = std::min(first, blocks.size());
  // a given start at or after the last whole block leaves an empty window: nothing is steady
  if (first == blocks.size()) r.steady = false;
  r.blocks = static_cast<int>(blocks.size() - first);
  r.window_from = static_cast<double>(first) * T;
  r.window_to = static_cast<double>(blocks.size()) * T;
  const double duration = r.window_to - r.window_from;

  for (std::size_t b = 0; b <= bins; ++b)
    r.bin_edges.push_back(layout.length * static_cast<double>(b) / static_cast<double>(bins));

  // residence histogram edges: 20 bins up to the longest residence in the window
  double longest = 0.0;
  for (const auto& e : record.events())
    if (e.t >= r.window_from && e.t < r.window_to && std::isfinite(e.residence))
      longest = std::max(longest, e.residence);
  const int residence_bins = 20;
  for (int k = 0; k <= residence_bins; ++k)
    r.residence_bin_edges.push_back(longest * k / residence_bins);

  std::vector<double> all_fed_by_block(blocks.size(), 0.0);
  std::vector<std::vector<double>> all_under_by_block(blocks.size(), std::vector<double>(bins, 0));
  for (std::size_t c = 0; c < classes; ++c) {
    ClassResult k;
    k.diameter = layout.diameters[c];
    std::vector<double> under_by_bin(bins, 0.0), slice_sum(bins, 0.0), slice_count(bins, 0.0);
    double velocity_sum = 0.0, velocity_count = 0.0;
    std::vector<double> partition_blocks, velocity_blocks;
    std::vector<std::vector<double>> retained_blocks(bins + 1);
    for (std::size_t b = first; b < blocks.size(); ++b) {
      const Block& x = blocks[b];
      const double fed = kg(x.fed[c]);
      k.feed_kg += fed;
      k.underflow_kg += kg(x.underflow[c]);
      k.overflow_kg += kg(x.overflow[c]);
      k.escaped_kg += kg(x.escaped[c]);
      velocity_sum += speed_m_s(x.velocity_sum[c]);
      velocity_count += static_cast<double>(x.velocity_count[c]);
      all_fed_by_block[b] += fed;
      double passed = 0.0;
      retained_blocks[0].push_back(1.0);
      for (std::size_t s = 0; s < bins; ++s) {
        const double u = kg(x.underflow_by_bin[c * bins + s]);
        under_by_bin[s] += u;
        all_under_by_block[b][s] += u;
        slice_sum[s] += speed_m_s(x.slice_velocity_sum[c * bins + s]);
        slice_count[s] += static_cast<double>(x.slice_count[c * bins + s]);
        passed += u;
        retained_blocks[s + 1].push_back(fed > 0 ? 1.0 - passed / fed : nan);
      }
      partition_blocks.push_back(fed > 0 ? kg(x.overflow[c]) / fed : nan);
      velocity_blocks.push_back(x.velocity_count[c] > 0
                                    ? speed_m_s(x.velocity_sum[c]) /
                                          static_cast<double>(x.velocity_count[c])
                                    : nan);
    }
    k.feed_rate = duration > 0 ? k.feed_kg / duration : nan;
    double passed = 0.0;
    k.retained.push_back(1.0);
    for (std::size_t s = 0; s < bins; ++s) {
      passed += under_by_bin[s];
      k.retained.push_back(k.feed_kg > 0 ? 1.0 - passed / k.feed_kg : nan);
      k.slice_velocity.push_back(slice_count[s] > 0 ? slice_sum[s] / slice_count[s] : nan);
    }
    for (auto& v : retained_blocks) k.retained_spread.push_back(standard_deviation(v));
    k.partition = k.feed_kg > 0 ? k.overflow_kg / k.feed_kg : nan;
    k.partition_spread = standard_deviation(partition_blocks);
    k.transport_velocity = velocity_count > 0 ? velocity_sum / velocity_count : nan;
    k.transport_spread = standard_deviation(velocity_blocks);

    for (ExitKind kind : {ExitKind::underflow, ExitKind::overflow}) {
      ResidenceStats& s = kind == ExitKind::underflow ? k.underflow : k.overflow;
      s.histogram_kg.assign(residence_bins, 0.0);
      double weighted = 0.0, weighted2 = 0.0;
      for (const auto& e : record.events()) {
        if (e.size_class != static_cast<int>(c) || e.kind != kind || e.t < r.window_from ||
            e.t >= r.window_to || !std::isfinite(e.residence))
          continue;
        s.count += 1.0;
        s.mass_kg += e.mass;
        weighted += e.mass * e.residence;
        weighted2 += e.mass * e.residence * e.residence;
        const int bin = longest > 0
                            ? std::min(residence_bins - 1,
                                       static_cast<int>(e.residence / longest * residence_bins))
                            : 0;
        s.histogram_kg[bin] += e.mass;
      }
      s.mean_s = s.mass_kg > 0 ? weighted / s.mass_kg : nan;
      s.spread_s = s.mass_kg > 0
                       ? std::sqrt(std::max(0.0, weighted2 / s.mass_kg - s.mean_s * s.mean_s))
                       : nan;
    }
    k.length_over_residence = k.overflow.mean_s > 0 ? layout.length / k.overflow.mean_s : nan;
    r.classes.push_back(std::move(k));
  }

  // all classes together
  double fed_all = 0.0;
  for (const auto& k : r.classes) fed_all += k.feed_kg;
  std::vector<std::vector<double>> retained_all_blocks(bins + 1);
  for (std::size_t b = first; b < blocks.size(); ++b) {
    double passed = 0.0;
    retained_all_blocks[0].push_back(1.0);
    for (std::size_t s = 0; s < bins; ++s) {
      passed += all_under_by_block[b][s];
      retained_all_blocks[s + 1].push_back(
          all_fed_by_block[b] > 0 ? 1.0 - passed / all_fed_by_block[b] : nan);
    }
  }
  double passed = 0.0;
  r.retained_all.push_back(1.0);
  for (std::size_t s = 0; s < bins; ++s) {
    for (const auto& k : r.classes)
      passed += k.feed_kg > 0
                    ? (1.0 - k.retained[s + 1]) * k.feed_kg - (1.0 - k.retained[s]) * k.feed_kg
                    : 0.0;
    r.retained_all.push_back(fed_all > 0 ? 1.0 - passed / fed_all : nan);
    double sum_v = 0.0, count = 0.0;
    for (std::size_t c = 0; c < classes; ++c)
      for (std::size_t b = first; b < blocks.size(); ++b) {
        sum_v += speed_m_s(blocks[b].slice_velocity_sum[c * bins + s]);
        count += static_cast<double>(blocks[b].slice_count[c * bins + s]);
      }
    r.slice_velocity_all.push_back(count > 0 ? sum_v / count : nan);
  }
  for (auto& v : retained_all_blocks) r.retained_all_spread.push_back(standard_deviation(v));

  r.d25 = diameter_at(r.classes, 0.25);
  r.d50 = diameter_at(r.classes, 0.5);
  r.d75 = diameter_at(r.classes, 0.75);
  r.ecart_probable = 0.5 * (r.d75 - r.d25);
  r.imperfection = r.ecart_probable / r.d50;
  return r;
}

}  // namespace screendem
