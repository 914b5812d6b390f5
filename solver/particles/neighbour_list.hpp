#pragma once
// Linked-cell neighbour search with a Verlet skin, building a full list: every particle lists all
// partners within r_i + r_j + reach + skin (reach: how far beyond contact cohesion acts, else 0),
// sorted by the partner's global id, so that per-particle sums
// run in the canonical partner-id order on any rank count (DESIGN.md §3). Both entries of a pair
// name the pair: the force pass computes a pair inside a block of particles once and hands the
// partner's entry its result, found by the pair, bit for bit what the partner would compute; no
// force is ever added into another particle's sum out of order.

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "solver/particles/capacity.hpp"
#include "solver/particles/particle_store.hpp"
#include "solver/particles/staggered_allocator.hpp"

namespace screendem {

// The box the cells cover; periodic axes wrap, the others clamp.
struct CellBox {
  std::array<double, 3> lower{}, upper{};
  std::array<bool, 3> periodic{};
  double length(int axis) const { return upper[axis] - lower[axis]; }
};

// What a pair keeps from step to step, chosen by the scene's laws: the tangential spring where a
// law has friction, the bridge flag where the cohesion law makes liquid bridges.
struct PairHistoryKept {
  bool springs = true;
  bool bridges = false;
  bool any() const { return springs || bridges; }
};

struct NeighbourList {
  PairHistoryKept kept;  // set once by the owner; build sizes the history arrays by it

  // CSR: partners of particle i are entries offset[i] .. offset[i+1]-1 (an entry's owner is not
  // stored: the kernels take it from the ranges per block, owners_of_rows).
  HotVector<std::uint32_t> offset;
  HotVector<std::uint32_t> partner;  // storage index of the partner (sorted by its id, the key)
  // The pair's index per entry (both entries of a pair name it), numbered in the order of the
  // entries that set it (sets_pair), so that the pairs a block's rows set follow each other.
  // Where kept.springs, the tangential spring displacement per pair, m (history), as the pair's
  // particle stored first sees it (reads_negated: the other side reads 0 - s). One more spring
  // past the pairs: the pair kernel writes there what it discards (a store without a branch).
  HotVector<std::uint32_t> pair;
  HotVector<double> shear_x, shear_y, shear_z;
  // 1 where the pair holds a liquid bridge (history; sized only where kept.bridges)
  HotVector<std::uint8_t> bridged;

