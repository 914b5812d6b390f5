#pragma once
// Structure-of-arrays store of the spheres one rank owns. Hot data only; every array has one
// entry per particle, in storage order (cell order after each neighbour-list rebuild).

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "solver/particles/spring_pool.hpp"
#include "solver/particles/staggered_allocator.hpp"

namespace screendem {

using GlobalId = std::uint64_t;

// What a partner's side of a contact reads, packed so that one partner costs one or two cache lines
// instead of eleven; refreshed from the arrays below after every drift, and what a ghost carries
// (partitioning/decomposition.hpp, GhostRecord).
struct PartnerView {
  double x, y, z, radius;
  double vx, vy, vz;  // velocity predicted at the end of the step (its only copy)
  double wx, wy, wz;  // angular velocity predicted at the end of the step (its only copy)
  double inv_inertia;
  double contact_mass;  // ParticleStore::mass_in_contacts: the pair's dashpot reads it here
};

// What the integrator multiplies a particle's force by: a free sphere's 1 / mass; 0 for a clump's
// member (body != 0), which its body moves.
inline double inverse_mass(double mass, std::int32_t body) {
  return body == 0 ? 1.0 / mass : 0.0;
}

struct ParticleStore {
  // state
  HotVector<double> x, y, z;     // position, m
  HotVector<double> vx, vy, vz;  // velocity, m/s (full step between steps, half step inside one)
  HotVector<double> wx, wy, wz;  // angular velocity, rad/s
  HotVector<double> fx, fy, fz;  // contact force, N
  HotVector<double> tx, ty, tz;  // contact torque, N m
  // positions at the last neighbour-list rebuild (for the skin criterion)
  HotVector<double> ref_x, ref_y, ref_z;
  // properties
  // inv_inertia = 0: rotation locked (a clump's member: its body turns it). No inverse mass
  // (inverse_mass, from mass and body) nor damping against the walls (WallConstants, from the
  // view's contact mass): what is computed where it is used is not stored.
  HotVector<double> radius, mass, inv_inertia;
  HotVector<GlobalId> id;
  // the index of the particle's material in the scene's list (held only in scenes of several
  // materials, Columns::materials; material_of)
  HotVector<std::uint16_t> material;
  // clumps (held only in scenes with clumps, Columns::clumps): 1 + the index of the body a member
  // sphere belongs to (0: a free sphere; body_of), and the mass its contacts see (the whole
  // clump's; 0 for a free sphere, whose own mass is used; mass_in_contacts)
  HotVector<std::int32_t> body;
  HotVector<double> contact_mass;
  // springs against the plane walls: the block of the pool a particle holds while it touches one
  // (SpringPool::no_block while it touches none), wall w's spring in slot w, m. One per particle
  // where the scene has walls.
  HotVector<std::uint32_t> wall_block;
  SpringPool wall_springs;
  // size class (feed order; explicit particles get the class count); screen scenes only
  // (Columns::screen_times): time of the first crossing of x = 0 (NaN before), deck-frame x where
  // the centre last went below z = 0 (NaN while above)
  HotVector<std::uint16_t> size_class;
  HotVector<double> entry_time, cross_x;
  // a multi-deck screen (Columns::decks; deck_level_of): the deck a particle is on (0 the top
  // one; it moves down one when its centre passes through the deck it is on; time and x above
  // are then that deck's)
  HotVector<std::uint8_t> deck_level;
  // springs against the deck's wires: the block of the pool a particle holds while it touches the
  // deck (SpringPool::no_block while not), and bit q: slot q of its block holds a contact (its
  // key is not 0). One of each per particle where the deck has slots.
  HotVector<std::uint32_t> deck_block;
  HotVector<std::uint32_t> deck_held;
  SpringPool deck_springs;

  HotVector<PartnerView> view;  // one per particle, see PartnerView

  // Where each particle was in storage when the springs were last exported by index
  // (contact_history.hpp): it follows the particle through removals and the cell sort, so that the
  // import finds its springs without a search. Not sent to other ranks nor checkpointed.
  HotVector<std::uint32_t> index_at_export;

  // With several ranks the first `first_owned` entries are ghosts: copies of particles that other
  // ranks own, within one cutoff of this rank's slab (only id, mass, radius, position and view are
  // kept up to date). The particles this rank owns and integrates are [first_owned, size()).
  std::size_t first_owned = 0;

