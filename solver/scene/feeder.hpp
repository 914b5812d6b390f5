#pragma once
// The feed of PHYSICS.md §3: each size class enters at its constant mass rate (the count due by
// time t is floor(rate t / particle mass); a distribution's size bin, whose particles differ, lets
// its next particle in once the mass fed plus its mass is due by t: the diameters follow from
// (seed, bin, particle number) by scene/size_distribution.hpp's rule, so the order they come in
// does not depend on ranks or restarts), at drop_height above the deck over the inlet stretch,
// with the deck's velocity plus the inlet velocity plus a small random part. Centres enter between
// drop_height and drop_height plus the largest diameter, which spreads them over a layer. Positions
// come from a counter-based generator keyed by (seed, attempt number), so they do not depend on
// ranks or on restarts. A particle is placed only with a gap of more than the neighbour skin to
// every other particle, so it can join the neighbour list at the next rebuild; a crowded inlet
// defers it.

#include <Eigen/Geometry>
#include <cstdint>
#include <vector>

#include "solver/bodies/clump_shape.hpp"
#include "solver/geometry/screen_deck.hpp"
#include "solver/scene/scene.hpp"

namespace screendem {

struct FeedPlacement {
  double x, y, z, radius, mass;  // radius: a sphere's, or a clump's reach about its centre
  double vx, vy, vz;
  int size_class;
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // a clump's, uniform random
};

class Feeder {
 public:
  // shapes: the scene's clump templates, for classes of clumps.
  Feeder(const FeedSpec& feed, const ScreenSpec& screen, double density, std::uint64_t seed,
         double skin, const std::vector<ClumpTemplate>& shapes);

  // Whether any particle is due by time t.
  bool due(double t) const;
  // Particles due by time t that a crowded inlet has not yet let in.
  std::int64_t backlog(double t) const;
  // Places what is due by time t (lab = deck frame at rest plus the deck displacement), against the
  // particles whose centres are given (only those high enough to be near the inlet matter);
  // appends the placements to `placed`.
  void place(double t, const Eigen::Vector3d& deck_shift, const Eigen::Vector3d& deck_velocity,
             const std::vector<std::array<double, 4>>& nearby, std::vector<FeedPlacement>& placed);
  // Lowest centre height (deck frame) a placed particle can have, minus the largest reach: the
  // particles below cannot be near a placement.
  double nearby_from_z() const;
  // The middle of the inlet (deck frame at rest): over the feed plate, at the drop height (where
  // a rocking deck's inlet takes its motion from).
  double inlet_middle_x() const { return -screen_.feed_length + 0.5 * feed_.inlet_length; }
  double inlet_middle_z() const { return feed_.drop_height; }

  // A class of clumps: its template scaled to the class's diameter, centred, in principal axes.
  const ClumpTemplate* class_shape(int c) const {
    return classes_[c].shape.members.empty() ? nullptr : &classes_[c].shape;
  }
  // Its principal moments per density (computed once: the voxel integration is not cheap).
  const Eigen::Vector3d& class_moments(int c) const { return classes_[c].moments; }
  std::int64_t inserted(int c) const { return classes_[c].inserted; }
  std::uint64_t attempts() const { return attempts_; }
  // A checkpoint's counters back in place (a bin's mass fed and next particle follow from them).
  void restore(std::uint64_t attempts, const std::vector<std::int64_t>& inserted);
  std::size_t classes() const { return classes_.size(); }

 private:
  struct ClassState {
    // the next particle's (a discrete class's every particle's); radius: a clump's reach about
    // its centre
    double radius = 0.0, mass = 0.0, rate = 0.0;  // rate in kg/s
    std::int64_t inserted = 0;
    ClumpTemplate shape;  // empty for spheres
    Eigen::Vector3d moments{0, 0, 0};
    // a size bin: its edges and the mass fed so far
    bool bin = false;
    double smallest = 0.0, largest = 0.0, fed_mass = 0.0;
  };
  std::int64_t due_count(const ClassState& c, double t) const;
  // A bin's particle number n: its diameter's radius.
  double bin_radius(int c, std::int64_t n) const;
  // A bin's next particle after `inserted`.
  void next_of_bin(int c);
  // The mass a class may have fed by t (with a little slack: a due amount that is whole up to
  // round-off comes out whole).
  static double due_mass(const ClassState& c, double t) { return c.rate * t * (1.0 + 1e-12); }

  FeedSpec feed_;
  ScreenSpec screen_;
  std::uint64_t seed_;
  double skin_;
  double density_;
  double largest_radius_ = 0.0;
  std::vector<ClassState> classes_;
  std::uint64_t attempts_ = 0;  // the generator's counter
};

}  // namespace screendem
