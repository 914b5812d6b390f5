#pragma once
// The state of a run on one rank and the time step of DESIGN.md §2, instantiated per kernel
// variant.

#include <array>
#include <chrono>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "analysis/fixed_point.hpp"
#include "analysis/mass_balance.hpp"
#include "analysis/screening_record.hpp"
#include "partitioning/decomposition.hpp"
#include "solver/bodies/free_rotation.hpp"
#include "solver/checkpoint_state.hpp"
#include "solver/contact/cohesion_contacts.hpp"
#include "solver/contact/contact_history.hpp"
#include "solver/contact/contact_law.hpp"
#include "solver/contact/deck_contact.hpp"
#include "solver/contact/pair_contact.hpp"
#include "solver/contact/wall_contact.hpp"
#include "solver/geometry/deck_stack.hpp"
#include "solver/geometry/plane_wall.hpp"
#include "solver/integrator.hpp"
#include "solver/memory_use.hpp"
#include "solver/particles/neighbour_list.hpp"
#include "solver/particles/particle_store.hpp"
#include "solver/phase_times.hpp"
#include "solver/scene/feeder.hpp"
#include "solver/scene/kernel_variant.hpp"
#include "solver/scene/scene.hpp"
#include "solver/scene_facts.hpp"
#include "solver/time_step_plan.hpp"

namespace screendem {

// Raised inside a step when the state has gone bad; the run writes an emergency state and exits 3.
struct NumericalFailure : std::runtime_error {
  NumericalFailure(const std::string& what, GlobalId particle, std::int64_t at_step)
      : std::runtime_error(what), particle_id(particle), step(at_step) {}
  GlobalId particle_id;
  std::int64_t step;
};

// Particles that overlap at the start by more than half the smaller radius (inside or behind a
// wall, two at one point, lattices that overlap or are cut by a wall, a sphere on a wire): bad
// input, found by the forces at t = 0. entry: where the particle comes from in the config
// ("particles.3", "lattices.0"), to name its line.
struct InitialOverlap : std::invalid_argument {
  InitialOverlap(const std::string& what, std::string config_entry)
      : std::invalid_argument(what), entry(std::move(config_entry)) {}
  std::string entry;
};

// The config entry ("particles.k" or "lattices.k") particle id comes from, and how to say it.
std::pair<std::string, std::string> entry_of_particle(const Scene& scene, GlobalId id);

// A rigid multi-sphere particle: its members are spheres in the store (body = index + 1) whose
// positions and velocities follow the body; their contact forces add up on it.
struct ClumpBody {
  Eigen::Vector3d position{0, 0, 0}, velocity{0, 0, 0};  // centre of mass
  double mass = 0.0;
  RigidRotation rotation;  // principal frame
  bool fixed_rotation = false;
  std::vector<GlobalId> members;         // ascending: the order of the sums
  std::vector<Eigen::Vector3d> offsets;  // each member's centre in the principal frame
  Eigen::Vector3d force{0, 0, 0}, torque{0, 0, 0}, edge_force{0, 0, 0}, edge_torque{0, 0, 0};
};

// What a particle starts with: a free sphere, or a clump's member (body != 0, contact_mass the
// whole clump's, inv_inertia = 0 as its body moves it).
struct NewParticle {
  GlobalId id = 0;
  Eigen::Vector3d position{0, 0, 0}, velocity{0, 0, 0}, angular_velocity{0, 0, 0};
  double radius = 0.0, mass = 0.0, contact_mass = 0.0, inv_inertia = 0.0;
  int material = 0, size_class = 0;
  double entry_time = std::numeric_limits<double>::quiet_NaN();  // NaN: not yet on the deck
  std::int32_t body = 0;
};

class Simulation {
 public:
  // Builds the particles, walls and time step; throws std::invalid_argument on a bad scene. With a
  // checkpoint, continues from it instead (on any rank count).
  // comm: the ranks this run is spread over (one slab each), by default every rank of the process
  // (a single rank without MPI when there is one).
  explicit Simulation(const Scene& scene, const CheckpointState* restart = nullptr,
                      Communicator comm = Communicator::of_this_process());

  // Collective: the whole state, complete on rank 0.
  CheckpointState checkpoint() const;

  // Advances by the given number of steps.
  void advance(std::int64_t steps);