  // permute's work space: a flag per particle (seen), the cycles to walk (an index per particle
  // that moves) and one row held aside
  std::vector<std::uint8_t> permute_seen;
  std::vector<std::uint32_t> permute_walk;
  std::vector<std::byte> permute_row;

  std::size_t size() const { return id.size(); }
  // The scene's plane walls (a spring slot each); set on an empty store.
  std::size_t walls() const { return wall_springs.slots(); }
  void set_walls(std::size_t walls) { wall_springs = SpringPool(walls); }
  // Deck spring slots per particle (those of the deck that needs most); set on an empty store.
  std::size_t deck_slots() const { return deck_springs.slots(); }
  void set_deck_slots(std::size_t slots) { deck_springs = SpringPool(slots); }
  // The columns a scene may do without, each held only where the scene uses it (set on an empty
  // store). Without one a particle packs what it would hold (NaN for both screen times: not on a
  // deck; 0 for the others: a free sphere of the first material on the top deck), so that the
  // bytes of a particle (and a checkpoint's rows) are the same in every scene.
  struct Columns {
    bool screen_times = false;  // entry_time, cross_x: a screen scene
    bool clumps = false;        // body, contact_mass: a scene with clumps
    bool materials = false;     // material: a scene of several materials
    bool decks = false;         // deck_level: a screen of several decks
  };
  const Columns& columns() const { return columns_; }
  void set_columns(const Columns& held) { columns_ = held; }
  // The same walls, deck slots and columns as other (on an empty store).
  void set_layout_of(const ParticleStore& other) {
    set_walls(other.walls());
    set_deck_slots(other.deck_slots());
    set_columns(other.columns());
  }
  // Particle i's body (0: a free sphere), material and deck, whether the store holds them or not.
  std::int32_t body_of(std::size_t i) const { return columns_.clumps ? body[i] : 0; }
  std::uint16_t material_of(std::size_t i) const { return columns_.materials ? material[i] : 0; }
  std::uint8_t deck_level_of(std::size_t i) const { return columns_.decks ? deck_level[i] : 0; }
  // The mass particle i's contacts see: a clump member's is its clump's, a free sphere's its own.
  double mass_in_contacts(std::size_t i) const {
    return columns_.clumps && contact_mass[i] > 0.0 ? contact_mass[i] : mass[i];
  }
  // Copies position, radius, inverse inertia and the mass its contacts see of particle i into
  // view[i] (the integrator writes the position there after each drift).
  void refresh_view_geometry(std::size_t i) {
    PartnerView& v = view[i];
    v.x = x[i], v.y = y[i], v.z = z[i], v.radius = radius[i], v.inv_inertia = inv_inertia[i];
    v.contact_mass = mass_in_contacts(i);
  }
  // The velocities predicted at the end of the step (what the dashpot and the friction spring
  // see) live in the view only: the integrator writes them there, the contacts read them there.
  void set_predicted_velocity(std::size_t i, double vx_, double vy_, double vz_, double wx_,
                              double wy_, double wz_) {
    PartnerView& v = view[i];
    v.vx = vx_, v.vy = vy_, v.vz = vz_, v.wx = wx_, v.wy = wy_, v.wz = wz_;
  }
  // Makes room for n particles, with an eighth more when an array has to grow (capacity.hpp).
  void reserve(std::size_t n);
  void resize(std::size_t n);
  // Reorders every array so that new position k holds what was at old position order[k].
  void permute(const std::vector<std::uint32_t>& order);
  // Keeps the particles whose keep flag is set, in order (the wall and deck springs of the others
  // go back to their pools).
  void compact(const std::vector<std::uint8_t>& keep);
  // Appends every value of particle i to bytes (migration to another rank), its wall springs
  // (3 per wall) and its deck springs as full blocks (zeros where it holds none).
  void pack(std::size_t i, std::vector<std::byte>& bytes) const;
  // Bytes pack writes per particle.
  std::size_t packed_size() const;
  // Bytes every per-particle array holds allocated (capacity.hpp).
  std::size_t allocated_bytes() const;
  // Appends a particle written by pack; returns where the next one starts.
  const std::byte* unpack(const std::byte* bytes);
  // Removes the ghosts.
  void drop_ghosts();
  // Makes room for `count` ghosts in front of the owned particles (first_owned = count).
  void insert_ghosts(std::size_t count);

 private:
  Columns columns_;
};

}  // namespace screendem
