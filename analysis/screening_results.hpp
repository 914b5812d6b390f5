#pragma once
// The screening results of PHYSICS.md §4 from a run's record: the steady-state window, then per
// size class the retained fraction along the deck, the partition number, transport velocity and
// residence times, each with its block-to-block spread (the standard deviation of the per-block
// values over the window's blocks; NaN with fewer than two blocks).

#include <optional>
#include <vector>

#include "analysis/screening_record.hpp"

namespace screendem {

struct ResidenceStats {
  double count = 0, mass_kg = 0, mean_s = 0, spread_s = 0;  // spread: standard deviation
  std::vector<double> histogram_kg;                         // over residence_bin_edges
};

struct ClassResult {
  double diameter = 0.0;
  double feed_kg = 0, underflow_kg = 0, overflow_kg = 0, escaped_kg = 0;  // in the window
  double feed_rate = 0.0;                                                 // kg/s
  std::vector<double> retained, retained_spread;        // R_i at the bin edges (bins + 1 values)
  double partition = 0, partition_spread = 0;           // T_i = overflow / feed
  double transport_velocity = 0, transport_spread = 0;  // mean lab-frame vx over the mesh, m/s
  std::vector<double> slice_velocity;                   // per bin, m/s (NaN where empty)
  double length_over_residence = 0;                     // L / mean overflow residence, m/s
  ResidenceStats underflow, overflow;
};

struct ScreeningResults {
  bool steady = false;            // the auto criterion held (or a start time was given)
  double window_from = 0.0;       // s
  double window_to = 0.0;         // s
  int blocks = 0;                 // whole blocks in the window
  std::vector<double> bin_edges;  // x, m
  std::vector<double> retained_all, retained_all_spread;
  std::vector<double> slice_velocity_all;
  std::vector<double> residence_bin_edges;  // s
  std::vector<ClassResult> classes;
  // partition curve summaries (NaN when T does not cross the level between the classes)
  double d25 = 0, d50 = 0, d75 = 0, imperfection = 0, ecart_probable = 0;
};

// The first block index from which the auto criterion of PHYSICS.md §4 holds over three
// consecutive blocks, if any.
std::optional<std::size_t> steady_state_block(const std::vector<Block>& blocks);

// steady_from: a given start time, or empty for "auto"; end_time: the simulated time reached.
ScreeningResults screening_results(const ScreeningRecord& record, std::optional<double> steady_from,
                                   double end_time);

}  // namespace screendem
