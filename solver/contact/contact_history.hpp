#pragma once
// The tangential springs of all active particle-particle contacts and the pairs' liquid bridges,
// in one of two forms: keyed by the pair of global ids (ContactHistory), or, exported on one rank
// and read only by the next import, keyed by the owner's and the partner's storage index at the
// export (ContactHistoryByIndex).
// A neighbour-list rebuild exports the history here and imports it into the new list, so it
// survives re-sorting, removals and migration between ranks; the form by ids is also what a
// checkpoint stores.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/particles/capacity.hpp"
#include "solver/particles/neighbour_list.hpp"

namespace screendem {

struct ContactHistory {
  // only pairs with a spring that is not zero or a bridge, each in both orientations, sorted by
  // (owner, partner)
  std::vector<GlobalId> owner, partner;
  std::vector<double> shear_x, shear_y, shear_z;
  std::vector<std::uint8_t> bridged;  // 1: the pair holds a liquid bridge
  std::size_t size() const { return partner.size(); }
  std::size_t allocated_bytes() const {
    return screendem::allocated_bytes(owner, partner, shear_x, shear_y, shear_z, bridged);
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

// The same pairs for a rank that keeps its particles to the next import (no migration), each
// once: in the rows of the side stored first at the export, grouped by that owner in the storage
// order of the export, each owner's rows by partner id. The rows of the particle stored at index i
// then are first_row[i] .. first_row[i + 1] - 1 (ParticleStore::index_at_export says where that
// particle is now); its partner's side takes the exact negative. No owner column (first_row says
// it), the partner named by its index at the export, and only the columns the list keeps (no
// springs without friction, no bridges without cohesion).
struct ContactHistoryByIndex {
  std::vector<std::uint32_t> first_row, partner_at_export;
  std::vector<double> shear_x, shear_y, shear_z;
  std::vector<std::uint8_t> bridged;
  std::size_t size() const { return partner_at_export.size(); }
  std::size_t allocated_bytes() const {
    return screendem::allocated_bytes(first_row, partner_at_export, shear_x, shear_y, shear_z,
                                      bridged);
  }
  void clear();
};

// Which list entries hold a pair's spring.
enum class SpringHolders {
  every_entry,   // both sides (simulation.canonical_order): each entry gives its own orientation
  later_partner  // the side whose partner comes later in storage (the one that computes the
                 // pair with canonical_order = false), its partner's row the negative, -s
};

// Collects the non-zero springs and the bridges of the list (list.bridged, where it is sized),
// sorted by (owner id, partner id).
void export_history(const ParticleStore& particles, const NeighbourList& list,
                    ContactHistory& history, SpringHolders holders);
// The same pairs for every_entry without a sort, by export index and each once (the partner's
// orientation is the exact negative, as the pair kernel keeps it), each particle's index noted in
// particles.index_at_export: the next import then finds each particle's rows without a search
// (the export above sorts the particles by id, the import binary-searches each).
void export_history_by_index(ParticleStore& particles, const NeighbourList& list,
                             ContactHistoryByIndex& history);
// Sets each list entry's spring from the history (zero where the pair has none), and its bridge
// where list.bridged is sized.
void import_history(const ParticleStore& particles, const ContactHistory& history,
                    NeighbourList& list);
void import_history(const ParticleStore& particles, const ContactHistoryByIndex& history,
                    NeighbourList& list);

}  // namespace screendem
