#pragma once
// What a scene will cost before it runs: particles (at the start and, for a screen, the expected
// hold-up), steps, particle-steps and memory. `check` prints it; `study --dry-run` tabulates it.

#include <cstddef>
#include <cstdint>
#include <optional>

#include "solver/geometry/throw_theory.hpp"
#include "solver/simulation.hpp"

namespace screendem {

struct SceneEstimate {
  std::size_t particles_at_start = 0;
  // a screen: the closed-form throw theory of PHYSICS.md §3 (at rest or a linear stroke), and the
  // point-mass model integrated for any stroke that moves
  std::optional<ThrowTheory> theory;
  std::optional<PointMassTransport> point_mass;
  // a banana deck: the point-mass model on each panel (the stroke and gravity in its frame; a
  // rocking deck's at the panel's middle)
  std::vector<PointMassTransport> panels;
  // a rocking deck: the point-mass model at points x (path length) along the deck, from the feed
  // plate's back wall to the discharge, since the stroke varies along it; point_mass is the one
  // at the first panel's middle
  struct AlongDeck {
    double x = 0.0;
    PointMassTransport model;
  };
  std::vector<AlongDeck> along_deck;
  double feed_per_second = 0.0;  // particles fed per second
  double expected_holdup = 0.0;  // particles on the deck at steady state
  double particles = 0.0;        // at the start plus the expected hold-up
  double steps = 0.0;            // to the end time
  double particle_steps = 0.0;   // steps × particles: an upper bound while the deck fills
  double memory_bytes = 0.0;
};

SceneEstimate estimate_scene(const Scene& scene, const TimeStepReport& plan);

// The steps a run of this duration takes: a duration that is a whole number of steps up to
// round-off gives exactly that number, anything else the next whole number (`run` and `check`).
std::int64_t steps_for(double duration, double dt);

}  // namespace screendem
