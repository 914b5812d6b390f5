// The time step a scene runs with: from its shortest contact duration ("auto") or as given, and
// refused above the stability limit (PHYSICS.md §1).

#include "solver/time_step_plan.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "solver/contact/contact_law.hpp"
#include "solver/scene_facts.hpp"

namespace screendem {

double impact_speed(const Scene& scene) {
  // the fastest a particle can be: as it starts or is fed, plus a fall through the whole box, plus
  // the deck's or a wall's peak speed; two such particles meet at twice that
  double start = 0.0, surface = 0.0;
  for (const auto& p : scene.particles) start = std::max(start, p.velocity.norm());
  for (const auto& l : scene.lattices)
    start = std::max(start, l.velocity.norm() + std::sqrt(3.0) * l.random_speed);
  if (scene.feed)
    start = std::max(
        start, scene.feed->inlet_velocity.norm() + std::sqrt(3.0) * scene.feed->random_velocity);
  if (scene.screen)
    surface = scene.screen->motion_peak_speed(scene.domain_upper.z() - scene.domain_lower.z());
  for (const auto& w : scene.walls) surface = std::max(surface, w.motion.peak_speed());
  const double height = scene.domain_upper.z() - scene.domain_lower.z();
  const double fall = std::sqrt(2.0 * scene.gravity.norm() * std::max(height, 0.0));
  // at least 0.1 m/s: a scene at rest without gravity still has contacts that settle
  return std::max(2.0 * (start + fall + surface), 0.1);
}

TimeStepReport plan_time_step(const Scene& scene) {
  TimeStepReport report;
  // the masses and radii that can meet
  const auto kinds = sphere_kinds(scene);
  const std::size_t count = particle_count(scene) + (scene.feed ? 2 : 0);
  const bool hertz = uses_hertz(scene);
  if (hertz) report.impact_speed = impact_speed(scene);

  auto add = [&](std::string pair, const ContactLaw& law, double reduced_mass,
                 double reduced_radius) {
    const Meeting meeting{reduced_mass, reduced_radius, report.impact_speed};
    report.durations.push_back({std::move(pair), reduced_mass, contact_duration(law, meeting),
                                stability_limit(law, meeting)});
  };
  if (count >= 2)
    for (std::size_t a = 0; a < kinds.size(); ++a)
      for (std::size_t b = a; b < kinds.size(); ++b) {
        const double ma = kinds[a].mass, mb = kinds[b].mass;
        const double ra = kinds[a].radius, rb = kinds[b].radius;
        if (!scene.pair_laws.several()) {
          add(fmt::format("particle-particle r={:g}+{:g} m", ra, rb), scene.particle_law,
              ma * mb / (ma + mb), ra * rb / (ra + rb));
          continue;
        }
        const int ka = kinds[a].material, kb = kinds[b].material;
        add(fmt::format("particle-particle {}+{} r={:g}+{:g} m", scene.materials[ka].name,
                        scene.materials[kb].name, ra, rb),
            scene.pair_laws.between(ka, kb), ma * mb / (ma + mb), ra * rb / (ra + rb));
      }
  if (!scene.walls.empty() || scene.screen)
    for (const SphereKind& k : kinds)
      add(fmt::format("particle-wall r={:g} m", k.radius), scene.wall_law_for(k.material), k.mass,
          k.radius);
  // the surfaces whose law against a kind's material is their own ([[interactions]])
  auto add_surface = [&](const std::string& surface, auto law_of) {
    for (const SphereKind& k : kinds) {
      const ContactLaw& law = law_of(k.material);
      if (law == scene.wall_law_for(k.material)) continue;
      add(fmt::format("particle-{} r={:g} m", surface, k.radius), law, k.mass, k.radius);
    }
  };
  for (std::size_t w = 0; w < scene.wall_laws.size(); ++w)
    add_surface(fmt::format("wall {}", w + 1), [&](int m) { return scene.law_of_wall(w, m); });
  for (std::size_t d = 0; d < scene.deck_laws.size(); ++d)
    add_surface(d == 0 ? std::string("deck") : fmt::format("deck {}", d + 1),
                [&](int m) { return scene.law_of_deck(d, m); });
  if (hertz) {
    // of each kind of sphere whose material gives its elasticity
    report.rayleigh_time = std::numeric_limits<double>::infinity();
    for (const SphereKind& kind : kinds) {
      const Material& m = scene.materials[kind.material];
      if (!(m.youngs_modulus > 0.0)) continue;
      report.rayleigh_time =
          std::min(report.rayleigh_time,
                   rayleigh_time(kind.radius, m.density, m.youngs_modulus, m.poisson_ratio));
    }
  }

  report.shortest_contact_duration = std::numeric_limits<double>::infinity();
  report.stability_limit = std::numeric_limits<double>::infinity();
  for (const auto& d : report.durations) {
    report.shortest_contact_duration =
        std::min(report.shortest_contact_duration, d.contact_duration);
    report.stability_limit = std::min(report.stability_limit, d.stability_limit);
  }
  report.automatic = !scene.time_step.has_value();
  if (scene.time_step) {
    report.time_step = *scene.time_step;
  } else if (std::isfinite(report.shortest_contact_duration)) {
    report.time_step = report.shortest_contact_duration * scene.time_step_fraction;
    if (report.time_step > TimeStepReport::stable_share * report.stability_limit) {
      report.time_step = TimeStepReport::stable_share * report.stability_limit;
      report.capped = true;
    }
  } else if (!report.durations.empty()) {
    // masses, radii or stiffnesses so extreme that T_c is not a finite number
    const auto& d = report.durations.front();
    throw std::invalid_argument(fmt::format(
        "simulation.time_step = \"auto\": the contact duration of {} (m* = {:g} kg, k_n = {:g} "
        "N/m) is not a finite number; allowed: densities, radii and stiffnesses whose contacts "
        "last a finite time",
        d.pair, d.reduced_mass, scene.particle_law.normal_stiffness));
  } else {
    throw std::invalid_argument(
        "simulation.time_step = \"auto\" needs a contact in the scene; give a time step in "
        "seconds");
  }
  return report;
}

void require_stable(const TimeStepReport& plan) {
  if (plan.time_step > plan.stability_limit)
    throw std::invalid_argument(fmt::format(
        "simulation.time_step = {:g} s is above the stability limit {:g} s of velocity Verlet for "
        "the stiffest contact; use at most {:g} s, or \"auto\"",
        plan.time_step, plan.stability_limit, plan.stability_limit));
}

}  // namespace screendem