  double time() const { return static_cast<double>(step_) * dt_; }
  std::int64_t step() const { return step_; }
  double time_step() const { return dt_; }
  const KernelVariant& variant() const { return variant_; }
  const PhaseTimes& phase_times() const { return times_; }
  std::int64_t rebuilds() const { return rebuilds_; }
  std::int64_t particle_steps() const { return particle_steps_; }
  const MassBalance& balance() const { return balance_; }
  // Screen scenes: the record of events and samples, and the balance samples (else empty).
  const ScreeningRecord* record() const { return record_ ? &*record_ : nullptr; }
  const std::vector<BalanceSample>& balance_samples() const { return balance_samples_; }
  const Scene& scene() const { return scene_; }

  // With several ranks (collective calls: every rank must make them, in the same order):
  int rank() const { return comm_.rank(); }
  int ranks() const { return decomposition_ ? decomposition_->ranks() : 1; }
  // Every rank's owned particles, on rank 0 (a copy of the store with one rank; empty elsewhere).
  ParticleStore gather_particles() const;
  // The balance, its samples and the screening record summed over the ranks, on rank 0.
  MassBalance global_balance() const;
  std::vector<BalanceSample> global_balance_samples() const;
  // Every deck's record, top to bottom (one for a one-deck screen; empty without a screen).
  std::vector<ScreeningRecord> global_records() const;
  int decks() const { return 1 + static_cast<int>(lower_decks_.size()); }
  std::int64_t global_particle_steps() const;
  // Those of this process's steps (without a checkpoint's before them): what its loop time ran.
  std::int64_t global_particle_steps_since_start() const;
  // min, mean and max over the ranks of the time-loop seconds outside the exchanges
  std::array<double, 3> loop_seconds_per_rank() const;
  std::int64_t repartitions() const { return repartitions_; }
  // Clumps sent to another rank (their centre crossed a slab face) in this run, over all ranks.
  std::int64_t global_clump_migrations() const;
  // Rank 0's flag on every rank.
  bool broadcast_flag(bool flag) const;
  // Collective: whether the flag is set on any rank.
  bool any_rank(bool flag) const;
  // Per particle in storage order, its clump's orientation (w, x, y, z; empty without clumps).
  std::vector<Eigen::Vector4d> member_orientations() const;
  // Per particle in storage order, its clump's number: 1 + the id of its first member (0: a free
  // sphere; empty without clumps).
  std::vector<std::uint64_t> member_clumps() const;
  // Owned particles of this rank (the store also holds ghosts).
  std::size_t owned() const { return particles_.size() - particles_.first_owned; }
  // Particles the feed owes (due but not yet let in by a crowded inlet).
  std::int64_t feed_backlog() const { return feeder_ ? feeder_->backlog(time()) : 0; }

  const ParticleStore& particles() const { return particles_; }
  const NeighbourList& neighbours() const { return list_; }
  // this rank's arrays by name, in bytes allocated (solver/memory_use.cpp)
  std::vector<ArrayBytes> memory_use() const;

