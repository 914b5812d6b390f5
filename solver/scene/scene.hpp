#pragma once
// A validated scene: everything the solver needs to start, in SI units. io/ builds it from TOML.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "solver/bodies/clump_shape.hpp"
#include "solver/contact/cohesion.hpp"
#include "solver/contact/contact_law.hpp"
#include "solver/contact/pair_laws.hpp"
#include "solver/geometry/plane_wall.hpp"
#include "solver/geometry/screen_deck.hpp"
#include "solver/scene/size_distribution.hpp"

namespace screendem {

struct Material {
  std::string name;
  double density = 0.0;         // kg/m^3
  double youngs_modulus = 0.0;  // E, Pa (the Hertz-Mindlin law's; 0: not given)
  double poisson_ratio = std::numeric_limits<double>::quiet_NaN();  // nu (NaN: not given)
};

struct ParticleSpec {
  Eigen::Vector3d position{0, 0, 0}, velocity{0, 0, 0}, angular_velocity{0, 0, 0};
  double radius = 0.0;
  int material = 0;
  bool fixed_rotation = false;
  // a clump: the index into Scene::shapes (-1: a sphere of `radius`), scaled to the volume-
  // equivalent `diameter` (0: as given), turned by `orientation` (unit quaternion w, x, y, z)
  int shape = -1;
  double diameter = 0.0;
  Eigen::Vector4d orientation{1, 0, 0, 0};
};

// A jittered simple-cubic block of equal spheres with random velocities (E1, the bed benchmark).
struct LatticeSpec {
  Eigen::Vector3d origin{0, 0, 0};  // centre of the first sphere
  std::array<int, 3> counts{1, 1, 1};
  double spacing = 0.0;
  double radius = 0.0;
  int material = 0;
  double jitter = 0.0;  // each coordinate moved by uniform(-jitter, jitter), m
  Eigen::Vector3d velocity{0, 0, 0};
  double random_speed = 0.0;  // each velocity component plus uniform(-random_speed, random_speed)
};

// [feed]: a constant mass flow of spheres in discrete size classes (PHYSICS.md §3), or in the
// size bins of a distribution (scene/size_distribution.hpp), each a class.
struct SizeClass {
  double diameter = 0.0;       // m (a clump's volume-equivalent diameter; a bin's bin_diameter)
  double mass_fraction = 0.0;  // of the feed's mass flow
  int shape = -1;              // index into Scene::shapes; -1: spheres
  // the diameters its spheres have: a bin's edges, or both the class's one diameter
  double smallest = 0.0, largest = 0.0;
  bool is_bin() const { return smallest < largest; }
};

struct FeedSpec {
  double mass_flow_rate = 0.0;              // kg/s, the whole width
  double inlet_length = 0.0;                // m, from the upstream end
  double drop_height = 0.0;                 // m, of the centres above the deck
  Eigen::Vector3d inlet_velocity{0, 0, 0};  // deck frame, relative to the deck, m/s
  double random_velocity = 0.0;             // each component plus uniform(-this, this), m/s
  int material = 0;
  std::vector<SizeClass> classes;
  std::optional<SizeDistribution> distribution;  // given: classes are its size bins
};

// [analysis]: the screening results of PHYSICS.md §4.
struct AnalysisSpec {
  int bins = 0;        // along the mesh; 0 = one per pitch
  int size_bins = 0;   // a feed distribution's size bins; 0: a sieve table's intervals, or 10
  int interval = 100;  // steps between samples of hold-up and velocities
  std::optional<double> steady_from;  // empty: "auto"
  double block_duration = 1.0;        // s, for steady-state detection and the spread
  bool fit = false;                   // fit the process models at the end (screendem fit)
};

// [parallel]: the slabs along x and their balance (DESIGN.md §3).
struct ParallelSpec {
  bool metis = true;                       // partitioner "metis", else "prefix" (exact 1-D split)
  std::int64_t rebalance_interval = 2000;  // steps, at least, between re-partitions
  double imbalance_tolerance = 1.1;        // re-partition above this max/mean cost per rank
};

struct Scene {
  std::string name;  // the config file's stem
  // [simulation]
  double end_time = 0.0;
  std::optional<double> time_step;  // empty: auto
  double time_step_fraction = 1.0 / 50.0;
  Eigen::Vector3d gravity{0, 0, -9.81};
  std::uint64_t seed = 1;
  std::optional<double> skin;   // empty: half the smallest radius
  bool canonical_order = true;  // false: each pair once, sums in storage order (rank-dependent)
  // [[materials]], [contact], [contact.wall], [contact.cohesion], [[interactions]]
  std::vector<Material> materials;
  ContactLaw particle_law, wall_law;
  // particles of several materials whose pairs meet by different laws ([[interactions]] of two
  // particle materials); empty (several() false): every particle pair meets by particle_law
  PairLaws pair_laws;
  CohesionLaw cohesion;   // between particles
  int wall_material = 0;  // contact.wall.material: the surfaces' unless they name their own
  // Each surface's law against the particles of each material m: the [[interactions]] entry of m
  // with the surface's material, else [contact.wall] (with Hertz-Mindlin the pair's E* and G*);
  // io/scene_config.cpp resolves them for the particles' materials (empty: wall_law for all).
  std::vector<ContactLaw> wall_law_by_material;    // [contact.wall] against material m
  std::vector<std::vector<ContactLaw>> wall_laws;  // [[walls]] entry w, material m
  std::vector<std::vector<ContactLaw>> deck_laws;  // deck k (top first), material m: its mesh
                                                   // or panels, plate and walls
  const ContactLaw& wall_law_for(int m) const {
    return static_cast<std::size_t>(m) < wall_law_by_material.size() ? wall_law_by_material[m]
                                                                     : wall_law;
  }
  const ContactLaw& law_of_wall(std::size_t k, int m) const {
    return k < wall_laws.size() && static_cast<std::size_t>(m) < wall_laws[k].size()
               ? wall_laws[k][m]
               : wall_law_for(m);
  }
  const ContactLaw& law_of_deck(std::size_t k, int m) const {
    return k < deck_laws.size() && static_cast<std::size_t>(m) < deck_laws[k].size()
               ? deck_laws[k][m]
               : wall_law_for(m);
  }
  // [domain]
  Eigen::Vector3d domain_lower{0, 0, 0}, domain_upper{0, 0, 0};
  std::array<bool, 3> periodic{false, false, false};
  // [[shapes]]: clump templates, moved as rigid bodies (bodies/free_rotation.hpp)
  std::vector<ClumpTemplate> shapes;
  // [[particles]], [[lattices]], [[walls]]
  std::vector<ParticleSpec> particles;
  std::vector<LatticeSpec> lattices;
  std::vector<PlaneWall> walls;
  // [screen], [feed], [analysis]
  std::optional<ScreenSpec> screen;
  // [[decks]]: a multi-deck screen's decks below the top one (screen), top to bottom; each has the
  // machine's width, feed plate and stroke and its own mesh, panels, inclination and spacing
  std::vector<ScreenSpec> lower_decks;
  static constexpr std::size_t most_lower_decks = 3;  // 2 to 4 decks in all
  // a screen's decks, top to bottom: deck(0) is screen, deck(k) lower_decks[k - 1]
  std::size_t decks() const { return screen ? 1 + lower_decks.size() : 0; }
  const ScreenSpec& deck(std::size_t k) const { return k == 0 ? *screen : lower_decks[k - 1]; }
  std::optional<FeedSpec> feed;
  AnalysisSpec analysis;
  ParallelSpec parallel;
  // [output]
  bool final_state = true;
  double trace_interval = 0.0;       // s of simulated time; 0 = no trace
  double snapshot_interval = 0.0;    // s; 0 = no particles.h5
  int compression = 4;               // deflate level of the snapshots, 0..9
  double checkpoint_interval = 0.0;  // s; 0 = a checkpoint at the end (and on exit 3) only
};

}  // namespace screendem