  std::size_t entries() const { return partner.size(); }
  std::size_t pairs() const { return shear_x.empty() ? 0 : shear_x.size() - 1; }
  bool keeps_springs() const { return !shear_x.empty(); }
  // where pair_kernel writes a spring it discards
  std::uint32_t discard() const { return static_cast<std::uint32_t>(pairs()); }
};

// Whether particle i's entry with this partner reads its pair's spring negated (as 0 - s): the
// list keeps each spring as the particle stored first sees it (for a pair with a ghost, which is
// stored before the owned particles, the ghost).
inline bool reads_negated(std::uint32_t i, std::uint32_t partner) {
  return partner < i;
}
// A spring component as a side sees it: s, or 0 - s where it reads_negated (not -s: a released
// spring, +0, stays +0 on both sides). Without a branch: b + m s with (b, m) = (-0, 1) gives s
// exactly and (+0, -1) gives 0 - s (the pair kernel's lanes use the same two tables).
inline constexpr double seen_base[2] = {-0.0, 0.0}, seen_sign[2] = {1.0, -1.0};
inline double as_seen(double s, bool negated) {
  return seen_base[negated] + seen_sign[negated] * s;
}
// Whether particle i's entry with this partner is the one that numbers the pair and sets its
// spring when a history is imported or carried over (each pair once): the side stored first, or
// the only side (a ghost's partner; ghosts are stored before the first owned particle).
inline bool sets_pair(std::uint32_t i, std::uint32_t partner, std::uint32_t first_owned) {
  return (partner > i) | (partner < first_owned);
}
// The entry of particle i's row whose partner is j (there is one: a pair is listed on both sides).
inline std::uint32_t entry_with(const NeighbourList& list, std::uint32_t i, std::uint32_t j) {
  std::uint32_t e = list.offset[i];
  while (list.partner[e] != j) ++e;
  return e;
}
// The spring that entry e of particle i sees (the list keeps springs).
inline std::array<double, 3> spring_of(const NeighbourList& list, std::uint32_t i,
                                       std::uint32_t e) {
  const std::uint32_t k = list.pair[e];
  const bool negated = reads_negated(i, list.partner[e]);
  return {as_seen(list.shear_x[k], negated), as_seen(list.shear_y[k], negated),
          as_seen(list.shear_z[k], negated)};
}
// Sets the pair's spring to s as entry e of particle i sees it.
inline void set_spring(NeighbourList& list, std::uint32_t i, std::uint32_t e,
                       const std::array<double, 3>& s) {
  const std::uint32_t k = list.pair[e];
  const bool negated = reads_negated(i, list.partner[e]);
  list.shear_x[k] = as_seen(s[0], negated);  // the same rule both ways
  list.shear_y[k] = as_seen(s[1], negated);
  list.shear_z[k] = as_seen(s[2], negated);
}

// The owner of each entry of rows first .. last-1, from the rows' ranges: out[e - offset[first]]
// is the storage index of the particle entry e belongs to.
// out has room for 8 values past the rows' last entry: each row is written eight at a time (one
// vector store for most rows of a bed), the next row overwriting what ran past the end of this one.
inline void owners_of_rows(const NeighbourList& list, std::uint32_t first, std::uint32_t last,
                           std::uint32_t* out) {
  const std::uint32_t begin = list.offset[first];
  for (std::uint32_t i = first; i < last; ++i) {
    std::uint32_t* row = out + (list.offset[i] - begin);
    const std::uint32_t length = list.offset[i + 1] - list.offset[i];
    for (std::uint32_t k = 0; k < length; k += 8)
      for (std::uint32_t l = 0; l < 8; ++l) row[k + l] = i;
  }
}
// The same for the whole list (tests and benchmarks).
inline std::vector<std::uint32_t> owners_of_entries(const NeighbourList& list) {
  std::vector<std::uint32_t> owner(list.entries() + 8);
  if (list.entries() > 0)
    owners_of_rows(list, 0, static_cast<std::uint32_t>(list.offset.size() - 1), owner.data());
  owner.resize(list.entries());
  return owner;
}

// Whether a pair has history to carry over a rebuild: a spring that is not zero (either sign of
// zero: an all-zero spring comes back +0) or a liquid bridge (contact_history.cpp exports these,
// remove_from_list keeps their bits).
inline bool holds_history(double shear_x, double shear_y, double shear_z, std::uint8_t bridged) {
  return shear_x != 0.0 || shear_y != 0.0 || shear_z != 0.0 || bridged != 0;
}

// The list without the particles whose keep flag is 0 (one flag per particle, ghosts included:
// their ranges are empty; the first first_owned are ghosts), in place and without a cell search:
// every other entry keeps its order, spring and bridge, its indices renumbered as
// ParticleStore::compact renumbers the particles (new_index: each particle's index among the kept
// ones, written here).
void remove_from_list(NeighbourList& list, const std::vector<std::uint8_t>& keep,
                      std::uint32_t first_owned, std::vector<std::uint32_t>& new_index);

class NeighbourSearch {
 public:
  NeighbourSearch(CellBox box, double skin, double max_radius, double reach = 0.0);