 private:
  void create_particles(const Scene& scene);
  // Appends a particle to the store; returns its index.
  std::size_t append_particle(const NewParticle& n);
  NewParticle free_sphere(GlobalId id, const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                          double radius, double mass) const;
  // Whether this rank owns what is at this x (always with one rank).
  bool owns(double x) const;
  // A clump with its body set (not its members): takes the ids of its members and, if this rank
  // owns its centre, appends them and the body (returns whether it did).
  bool add_clump(ClumpBody b, const ClumpTemplate& shape, int material, int size_class,
                 double entry_time);
  // The particles, springs, counters and statistics of a checkpoint (this rank's slab).
  void restore(const CheckpointState& state);
  // The screen's deck constants, its vibrating walls (back wall, side walls) and its feed.
  void set_up_screen(double skin, double max_radius);
  // Several ranks: the slabs, from the initial particles' cost (refuses scenes it cannot split).
  void set_up_decomposition(double cutoff);
  // Cost of each thin cell along x (particles and their list entries), summed over the ranks.
  std::vector<std::int64_t> cell_costs() const;
  // Edge weights of the cell chain for METIS: the cost within a cutoff of each face.
  std::vector<std::int64_t> halo_traffic(const std::vector<std::int64_t>& cost) const;
  // The slabs of these cell costs for that many ranks: METIS (parallel.metis) or the prefix split.
  CellSplit partition(const std::vector<std::int64_t>& cost, int ranks) const;
  // Re-partitions when the cells' cost is out of balance (at rebuilds, at most every interval).
  void rebalance();
  // Clumps: the first half-step of the bodies (kick, drift, predicted velocities), then their
  // members placed; the members' forces summed on the bodies; the second half-kick.
  void bodies_first_half(double gx, double gy, double gz);
  void bodies_collect_forces();
  void bodies_second_half(double gx, double gy, double gz);
  // A clump the feeder placed: its body and members (ids in member order).
  void append_clump(const FeedPlacement& f, const ClumpTemplate& shape, double t, double shift_x);
  // Particles on the deck, a clump counted once.
  std::int64_t on_deck_count() const;
  // Sets a body's members from its position and orientation and the given velocities (predicted:
  // positions and the velocities the dashpot sees; else the velocities only).
  void place_members(const ClumpBody& body, const Eigen::Vector3d& velocity,
                     const Eigen::Vector3d& angular_velocity, bool predicted);
  // Raises on every rank a numerical failure that one rank found in this step.
  void raise_failures();
  // Re-sorts and rebuilds the list, carrying the springs over; with keep, first removes the
  // particles whose flag is 0, each recorded as an event.
  void rebuild_neighbours(const std::vector<std::uint8_t>* keep = nullptr);
  // The removal events of the particles whose keep flag is 0 (keep[k]: particle first + k), in id
  // order, into the balance and the records.
  void record_removals(const std::vector<std::uint8_t>& keep, std::size_t first);
  // A step where particles only left (keep: over the owned ones), in a scene without a periodic
  // axis: they leave the store, the list and the neighbours' ghosts without a rebuild, and the
  // ghosts are refreshed (no clumps: removes_in_place).
  void remove_in_place(const std::vector<std::uint8_t>& keep);
  bool removes_in_place() const {
    const CellBox& box = search_.box();
    return !clumps_ && !box.periodic[0] && !box.periodic[1] && !box.periodic[2];
  }
  // Where particle i goes when it leaves: underflow, overflow or escaped.
  RemovalEvent removal_of(std::uint32_t i) const;
  // Inserts what the feed has due now (screen scenes).
  void feed_particles();
  // Adds a balance sample and a statistics sample.
  void sample_screen();
  // The deck each particle is on (solver/deck_levels.cpp). A multi-deck screen: the decks below
  // the top one. A banana or multi-deck screen: after the drift, each particle's crossings of the
  // deck it is on and its passes through it (recorded on both decks), true when one is off its
  // deck; each deck's statistics sample along its panels. Every screen: how particle i leaves
  // (and, off a banana deck or several, whether it does where the removal box cannot see it).
  void set_up_lower_decks(double max_radius, const ScreenLayout& top_layout);
  bool track_deck_levels(double t, const DeckPose& pose);
  void set_up_deck_columns();  // deck_columns_, once the decks are set up
  bool leaves_its_deck(std::size_t i, const DeckPose& pose) const;
  void classify_on_its_deck(std::size_t i, const DeckPose& pose, RemovalEvent& e) const;
  // where the deck is at t (its stroke and rocking)
  DeckPose deck_pose(double t) const { return DeckPose::at(deck_motion_, deck_rocking_, t); }
  // the decks' frame differs from the particles' by more than a shift: a banana deck, several
  // decks, or a rocking (the sinks and samples go through each particle's deck and panel)
  bool decks_framed() const {
    return !deck_path_.flat() || !lower_decks_.empty() || deck_rocking_.moves();
  }
  void sample_decks(double t);
  ScreeningRecord& record_of_deck(int k) { return k == 0 ? *record_ : lower_decks_[k - 1].record; }
  const ScreeningRecord& record_of_deck(int k) const {
    return k == 0 ? *record_ : lower_decks_[k - 1].record;
  }
  const DeckConstants& contacts_of_deck(int k) const {
    return k == 0 ? deck_ : lower_decks_[k - 1].contacts;
  }
  const DeckPath& path_of_deck(int k) const {
    return k == 0 ? deck_path_ : lower_decks_[k - 1].path;
  }
  double sink_depth_of_deck(int k) const {
    return k == 0 ? sink_depth_ : lower_decks_[k - 1].sink_depth;
  }
  // The time step's verbs, in the order advance_variant runs them.
  struct RemovalBox {  // particles outside it leave (the sinks move with the deck)
    double lower[3], upper[3];
  };
  template <class V>
  void advance_variant(std::int64_t steps);
  RemovalBox removal_box() const;
  // Kick and drift (bodies too), the step counted, the sinks moved with the deck, and the drift
  // checked: whether some particle moved far enough for a rebuild or left the box.
  template <class V>
  DriftCheck integrate_first_half(RemovalBox& removal);
  // Agreed on every rank: the particles outside removed, the list rebuilt, or the ghosts
  // refreshed.
  void update_neighbours(DriftCheck drift, const RemovalBox& removal);
  // Pair, wall, deck contacts (and the bodies' sums) of the current state; with then_kick, each
  // block of particles takes its second half-kick as soon as its forces are final (kick_block).
  template <class V>
  void compute_forces(const PairConstants& pair, bool then_kick);
  // The second half-kick of particles first .. last-1, their forces final; returns its seconds.
  double kick_block(std::uint32_t first, std::uint32_t last);
  // The bodies' second half (the spheres took theirs block by block in compute_forces).
  void integrate_second_half();
  // The feed's insertions due now and the screen's samples.
  void feed_and_sample();
  // Adds the wall and deck contacts to the pair sums of particles first .. last-1, stores them
  // and checks them.
  template <class V>
  void finish_block(std::uint32_t first, std::uint32_t last,
                    const std::vector<WallState>& wall_state, const DeckPose& deck,
                    ContactSum* sums);
  // Throws the numerical failure of particle i if its sums have one.
  void raise_if_bad(std::uint32_t i, const ContactSum& sum) const;
  // Whether one of particle i's pair overlaps is above half the smaller radius.
  bool pair_overlap_runs_away(std::uint32_t i, const PairConstants& pair) const;
  // After a drift that moved some particle far (the rebuild test): a particle that moved more
  // than its radius in this step can have passed through a wall, a wire or another particle
  // unseen; it stops the run (NumericalFailure, pending under MPI).
  void stop_if_too_fast();
  // At the start: what particle id overlaps most deeply, and by how much ("particle 1
  // ([[particles]] entry 1) by 4 mm, 100 % of the smaller radius", a wall, or else the deck), if
  // this rank owns it.
  std::optional<std::string> deepest_overlap(const Scene& scene, GlobalId id) const;
  // which list entries hold the springs (the canonical order keeps them on both sides)
  SpringHolders spring_holders() const {
    return variant_.canonical ? SpringHolders::every_entry : SpringHolders::later_partner;
  }
  // what the list carries across rebuilds (contact_history.hpp): springs, liquid bridges
  bool keeps_history() const { return list_.kept.any(); }
  // The list of the owned particles (the ghosts present) with its history.
  void build_list();

