#include "analysis/screening_record.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "analysis/fixed_point.hpp"

namespace screendem {

const char* exit_kind_name(ExitKind kind) {
  switch (kind) {
    case ExitKind::underflow:
      return "underflow";
    case ExitKind::overflow:
      return "overflow";
    case ExitKind::escaped:
      return "escaped";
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
    case ExitKind::overflow:
      b.overflow[e.size_class] += m;
      break;
    case ExitKind::escaped:
      b.escaped[e.size_class] += m;
      break;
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

namespace {

template <class T>
void put(std::vector<std::byte>& out, const T& v) {
  const std::size_t at = out.size();
  out.resize(at + sizeof(T));
  std::memcpy(out.data() + at, &v, sizeof(T));
}
template <class T>
T take(const std::byte*& in) {
  T v;
  std::memcpy(&v, in, sizeof(T));
  in += sizeof(T);
  return v;
}

template <class Fn>
void for_each_sum(Block& b, Fn&& fn) {
  for (auto* v : {&b.fed, &b.underflow, &b.overflow, &b.escaped, &b.underflow_by_bin, &b.holdup_sum,
                  &b.velocity_sum, &b.velocity_count, &b.slice_velocity_sum, &b.slice_count})
    fn(*v);
}

}  // namespace

std::vector<std::byte> ScreeningRecord::to_bytes() const {
  std::vector<std::byte> out;
  put(out, static_cast<std::uint64_t>(events_.size()));
  for (const auto& e : events_) put(out, e);
  put(out, static_cast<std::uint64_t>(blocks_.size()));
  for (Block b : blocks_) {
    put(out, b.samples);
    for_each_sum(b, [&](std::vector<std::int64_t>& v) {
      for (std::int64_t x : v) put(out, x);
    });
  }
  return out;
}

void ScreeningRecord::merge_from(const std::vector<std::byte>& bytes, int ranks) {
  merge_from(bytes.data(), ranks);
}

const std::byte* ScreeningRecord::merge_from(const std::byte* in, int ranks) {
  for (int r = 0; r < ranks; ++r) {
    const auto events = take<std::uint64_t>(in);
    for (std::uint64_t k = 0; k < events; ++k) events_.push_back(take<RemovalEvent>(in));
    const auto blocks = take<std::uint64_t>(in);
    for (std::uint64_t k = 0; k < blocks; ++k) {
      Block& b = block_at((static_cast<double>(k) + 0.5) * layout_.block_duration);
      const auto samples = take<std::int64_t>(in);
      b.samples = std::max(b.samples, samples);  // every rank samples at the same steps
      for_each_sum(b, [&](std::vector<std::int64_t>& v) {
        for (std::int64_t& x : v) x += take<std::int64_t>(in);
      });
    }
  }
  sort_events();
  return in;
}

void ScreeningRecord::sort_events() {
  std::stable_sort(events_.begin(), events_.end(),
                   [](const RemovalEvent& a, const RemovalEvent& b) {
                     return a.t != b.t ? a.t < b.t : a.id < b.id;
                   });
}

}  // namespace screendem
