#pragma once
// What a screen run records while it goes (PHYSICS.md §4): every removal as an event, and per block
// of simulated time the fed mass and samples of hold-up and velocity per size class. Results are
// computed from this record (screening_results.hpp); it is plain data, so that it can be reduced
// across ranks and checkpointed.

#include <cstddef>
#include <cstdint>
#include <vector>

namespace screendem {

enum class ExitKind : std::uint8_t { underflow, overflow, escaped };
const char* exit_kind_name(ExitKind kind);

struct RemovalEvent {
  double t = 0.0;  // s
  std::uint64_t id = 0;
  int size_class = 0;  // index into the layout's diameters; == classes for explicit particles
  ExitKind kind = ExitKind::escaped;
  std::uint8_t deck = 0;   // a multi-deck screen: the deck it left (0 the top one)
  double x = 0.0;          // deck-frame x where it left (underflow: where it crossed z = 0), m
  double mass = 0.0;       // kg
  double residence = 0.0;  // s since it first crossed x = 0; NaN if it never did
};

struct ScreenLayout {
  std::vector<double> diameters;  // per size class, ascending, m
  double length = 1.0;            // mesh length L, m
  int bins = 1;                   // along x over [0, L]
  double block_duration = 1.0;    // s
};

// Sums over one block of simulated time [k T, (k+1) T); per class c, per bin b at c * bins + b.
// Masses and velocities in the integer units of fixed_point.hpp, so that the sums (and their
// reduction across ranks) do not depend on the order of the terms.
struct Block {
  std::vector<std::int64_t> fed, underflow, overflow, escaped;  // mass units
  std::vector<std::int64_t> underflow_by_bin;
  std::vector<std::int64_t> holdup_sum;                    // over samples, whole deck
  std::vector<std::int64_t> velocity_sum, velocity_count;  // over the mesh, 0 <= x <= L
  std::vector<std::int64_t> slice_velocity_sum, slice_count;
  std::int64_t samples = 0;
};

class ScreeningRecord {
 public:
  explicit ScreeningRecord(ScreenLayout layout);

  // A particle of this class entered the scene at time t.
  void fed(double t, int size_class, double mass);
  void removed(const RemovalEvent& event);
  // One sample at time t of the particles on the deck: deck-frame x (deck at rest), lab-frame
  // x-velocity, mass and class.
  void sample(double t, const double* x, const double* vx, const double* mass,
              const std::uint16_t* size_class, std::size_t n, double deck_shift);

  // The record as bytes, and the sum of records from several ranks: blocks add up (the samples
  // count is every rank's, taken once), events are merged in (time, id) order.
  std::vector<std::byte> to_bytes() const;
  // Reads the records of `ranks` ranks, concatenated, into this one (which must be empty).
  void merge_from(const std::vector<std::byte>& bytes, int ranks);
  // The same from a pointer; returns where the bytes after them start (records of several decks
  // one after the other).
  const std::byte* merge_from(const std::byte* bytes, int ranks);

  // Puts the events in (time, id) order, the order of a merge.
  void sort_events();

  const ScreenLayout& layout() const { return layout_; }
  std::size_t classes() const { return layout_.diameters.size(); }
  const std::vector<RemovalEvent>& events() const { return events_; }
  const std::vector<Block>& blocks() const { return blocks_; }
  int bin_of(double x) const;

 private:
  Block& block_at(double t);

  ScreenLayout layout_;
  std::vector<RemovalEvent> events_;
  std::vector<Block> blocks_;
};

}  // namespace screendem
