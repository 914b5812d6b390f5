#include "analysis/screening_record.hpp"

#include <algorithm>
#include <cmath>

#include "analysis/fixed_point.hpp"

namespace screendem {

const char* exit_kind_name(ExitKind kind) {
  switch (kind) {
    case ExitKind::underflow: return "underflow";
    case ExitKind::overflow: return "overflow";
    case ExitKind::escaped: return "escaped";
  }
  return "escaped";
}

ScreeningRecord::ScreeningRecord(ScreenLayout layout) : layout_(std::move(layout)) {}

int ScreeningRecord::bin_of(double x) const {
  const int b = static_cast<int>(std::floor(x / layout_.length * layout_.bins));
  return std::clamp(b, 0, layout_.bins - 1);
}

Block& ScreeningRecord::block_at(double t) {
  const auto k = static_cast<std::size_t>(std::max(0.0, std::floor(t / layout_.block_duration)));
  const std::size_t c = classes(), cb = c * static_cast<std::size_t>(layout_.bins);
  while (blocks_.size() <= k) {
    Block b;
    for (auto* v : {&b.fed, &b.underflow, &b.overflow, &b.escaped, &b.holdup_sum, &b.velocity_sum,
                    &b.velocity_count})
      v->assign(c, 0);
    for (auto* v : {&b.underflow_by_bin, &b.slice_velocity_sum, &b.slice_count}) v->assign(cb, 0);
    blocks_.push_back(std::move(b));
  }
  return blocks_[k];
}

void ScreeningRecord::fed(double t, int size_class, double mass) {
  if (size_class < static_cast<int>(classes())) block_at(t).fed[size_class] += mass_units(mass);
}

void ScreeningRecord::removed(const RemovalEvent& e) {
  events_.push_back(e);
  if (e.size_class >= static_cast<int>(classes())) return;
  Block& b = block_at(e.t);
  const std::int64_t m = mass_units(e.mass);
  switch (e.kind) {
    case ExitKind::underflow:
      b.underflow[e.size_class] += m;
      b.underflow_by_bin[e.size_class * layout_.bins + bin_of(e.x)] += m;
      break;
    case ExitKind::overflow: b.overflow[e.size_class] += m; break;
    case ExitKind::escaped: b.escaped[e.size_class] += m; break;
  }
}

void ScreeningRecord::sample(double t, const double* x, const double* vx, const double* mass,
                             const std::uint16_t* size_class, std::size_t n, double deck_shift) {
  Block& b = block_at(t);
  const auto c = classes();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = size_class[i];
    if (k >= c) continue;
    b.holdup_sum[k] += mass_units(mass[i]);
    const double xd = x[i] - deck_shift;
    if (xd < 0.0 || xd > layout_.length) continue;
    const std::int64_t v = speed_units(vx[i]);
    b.velocity_sum[k] += v;
    b.velocity_count[k] += 1;
    const std::size_t slice = k * layout_.bins + bin_of(xd);
    b.slice_velocity_sum[slice] += v;
    b.slice_count[slice] += 1;
  }
  ++b.samples;
}

}  // namespace screendem
