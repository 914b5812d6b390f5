#include "analysis/screening_record.hpp"

#include <algorithm>
#include <cmath>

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
    for (auto* v : {&b.fed_kg, &b.underflow_kg, &b.overflow_kg, &b.escaped_kg, &b.holdup_kg_sum,
                    &b.velocity_sum, &b.velocity_count})
      v->assign(c, 0.0);
    for (auto* v : {&b.underflow_kg_by_bin, &b.slice_velocity_sum, &b.slice_count})
      v->assign(cb, 0.0);
    blocks_.push_back(std::move(b));
  }
  return blocks_[k];
}

void ScreeningRecord::fed(double t, int size_class, double mass) {
  if (size_class < static_cast<int>(classes())) block_at(t).fed_kg[size_class] += mass;
}

void ScreeningRecord::removed(const RemovalEvent& e) {
  events_.push_back(e);
  if (e.size_class >= static_cast<int>(classes())) return;
  Block& b = block_at(e.t);
  switch (e.kind) {
    case ExitKind::underflow:
      b.underflow_kg[e.size_class] += e.mass;
      b.underflow_kg_by_bin[e.size_class * layout_.bins + bin_of(e.x)] += e.mass;
      break;
    case ExitKind::overflow: b.overflow_kg[e.size_class] += e.mass; break;
    case ExitKind::escaped: b.escaped_kg[e.size_class] += e.mass; break;
  }
}

void ScreeningRecord::sample(double t, const double* x, const double* vx, const double* mass,
                             const std::uint16_t* size_class, std::size_t n, double deck_shift) {
  Block& b = block_at(t);
  const auto c = classes();
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = size_class[i];
    if (k >= c) continue;
    b.holdup_kg_sum[k] += mass[i];
    const double xd = x[i] - deck_shift;
    if (xd < 0.0 || xd > layout_.length) continue;
    b.velocity_sum[k] += vx[i];
    b.velocity_count[k] += 1.0;
    const std::size_t slice = k * layout_.bins + bin_of(xd);
    b.slice_velocity_sum[slice] += vx[i];
    b.slice_count[slice] += 1.0;
  }
  ++b.samples;
}

}  // namespace screendem
