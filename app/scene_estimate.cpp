#include "app/scene_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace screendem {

namespace {

// The stroke as a banana deck's panel f sees it: each harmonic's direction in its frame.
HarmonicMotion stroke_in_frame(const HarmonicMotion& stroke, const PanelFrame& f) {
  HarmonicMotion seen = stroke;
  for (Harmonic& h : seen.harmonics) h.direction = f.from_frame(h.direction);
  return seen;
}

}  // namespace

SceneEstimate estimate_scene(const Scene& scene, const TimeStepReport& plan) {
  SceneEstimate e;
  e.particles_at_start = particle_count(scene);
  // a screen: the throw theory, and the feed's particle rate and expected hold-up
  if (scene.screen) {
    const ScreenSpec& screen = *scene.screen;
    e.theory = throw_theory(screen, scene.gravity.norm());
    const Eigen::Vector3d gravity = screen.deck_gravity(scene.gravity);
    const DeckPath path = screen.path();
    if (screen.rocking.moves()) {
      // the model at path length s along the deck, in the frame of the panel there (before the
      // deck: the first panel's plane, the feed plate): the stroke, gravity, the pivot and the
      // point turned into it (a turn about y commutes with the rocking's)
      auto at = [&](double along) {
        std::size_t k = 0;
        while (k + 1 < path.panels.size() && along > path.panels[k + 1].path_start) ++k;
        const PanelFrame& f = path.panels[k];
        const double local = along - f.path_start;
        const Eigen::Vector3d point =
            f.from_frame({f.origin_x + local * f.cos_turn, 0.0, f.origin_z + local * f.sin_turn});
        const Eigen::Vector3d pivot =
            f.from_frame({screen.rocking.pivot_x, 0.0, screen.rocking.pivot_z});
        const HarmonicMotion seen = stroke_in_frame(screen.motion, f);
        Rocking turned = screen.rocking;
        turned.pivot_x = pivot.x(), turned.pivot_z = pivot.z();
        return point_mass_transport(seen, turned, point.x(), point.z(), f.from_frame(gravity));
      };
      constexpr int points = 10;
      const double from = -screen.feed_length, to = screen.length;
      for (int k = 0; k <= points; ++k) {
        const double x = from + (to - from) * k / points;
        e.along_deck.push_back({x, at(x)});
      }
      e.point_mass = at(0.5 * path.panels.front().length);
      if (screen.panels.size() > 1)
        for (const PanelFrame& f : path.panels)
          e.panels.push_back(at(f.path_start + 0.5 * f.length));
    } else if (screen.motion.moves()) {
      e.point_mass = point_mass_transport(screen.motion, gravity);
      if (screen.panels.size() > 1)
        for (const PanelFrame& f : path.panels)
          e.panels.push_back(
              point_mass_transport(stroke_in_frame(screen.motion, f), f.from_frame(gravity)));
    }
    if (scene.feed) {
      const double density = scene.materials[scene.feed->material].density;
      for (const auto& k : scene.feed->classes) {
        // a clump's mass is that of its members' union, as the feeder counts it
        const double volume =
            k.is_bin() ? bin_mean_particle_volume(k.smallest, k.largest)
            : k.shape < 0
                ? std::numbers::pi / 6.0 * std::pow(k.diameter, 3)
                : mass_properties(scaled_to(scene.shapes[k.shape], k.diameter).members).volume;
        e.feed_per_second += scene.feed->mass_flow_rate * k.mass_fraction / (density * volume);
      }
      // everything on the deck for the time the throw theory needs to carry it over the deck
      auto usable = [](double v) { return std::isfinite(v) && v > 0.0; };
      const double speed = e.theory && usable(e.theory->transport_velocity)
                               ? e.theory->transport_velocity
                           : e.point_mass && usable(e.point_mass->transport_velocity)
                               ? e.point_mass->transport_velocity
                               : 0.1;
      e.expected_holdup =
          e.feed_per_second * (scene.screen->length + scene.screen->feed_length) / speed;
    }
  }
  e.particles = static_cast<double>(e.particles_at_start) + std::floor(e.expected_holdup);
  // per particle: ~35 doubles of state; per list entry (about 12 partners): index, id, damping,
  // spring (3 doubles); walls: 3 doubles each
  const double bytes_per_particle =
      35 * 8 + 2 + 12 * (4 + 8 + 8 + 24) + 24.0 * static_cast<double>(scene.walls.size());
  e.memory_bytes = bytes_per_particle * e.particles;
  const double steps = scene.end_time / plan.time_step;
  e.steps = steps < 1e15 ? static_cast<double>(steps_for(scene.end_time, plan.time_step)) : steps;
  e.particle_steps = e.steps * e.particles;
  return e;
}

std::int64_t steps_for(double duration, double dt) {
  const double steps = duration / dt;
  const double nearest = std::round(steps);
  return static_cast<std::int64_t>(
      std::fabs(steps - nearest) < 1e-9 * std::max(1.0, steps) ? nearest : std::ceil(steps));
}

}  // namespace screendem
