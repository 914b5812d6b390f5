#include "app/scene_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace screendem {

SceneEstimate estimate_scene(const Scene& scene, const TimeStepReport& plan) {
  SceneEstimate e;
  e.particles_at_start = particle_count(scene);
  // a screen: the throw theory, and the feed's particle rate and expected hold-up
  if (scene.screen) {
    const ScreenSpec& screen = *scene.screen;
    e.theory = throw_theory(screen, scene.gravity.norm());
    const Eigen::Vector3d gravity = screen.deck_gravity(scene.gravity);
    if (screen.rocking.moves()) {
      const DeckPath path = screen.path();
      const PanelFrame& first = path.panels.front();
      constexpr int points = 10;
      const double from = -screen.feed_length, to = first.length;
      for (int k = 0; k <= points; ++k) {
        const double x = from + (to - from) * k / points;
        e.along_deck.push_back(
            {x, point_mass_transport(screen.motion, screen.rocking, x, 0.0, gravity)});
      }
      e.point_mass = point_mass_transport(
          screen.motion, screen.rocking, 0.5 * std::min(first.length, screen.length), 0.0, gravity);
    } else if (screen.motion.moves()) {
      e.point_mass = point_mass_transport(screen.motion, gravity);
    }
    if (screen.motion.moves() && screen.panels.size() > 1)
      for (const PanelFrame& f : screen.path().panels) {
        HarmonicMotion seen = screen.motion;
        for (Harmonic& h : seen.harmonics) h.direction = f.from_frame(h.direction);
        e.panels.push_back(
            point_mass_transport(seen, f.from_frame(screen.deck_gravity(scene.gravity))));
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
