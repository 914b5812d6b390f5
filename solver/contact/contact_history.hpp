#pragma once
// The tangential springs of all active particle-particle contacts and the pairs' liquid bridges,
// keyed by the pair of global ids (or, exported by index on one rank, by the owner's and the
// partner's storage index at the export: export_history_by_index).
// A neighbour-list rebuild exports the history here and imports it into the new list, so it
// survives re-sorting, removals and migration between ranks; it is also what a checkpoint
// stores.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/particles/capacity.hpp"
#include "solver/particles/neighbour_list.hpp"

namespace screendem {

struct ContactHistory {
  // only pairs with a spring that is not zero or a bridge, each in both orientations; sorted by
  // (owner, partner), or (by_export_index()) grouped by owner in the storage order of the export,
  // each owner's rows by partner id
  std::vector<GlobalId> owner, partner;
  std::vector<double> shear_x, shear_y, shear_z;
  std::vector<std::uint8_t> bridged;  // 1: the pair holds a liquid bridge
  // by_export_index(): the rows of the particle stored at index i at the export are
  // first_row[i] .. first_row[i + 1] - 1 (ParticleStore::index_at_export says where that is now);
  // empty when the rows are sorted. Such rows have no owner column (first_row says it), name the
  // partner by its index at the export (partner_at_export; partner is empty), and have only the
  // columns the list keeps (no springs without friction, no bridges without cohesion).
  std::vector<std::uint32_t> first_row, partner_at_export;
  bool by_export_index() const { return !first_row.empty(); }
  std::size_t size() const { return by_export_index() ? partner_at_export.size() : partner.size(); }
  std::size_t allocated_bytes() const {
    return screendem::allocated_bytes(owner, partner, shear_x, shear_y, shear_z, bridged, first_row,
                                      partner_at_export);
  }
  void clear();
  void reserve(std::size_t rows);  // with slack (capacity.hpp)
  // Row k as bytes (owner, partner, spring, bridge: what migration sends and a checkpoint
  // gathers); the row read back is appended.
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

// Collects the non-zero springs and the bridges of the list (list.bridged, where it is sized),
// sorted by (owner id, partner id).
void export_history(const ParticleStore& particles, const NeighbourList& list,
                    ContactHistory& history, SpringHolders holders);
// The same rows for every_entry without a sort, grouped by owner in storage order
// (history.by_export_index()), each particle's index noted in particles.index_at_export: for a rank
// that keeps its particles to the next import (no migration), which then finds each particle's
// rows without a search (the export above sorts the particles by id, the import binary-searches
// each).
void export_history_by_index(ParticleStore& particles, const NeighbourList& list,
                             ContactHistory& history);
// Sets each list entry's spring from the history (zero where the pair has none), and its bridge
// where list.bridged is sized.
void import_history(const ParticleStore& particles, const ContactHistory& history,
                    NeighbourList& list);

}  // namespace screendem
