#pragma once
// Everything a run needs to continue bit for bit (DESIGN.md §4, checkpoint.h5): the particles with
// every per-particle value (forces, predicted velocities, springs against walls and wires, the
// positions of the last rebuild), the springs between particles, the feeder's counters, the step,
// the statistics and the balance. Plain data: io/checkpoint_file.cpp stores it in HDF5.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "solver/contact/contact_history.hpp"

namespace screendem {

struct CheckpointState {
  std::string config;  // the effective configuration that matters (see checkpoint_file.hpp)
  std::int64_t step = 0;
  double time_step = 0.0;
  std::uint64_t next_id = 0;
  std::uint64_t feeder_attempts = 0;
  std::vector<std::int64_t> feeder_inserted;  // per size class
  std::uint64_t particle_count = 0;
  std::vector<std::byte> particles;           // ParticleStore::pack of every particle
  ContactHistory history;                     // every spring between particles, both orientations
  std::vector<std::int64_t> balance;          // MassBalance, 8 values
  std::vector<std::int64_t> balance_samples;  // per sample: t bits, then 10 values
  std::vector<std::byte> record;              // ScreeningRecord::to_bytes of the whole run
  std::vector<std::byte> bodies;              // every clump's body (simulation_bodies.cpp)
  std::vector<std::int64_t> counters;         // rebuilds, repartitions, particle steps
};

}  // namespace screendem
