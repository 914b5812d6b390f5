#pragma once
// The particles of a run spread over ranks by slabs along x (DESIGN.md §3), as named operations on
// the particle store: `migrate` (particles that left the slab go to their new owner with the
// springs they hold), `gather_ghosts` (copies of the neighbours' particles within one cutoff of the
// slab's faces, put in front of the owned ones) and `refresh_ghosts` (their views, every step).
// Only the owned particles are integrated; a pair across a face is computed on both sides from the
// same bits.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "partitioning/communicator.hpp"
#include "partitioning/slab_partition.hpp"
#include "solver/contact/contact_history.hpp"
#include "solver/particles/particle_store.hpp"

namespace screendem {

class Decomposition {
 public:
  // ghost_width: how far beyond a face a neighbour's particle can still meet one of ours (the
  // largest interaction range, largest diameter + skin, plus the reach of the largest clump,
  // whose members may lie that far outside their owner's slab). periodic_x: the box's x faces
  // when x is periodic; the first and the last slab are then neighbours across them (their
  // ghosts keep their positions: the pairs' minimum image finds them, as on one rank).
  Decomposition(Slabs slabs, double ghost_width, Communicator comm,
                std::optional<std::array<double, 2>> periodic_x = std::nullopt);

  const Communicator& communicator() const { return comm_; }
  int rank() const { return comm_.rank(); }
  int ranks() const { return comm_.size(); }
  const Slabs& slabs() const { return slabs_; }
  void set_slabs(Slabs slabs) { slabs_ = std::move(slabs); }
  double slab_lower() const { return slabs_.lower_x[rank()]; }
  double slab_upper() const { return slabs_.lower_x[rank() + 1]; }

  // Sends every owned particle whose rank_x (its x, or its clump's centre of mass) lies outside
  // this slab to its owner, with the history rows it owns (owner id = its id); appends what
  // arrives. Ghosts must have been dropped.
  void migrate(ParticleStore& particles, ContactHistory& history,
               const std::vector<double>& rank_x);
  // Puts the neighbours' particles within one cutoff of this slab in front as ghosts.
  void gather_ghosts(ParticleStore& particles);
  // Copies the current views of the owners into the ghosts.
  void refresh_ghosts(ParticleStore& particles);
  // Particles that leave without a rebuild (Simulation::remove_in_place), in two halves around
  // the list's own renumbering. keep has one flag per particle, ghosts included, the owned ones
  // set: each neighbour learns which of the particles it sent left, and the ghosts' flags are
  // filled in ...
  void find_departed_ghosts(std::vector<std::uint8_t>& keep);
  // ... then the particles this rank sends as ghosts are renumbered as ParticleStore::compact
  // renumbers them (new_index: each particle's index among the kept ones), the ghost counts
  // lowered.
  void renumber_after_removal(const std::vector<std::uint8_t>& keep,
                              const std::vector<std::uint32_t>& new_index);
  // Ghosts in front: from the lower neighbour, then from the upper one.
  std::size_t ghosts() const { return from_lower_ + from_upper_; }

 private:
  Communicator comm_;
  Slabs slabs_;
  double ghost_width_;
  std::optional<std::array<double, 2>> periodic_x_;
  std::vector<std::uint32_t> send_lower_, send_upper_;  // owned particles others hold as ghosts
  std::size_t from_lower_ = 0, from_upper_ = 0;
  std::vector<std::byte> to_lower_, to_upper_, from_lower_bytes_, from_upper_bytes_;
};

}  // namespace screendem
