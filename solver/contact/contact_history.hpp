#pragma once
// The tangential springs of all active particle-particle contacts, keyed by the pair of global ids.
// A neighbour-list rebuild exports the history here and imports it into the new list, so it
// survives re-sorting, removals and migration between ranks; it is also what a checkpoint
// stores.

#include <cstddef>
#include <vector>

#include "particles/neighbour_list.hpp"

namespace screendem {

struct ContactHistory {
  // sorted by (owner, partner); only springs that are not zero, each in both orientations
  std::vector<GlobalId> owner, partner;
  std::vector<double> shear_x, shear_y, shear_z;
  std::size_t size() const { return owner.size(); }
  void clear();
  // Row k as bytes (owner, partner, spring: what migration sends and a checkpoint gathers); the
  // row read back is appended.
  void pack_row(std::size_t k, std::vector<std::byte>& out) const;
  const std::byte* unpack_row(const std::byte* in);
  // Restores the (owner, partner) order after rows were appended (migration).
  void sort();
};

// Which list entries hold a pair's spring.
enum class SpringHolders {
  every_entry,   // both sides (simulation.canonical_order): each entry gives its own orientation
  later_partner  // only the side whose partner comes later in storage (the one that computes the
                 // pair with canonical_order = false; the other side's spring is stale)
};

// Collects the non-zero springs of the list, sorted by (owner id, partner id).
void export_history(const ParticleStore& particles, const NeighbourList& list,
                    ContactHistory& history, SpringHolders holders);
// Sets each list entry's spring from the history (zero where the pair has none).
void import_history(const ParticleStore& particles, const ContactHistory& history,
                    NeighbourList& list);

}  // namespace screendem
