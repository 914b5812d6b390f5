// Simulation::memory_use: the run's arrays by name (see memory_use.hpp).

#include "solver/memory_use.hpp"

#include "solver/particles/capacity.hpp"
#include "solver/simulation.hpp"

namespace screendem {

std::vector<ArrayBytes> Simulation::memory_use() const {
  const ParticleStore& p = particles_;
  const NeighbourList& l = list_;
  std::vector<ArrayBytes> use{
      {"particles: position, velocity, angular velocity",
       allocated_bytes(p.x, p.y, p.z, p.vx, p.vy, p.vz, p.wx, p.wy, p.wz)},
      {"particles: force, torque", allocated_bytes(p.fx, p.fy, p.fz, p.tx, p.ty, p.tz)},
      {"particles: positions at the last rebuild", allocated_bytes(p.ref_x, p.ref_y, p.ref_z)},
      {"particles: radius, masses, inverse inertia",
       allocated_bytes(p.radius, p.mass, p.inv_inertia, p.contact_mass)},
      {"particles: springs against walls (of those touching one)",
       allocated_bytes(p.wall_block) + p.wall_springs.allocated_bytes()},
      {"particles: springs against the deck (of those on it)",
       allocated_bytes(p.deck_block, p.deck_held) + p.deck_springs.allocated_bytes()},
      {"particles: partner view (with the predicted velocities)", allocated_bytes(p.view)},
      {"particles: index at the springs' export", allocated_bytes(p.index_at_export)},
      {"particles: the cell sort's cycles (it reorders in place)",
       allocated_bytes(p.permute_seen, p.permute_walk, p.permute_row)},
  };
  // the rest of the store (ids, material, body, size class, deck, screen times, and any array
  // added later), so that the total is always the store's
  std::size_t named = 0;
  for (const ArrayBytes& a : use) named += a.bytes;
  use.push_back(
      {"particles: ids, classes, decks, screen times and the rest", p.allocated_bytes() - named});
  use.insert(use.end(),
             {
                 {"list: offsets", allocated_bytes(l.offset)},
                 {"list: partner, pair", allocated_bytes(l.partner, l.pair)},
                 {"list: springs (per pair)", allocated_bytes(l.shear_x, l.shear_y, l.shear_z)},
                 {"list: bridges", allocated_bytes(l.bridged)},
                 {"history across rebuilds",
                  std::visit([](const auto& h) { return h.allocated_bytes(); }, history_)},
                 {"cell search", search_.allocated_bytes()},
                 // one block's, or one per particle (each pair once, or clumps)
                 {"contact-edge corrections of the step",
                  allocated_bytes(edge_x_, edge_y_, edge_z_), !edges_per_particle_},
                 {"pair kernel work space (per block of 1024 particles)",
                  pair_scratch_.allocated_bytes(), true},
                 {"removals, ranks, clumps",
                  allocated_bytes(keep_, keep_all_, new_index_, rank_x_, index_of_id_)},
             });
  return use;
}

}  // namespace screendem