  Scene scene_;
  Communicator comm_;  // every collective of the run goes through it
  KernelVariant variant_;
  double dt_ = 0.0;
  std::int64_t step_ = 0;
  ParticleStore particles_;
  NeighbourList list_;
  // by ids, or by export index on one rank when every entry holds its spring (rebuild_neighbours)
  std::variant<ContactHistory, ContactHistoryByIndex> history_;
  NeighbourSearch search_;
  std::vector<PlaneWall> walls_;
  double particle_damping_ = 0.0;    // gamma_n per sqrt(m*) between particles (pair_force.hpp)
  std::vector<double> law_damping_;  // ... by law of scene_.pair_laws, where there are several
  PhaseTimes times_;
  std::int64_t rebuilds_ = 0, particle_steps_ = 0;
  std::int64_t restored_particle_steps_ = 0;  // particle_steps_ as a checkpoint left it
  std::vector<std::uint8_t> keep_all_;        // remove_in_place's flags, ghosts included
  std::vector<std::uint32_t> new_index_;      // remove_from_list's scratch
  MassBalance balance_;
  Eigen::Vector3d gravity_{0, 0, 0};  // in the frame the particles move in
  // screen scenes
  DeckConstants deck_;
  HarmonicMotion deck_motion_;  // the stroke every surface of the deck moves with
  Rocking deck_rocking_;        // and its rocking (none unless it moves)
  double rocking_reach_ = 0.0;  // how far the rocking moves a point of any deck, at most
  DeckPath deck_path_;          // its panels (one for a flat deck)
  double sink_depth_ = 0.0;     // a centre this far below the deck (z < -sink_depth) has passed
  std::optional<Feeder> feeder_;
  std::optional<ScreeningRecord> record_;
  struct LowerDeck {
    DeckConstants contacts;
    DeckPath path;      // in the top deck's frame
    double sink_depth;  // a centre this far below it has passed
    ScreeningRecord record;
  };
  std::vector<LowerDeck> lower_decks_;
  DeckStackColumns deck_columns_;  // every deck's facts for track_deck_levels
  // a particle of deck j whose centre is below this height in the deck frame at rest touches no
  // deck above it (the lowest point of deck j - 1, its feed plate's too, less two reaches);
  // [0] unused
  std::array<double, 1 + Scene::most_lower_decks> touches_no_deck_above_below_z_{};
  std::vector<RemovalEvent> passes_;  // one step's passes to a lower deck
  std::vector<double> deck_sample_x_, deck_sample_v_, deck_sample_mass_;
  std::vector<std::uint16_t> deck_sample_class_;
  std::vector<BalanceSample> balance_samples_;
  std::vector<std::array<double, 4>> near_inlet_;
  std::vector<FeedPlacement> placed_;
  std::vector<RemovalEvent> removed_;
  GlobalId next_id_ = 0;
  // several ranks
  std::optional<Decomposition> decomposition_;
  double cell_width_ = 0.0, first_cell_x_ = 0.0;
  int min_cells_ = 1;
  CellSplit split_;
  std::int64_t last_rebalance_ = 0, repartitions_ = 0;
  std::optional<NumericalFailure> pending_failure_;
  // clumps
  std::vector<ClumpBody> bodies_;
  bool clumps_ = false;       // the scene has clumps (explicit or fed)
  double clump_reach_ = 0.0;  // the largest distance of a member's centre from its clump's
  std::int64_t clump_migrations_ = 0;
  std::vector<std::uint32_t> index_of_id_;  // storage index of each id (bodies' members)
  std::vector<double> rank_x_;              // per particle: the x that decides its rank
  void index_members();
  // After the store was sorted or changed: gone clumps dropped, the others in the order of their
  // first member id, each member's body index set.
  void attach_members();
  // Several ranks: each clump goes to the rank that holds its centre of mass (collective).
  void migrate_bodies();
  // The bodies as bytes (checkpoints and migration) and back; unpack throws
  // std::invalid_argument on damaged bytes.
  static void pack_body(const ClumpBody& b, std::vector<std::byte>& bytes);
  static std::vector<ClumpBody> unpack_bodies(const std::vector<std::byte>& bytes);
  // Wraps the clumps' centres into periodic boxes, their members with them.
  void wrap_bodies();
  std::vector<std::uint8_t> keep_;
  std::vector<WallState> wall_state_;
  // each surface's law against the particles: per plane wall (walls_), per deck (its mesh or
  // panels and plate; the deck's own walls take the top deck's)
  std::vector<WallConstants> wall_constants_, deck_constants_;
  void set_up_surface_laws();
  PairBlockScratch pair_scratch_;
  CohesionConstants cohesion_;  // between particles (none: no cohesion pass)
  CohesionScratch cohesion_scratch_;
  // particles whose touching pairs are computed in one loop; a pair inside a block is computed once
  // (bench_contact_kernel: 1024 faster than 256 and 4096; with cells in z-fastest order about 80 %
  // of the bed's touching entries pair inside a block of 1024)
  static constexpr std::uint32_t pair_block = 1024;
  std::vector<ContactSum> block_sums_ = std::vector<ContactSum>(pair_block);
  // The contact-edge corrections of the step's forces (contact/contact_edges.hpp), which act in the
  // second half-kick only. A block takes that kick as soon as its forces are final, so one block's
  // are enough, unless something reads them later: one per particle (ghosts too) when the pairs are
  // scattered once (into both particles) or the scene has clumps (their bodies sum their
  // members'). Not part of the state between steps.
  HotVector<double> edge_x_, edge_y_, edge_z_;
  bool edges_per_particle_ = false;
  // Where particle first's correction is.
  std::size_t edge_row(std::uint32_t first) const { return edges_per_particle_ ? first : 0; }
  // Sizes the corrections for this step's particles.
  void size_edges();
  std::vector<double> wall_overlap_ = std::vector<double>(pair_block);
  std::vector<std::uint8_t> wall_touched_ = std::vector<std::uint8_t>(pair_block);
  // a block's panel and height over each framed deck (locate_over_deck), pair_block per deck
  static constexpr std::size_t most_decks = 1 + Scene::most_lower_decks;
  std::vector<std::int32_t> over_panel_ = std::vector<std::int32_t>(most_decks * pair_block);
  std::vector<double> over_height_ = std::vector<double>(most_decks * pair_block);
  // a multi-deck block's particles on a lower deck, and the deck slots each particle used this
  // step (finish_block)
  std::vector<std::uint32_t> on_lower_deck_ = std::vector<std::uint32_t>(pair_block);
  std::vector<std::uint32_t> deck_slots_used_ = std::vector<std::uint32_t>(pair_block);
};

}  // namespace screendem