  // Wraps periodic coordinates into the box (this changes their bits, so the rebuild steps are part
  // of the state: a restart must rebuild exactly where the uninterrupted run did), sorts the
  // particles by cell and rebuilds the list
  // (history not carried: see contact_history.hpp; the arrays list.kept asks for are sized, the
  // bridges cleared).
  void rebuild(ParticleStore& particles, NeighbourList& list);
  // The two halves of rebuild, for several ranks (ghosts arrive in between): wrap, sort by cell and
  // take the reference positions (no ghosts present) ...
  void prepare(ParticleStore& particles);
  // Periodic coordinates into the box (prepare's first half; several ranks wrap before the
  // particles migrate, so that each goes to the slab it is in).
  void wrap_periodic(ParticleStore& particles) const;
  // Sorts by cell only: positions, views and reference positions keep their bits (a restart).
  void sort(ParticleStore& particles) { sort_by_cell(particles); }
  // ... then the lists of the owned particles, whose partners may be ghosts.
  void build(ParticleStore& particles, NeighbourList& list);

  double skin() const { return skin_; }
  std::size_t allocated_bytes() const {
    return screendem::allocated_bytes(cell_start_, cell_of_particle_, order_, stencil_, runs_,
                                      candidates_, by_id_, members_, pairs_from_);
  }
  const CellBox& box() const { return box_; }
  // 1/L on periodic axes and 0 on the others: d -= L * round(d * inv_length) is the minimum image.
  const std::array<double, 3>& inv_length() const { return inv_length_; }

 private:
  std::array<int, 3> cell_of(double x, double y, double z) const;
  // z runs fastest: decks and beds are wide and shallow, so that particles that meet lie close in
  // storage (a pair computed once leaves its partner's result where the partner's block soon reads
  // it). Only the layers in use are numbered, which keeps the order of the whole grid's cells.
  std::uint32_t cell_index(int cx, int cy, int cz) const {
    return static_cast<std::uint32_t>((cx * cells_[1] + cy) * z_layers_ + (cz - z_first_));
  }
  // Cells of every particle, and their indices in cell order (stable) into members; cell_start_
  // marks where each cell's run begins.
  void bucket_by_cell(const ParticleStore& particles, std::vector<std::uint32_t>& members);
  void sort_by_cell(ParticleStore& particles);
  // The cells whose members a member of this cell is tested against (runs_): itself and the
  // neighbours of higher index, so that each pair is tested once.
  void build_half_stencil(int cx, int cy, int cz);
  // The particles within listing reach of members_[m] among the half stencil's members after it,
  // into candidates_; how many.
  template <bool PeriodicX, bool PeriodicY, bool PeriodicZ>
  std::uint32_t find_near(const ParticleStore& particles, std::uint32_t m);
  // Every pair within listing reach of which one is owned, into both rows of the list (partner
  // and offset; pair left as scratch), each row in ascending partner id.
  void find_pairs(const ParticleStore& particles, NeighbourList& list);

  CellBox box_;
  double skin_;
  double margin_;  // reach + skin: listed within r_i + r_j + margin_
  std::array<int, 3> cells_{};
  // the layers along z that hold particles at the last bucketing: z_first_ .. + z_layers_ - 1
  int z_first_ = 0, z_layers_ = 1;
  std::array<double, 3> inv_cell_size_{};
  std::array<double, 3> inv_length_{};  // 1/L on periodic axes, 0 elsewhere (minimum image)
  std::vector<std::uint32_t> cell_start_, cell_of_particle_, order_;
  std::vector<std::uint32_t> stencil_;  // a cell and its neighbours of higher index
  // the half stencil's members as runs [begin, end) of members_ (build_half_stencil)
  std::vector<std::pair<std::uint32_t, std::uint32_t>> runs_;
  std::vector<std::uint32_t> candidates_;                  // one particle's, as build finds them
  std::vector<std::pair<GlobalId, std::uint32_t>> by_id_;  // the same, with their ids, sorted
  std::vector<std::uint32_t> members_;                     // particle indices bucketed by cell
  // where the pairs found from members_[m] begin in find_pairs' scratch (the list's pair column)
  std::vector<std::uint32_t> pairs_from_;
};

}  // namespace screendem
