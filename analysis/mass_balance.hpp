#pragma once
// The mass balance of a screen run and its samples: counted by the time loop, written by io.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "analysis/screening_record.hpp"

namespace screendem {

// Where the mass went; fed = on deck + underflow + overflow + escaped at every step, exactly:
// masses are counted in the integer units of analysis/fixed_point.hpp.
struct MassBalance {
  std::int64_t fed = 0, underflow = 0, overflow = 0, escaped = 0;  // particles
  std::int64_t fed_mass = 0, underflow_mass = 0, overflow_mass = 0, escaped_mass = 0;
  std::int64_t& count(ExitKind k) {
    return k == ExitKind::underflow ? underflow : k == ExitKind::overflow ? overflow : escaped;
  }
  std::int64_t& mass(ExitKind k) {
    return k == ExitKind::underflow  ? underflow_mass
           : k == ExitKind::overflow ? overflow_mass
                                     : escaped_mass;
  }
  // its wire format (the sums over ranks, the checkpoint): the fields in this order
  static constexpr std::size_t fields = 8;
  std::array<std::int64_t, fields> values() const {
    return {fed,      underflow,      overflow,      escaped,
            fed_mass, underflow_mass, overflow_mass, escaped_mass};
  }
  static MassBalance from(const std::int64_t* v) {
    return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
  }
};

// One sample of the balance (every analysis.interval steps of a screen run).
struct BalanceSample {
  double t;
  std::int64_t on_deck, on_deck_mass;
  MassBalance balance;
  // its counts' wire format (t apart): on_deck, on_deck_mass, then the balance's
  static constexpr std::size_t fields = 2 + MassBalance::fields;
  void append_counts(std::vector<std::int64_t>& out) const {
    out.push_back(on_deck);
    out.push_back(on_deck_mass);
    for (std::int64_t v : balance.values()) out.push_back(v);
  }
  static BalanceSample from(double at, const std::int64_t* v) {
    return {at, v[0], v[1], MassBalance::from(v + 2)};
  }
};

}  // namespace screendem
