// screendem check: validate a scene and print what it will cost, without running it.

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>

#include "app/commands.hpp"
#include "app/scene_estimate.hpp"
#include "app/scene_setup.hpp"
#include "solver/geometry/deck_pose.hpp"
#include "solver/geometry/deck_stack.hpp"
#include "solver/scene_facts.hpp"

namespace screendem {

namespace {

// Where along a rocking deck particles lift off: the stretch whose throw number exceeds 1, its
// ends interpolated between the points (none if it is 1 or less everywhere).
std::optional<std::array<double, 2>> lift_off_stretch(
    const std::vector<SceneEstimate::AlongDeck>& along) {
  std::optional<std::array<double, 2>> stretch;
  auto crossing = [&](std::size_t k) {  // where the throw number is 1 between points k and k + 1
    const double a = along[k].model.throw_number - 1.0, b = along[k + 1].model.throw_number - 1.0;
    return along[k].x + (along[k + 1].x - along[k].x) * a / (a - b);
  };
  for (std::size_t k = 0; k < along.size(); ++k) {
    if (!(along[k].model.throw_number > 1.0)) continue;
    const double from = k > 0 ? crossing(k - 1) : along[k].x;
    std::size_t last = k;
    while (last + 1 < along.size() && along[last + 1].model.throw_number > 1.0) ++last;
    const double to = last + 1 < along.size() ? crossing(last) : along[last].x;
    if (!stretch) stretch = std::array{from, to};
    (*stretch)[1] = to;
    k = last;
  }
  return stretch;
}

// The deck's motion and what a point mass does on it: the closed-form throw theory for a linear
// stroke, and the integrated point-mass model for any stroke.
void print_deck_motion(const Scene& scene, const SceneEstimate& estimate) {
  const HarmonicMotion& m = scene.screen->motion;
  const std::optional<ThrowTheory>& theory = estimate.theory;
  const std::optional<PointMassTransport>& point_mass = estimate.point_mass;
  const Rocking& rocking = scene.screen->rocking;
  if (!m.moves()) {
    std::printf("deck motion:           %s\n",
                rocking.moves() ? "no stroke, the rocking below" : "none (at rest)");
  } else if (m.lowest_frequency() == m.highest_frequency()) {
    std::printf("deck motion:           %s, %g Hz\n", scene.screen->motion_kind.c_str(),
                m.lowest_frequency());
  } else {
    std::printf("deck motion:           %s, %zu harmonics from %g to %g Hz\n",
                scene.screen->motion_kind.c_str(), m.harmonics.size(), m.lowest_frequency(),
                m.highest_frequency());
  }
  if (rocking.moves())
    std::printf(
        "rocking:               %g deg at %g Hz, phase %g deg, about y through x = %g m, "
        "z = %g m\n",
        rocking.amplitude * 180.0 / std::numbers::pi, rocking.frequency,
        rocking.phase * 180.0 / std::numbers::pi, rocking.pivot_x, rocking.pivot_z);
  if (point_mass)
    std::printf("peak normal accel.:    %.3f g, %s\n", point_mass->peak_normal_acceleration_g,
                rocking.moves()           ? "at the first panel's middle (along the deck below)"
                : estimate.panels.empty() ? "the same all along the deck (a rigid translation)"
                                          : "on the first panel (each panel's throw below)");
  if (theory) {
    std::printf("throw number K_v:      %.4f\n", theory->throw_number);
    if (theory->throw_number > 1.0) {
      std::printf("lift-off phase:        %.2f deg (asin(1/K_v))\n", theory->lift_off_phase_deg);
      std::printf("flight phase:          %.2f deg\n", theory->flight_phase_deg);
    } else {
      std::printf("lift-off:              none, K_v <= 1: particles stay on the deck\n");
    }
    if (std::isfinite(theory->transport_velocity))
      std::printf("transport velocity:    %.4f m/s (point-mass throw theory)\n",
                  theory->transport_velocity);
    else
      std::printf(
          "transport velocity:    no closed form for K_v >= 3.297 (several flights per period)\n");
  } else if (point_mass) {
    std::printf("throw number:          %.4f (peak downward normal acceleration / g cos alpha)\n",
                point_mass->throw_number);
    if (std::isfinite(point_mass->lift_off_phase_deg))
      std::printf("lift-off phase:        %.2f deg of the %g Hz period, resting from t = 0\n",
                  point_mass->lift_off_phase_deg, lowest_frequency(m, rocking));
    else
      std::printf("lift-off:              none: particles stay on the deck\n");
  }
  if (point_mass)
    std::printf(
        "point-mass transport:  %.4f m/s along the deck, %.4f across (integrated, no sliding, "
        "plastic landing; %.2f flights per period)\n",
        point_mass->transport_velocity, point_mass->cross_velocity, point_mass->flights_per_period);
  if (!estimate.along_deck.empty()) {
    std::printf(
        "along the deck:        x (m), peak normal accel. (g), throw number, point-mass "
        "transport (m/s)\n");
    for (const SceneEstimate::AlongDeck& a : estimate.along_deck)
      std::printf("                      %8.3f %8.3f %8.4f %9.4f\n", a.x,
                  a.model.peak_normal_acceleration_g, a.model.throw_number,
                  a.model.transport_velocity);
    const std::optional<std::array<double, 2>> lift = lift_off_stretch(estimate.along_deck);
    if (lift)
      std::printf("lift-off:              from x = %.3f to %.3f m (throw number > 1)\n", (*lift)[0],
                  (*lift)[1]);
    else
      std::printf("lift-off:              nowhere along the deck (throw number <= 1)\n");
  }
  for (std::size_t k = 0; k < estimate.panels.size(); ++k) {
    const PanelSpec& panel = scene.screen->panels[k];
    const PointMassTransport& t = estimate.panels[k];
    const ScreenSpec mesh = scene.screen->of_panel(k);
    const std::string openings =
        mesh.panel()
            ? fmt::format("{:g} x {:g} mm slots", 1e3 * mesh.aperture, 1e3 * mesh.slot_length)
            : fmt::format("{:g} mm openings, {:g} mm {} wires", 1e3 * mesh.aperture,
                          1e3 * mesh.wire_diameter,
                          mesh.wire_shape == WireShape::square ? "square" : "round");
    std::printf(
        "panel %zu:               %g m at %g deg, %s%s: throw number %.3f, point-mass "
        "transport %.4f m/s\n",
        k + 1, panel.length, panel.inclination_deg, openings.c_str(),
        panel.openings ? " (its own)" : "", t.throw_number, t.transport_velocity);
  }
  if (scene.feed)
    std::printf("feed:                  %.0f particles/s, about %.0f on the deck at steady state\n",
                estimate.feed_per_second, estimate.expected_holdup);
  if (scene.feed && scene.feed->distribution) {
    const auto& classes = scene.feed->classes;
    std::printf(
        "size bins:             %zu, %g to %g mm (each: its geometric mean, its share of the "
        "feed)\n",
        classes.size(), classes.front().smallest * 1e3, classes.back().largest * 1e3);
    std::string line = "                      ";
    for (const auto& c : classes) {
      const std::string item =
          fmt::format(" {:g} mm {:.1f} %,", c.diameter * 1e3, 100 * c.mass_fraction);
      if (line.size() + item.size() > 100) std::printf("%s\n", line.c_str()), line.resize(22);
      line += item;
    }
    line.pop_back();  // the last comma
    std::printf("%s\n", line.c_str());
  }
}

// A multi-deck screen's decks below the top one: where each lies and the room above it.
nlohmann::json lower_decks(const Scene& scene) {
  nlohmann::json decks = nlohmann::json::array();
  const std::vector<DeckPath> paths = deck_paths(*scene.screen, scene.lower_decks);
  for (std::size_t k = 0; k < scene.lower_decks.size(); ++k) {
    const ScreenSpec &d = scene.deck(k + 1), &above = scene.deck(k);
    const DeckGap gap = narrowest_gap(paths[k], above.largest_depth() - above.highest_top(),
                                      paths[k + 1], d.highest_top());
    decks.push_back({{"deck", k + 2},
                     {"length_m", d.length},
                     {"aperture_m", d.aperture},
                     {"mesh", d.panel()                    ? "slotted"
                              : d.mesh == MeshKind::square ? "square"
                                                           : "slots"},
                     {"inclination_deg", d.inclination_deg},
                     {"spacing_m", d.spacing},
                     {"narrowest_gap_m", gap.gap},
                     {"narrowest_gap_at_x_m", gap.x}});
  }
  return decks;
}

void print_lower_decks(const Scene& scene) {
  for (const auto& d : lower_decks(scene))
    std::printf(
        "deck %d:                %g m of %g mm openings (%s) at %g deg, %g m below deck %d; "
        "narrowest gap above it %.4g m at x = %g m\n",
        d["deck"].get<int>(), d["length_m"].get<double>(), 1e3 * d["aperture_m"].get<double>(),
        d["mesh"].get<std::string>().c_str(), d["inclination_deg"].get<double>(),
        d["spacing_m"].get<double>(), d["deck"].get<int>() - 1, d["narrowest_gap_m"].get<double>(),
        d["narrowest_gap_at_x_m"].get<double>());
}

// Cohesion between particles: its pull between two equal spheres in contact, at the scene's
// smallest and largest, as a share of the sphere's weight (the Bond number).
nlohmann::json cohesion_facts(const Scene& scene) {
  const CohesionLaw& c = scene.cohesion;
  const auto kinds = sphere_kinds(scene);
  nlohmann::json j;
  j["law"] = c.model == CohesionModel::surface_energy ? "surface_energy" : "liquid_bridge";
  j["reach_m"] = c.reach();
  const double g = scene.gravity.norm();
  for (const auto& [key, kind] :
       {std::pair{"smallest", kinds.front()}, {"largest", kinds.back()}}) {
    const double radius = kind.radius, mass = kind.mass;
    const double pull = cohesion_pull(CohesionConstants(c), 0.0, radius, radius);
    j[key] = {
        {"radius_m", radius}, {"pull_n", pull}, {"bond_number", g > 0.0 ? pull / (mass * g) : 0.0}};
  }
  return j;
}

void print_cohesion(const nlohmann::json& j) {
  std::printf(
      "cohesion:              %s between particles (walls and deck dry), reaching %.4g mm "
      "beyond contact; in contact a sphere pulls its like with %.4g N (%.3g of its weight) at "
      "r = %g mm, %.4g N (%.3g) at r = %g mm\n",
      j["law"].get<std::string>().c_str(), 1e3 * j["reach_m"].get<double>(),
      j["smallest"]["pull_n"].get<double>(), j["smallest"]["bond_number"].get<double>(),
      1e3 * j["smallest"]["radius_m"].get<double>(), j["largest"]["pull_n"].get<double>(),
      j["largest"]["bond_number"].get<double>(), 1e3 * j["largest"]["radius_m"].get<double>());
}

}  // namespace

int check_command(const CheckOptions& options) {
  auto prepared = prepare_scene(options.config, options.overrides, std::nullopt, false);
  if (!prepared) return 2;
  // the particles it starts with are placed as `run` places them, to refuse overlaps at the start
  // as `run` does; past a few million that is left to `run`
  constexpr std::size_t most_built = 4'000'000;
  if (particle_count(prepared->loaded.scene) <= most_built &&
      !build_simulation(*prepared, options.config))
    return 2;
  const Scene& scene = prepared->loaded.scene;
  const TimeStepReport& plan = prepared->time_step;
  const KernelVariant variant = choose_variant(scene);
  const SceneEstimate estimate = estimate_scene(scene, plan);
  const std::optional<ThrowTheory>& theory = estimate.theory;
  const std::optional<PointMassTransport>& point_mass = estimate.point_mass;
  const double feed_per_second = estimate.feed_per_second,
               expected_holdup = estimate.expected_holdup;
  const double steps = estimate.steps;

  if (options.json) {
    nlohmann::json j;
    j["kernel_variant"] = variant.name();
    j["particles"] = static_cast<std::size_t>(estimate.particles);
    j["time_step_s"] = plan.time_step;
    j["time_step_automatic"] = plan.automatic;
    j["time_step_capped"] = plan.capped;
    j["stability_limit_s"] = plan.stability_limit;
    j["shortest_contact_duration_s"] = plan.shortest_contact_duration;
    if (uses_hertz(scene)) {
      j["impact_speed_m_s"] = plan.impact_speed;
      j["rayleigh_time_s"] = plan.rayleigh_time;
    }
    if (scene.cohesion.active()) j["cohesion"] = cohesion_facts(scene);
    j["steps"] = steps;
    j["particle_steps"] = estimate.particle_steps;
    j["memory_bytes"] = estimate.memory_bytes;
    for (const auto& shape : scene.shapes) {
      const MassProperties m = mass_properties(shape.members);
      const double d = m.volume_equivalent_diameter;
      j["shapes"].push_back({{"name", shape.name},
                             {"members", shape.members.size()},
                             {"volume_equivalent_diameter", d},
                             {"sieve_diameter_over_d", m.sieve_diameter / d},
                             {"principal_moments_over_V_d2",
                              {m.principal_moments[0] / (m.volume * d * d),
                               m.principal_moments[1] / (m.volume * d * d),
                               m.principal_moments[2] / (m.volume * d * d)}},
                             {"voxels_along_longest_extent", m.resolution}});
    }
    if (scene.screen) {
      j["motion"] = scene.screen->motion_kind;
      for (const Harmonic& h : scene.screen->motion.harmonics)
        j["motion_harmonics"].push_back(
            {{"amplitude_m", h.amplitude},
             {"frequency_hz", h.frequency},
             {"phase_deg", h.phase * 180.0 / std::numbers::pi},
             {"direction", {h.direction.x(), h.direction.y(), h.direction.z()}}});
      if (!scene.lower_decks.empty()) j["decks"] = lower_decks(scene);
      j["feed_particles_per_second"] = feed_per_second;
      j["expected_holdup_particles"] = expected_holdup;
    }
    if (theory) {
      j["throw_number"] = theory->throw_number;
      j["lift_off_phase_deg"] = theory->lift_off_phase_deg;
      j["flight_phase_deg"] = theory->flight_phase_deg;
      j["theoretical_transport_velocity_m_s"] = theory->transport_velocity;
    } else if (point_mass) {  // the throw number generalised
      j["throw_number"] = point_mass->throw_number;
      j["lift_off_phase_deg"] = point_mass->lift_off_phase_deg;
    }
    for (std::size_t k = 0; k < estimate.panels.size(); ++k)
      j["panels"].push_back(
          {{"length_m", scene.screen->panels[k].length},
           {"inclination_deg", scene.screen->panels[k].inclination_deg},
           {"aperture_m", scene.screen->of_panel(k).aperture},
           {"wire_diameter_m", scene.screen->of_panel(k).wire_diameter},
           {"throw_number", estimate.panels[k].throw_number},
           {"point_mass_transport_velocity_m_s", estimate.panels[k].transport_velocity}});
    if (scene.screen && scene.screen->rocking.moves()) {
      const Rocking& r = scene.screen->rocking;
      j["rocking"] = {{"angle_deg", r.amplitude * 180.0 / std::numbers::pi},
                      {"frequency_hz", r.frequency},
                      {"phase_deg", r.phase * 180.0 / std::numbers::pi},
                      {"pivot_x_m", r.pivot_x},
                      {"pivot_z_m", r.pivot_z}};
      for (const SceneEstimate::AlongDeck& a : estimate.along_deck)
        j["along_deck"].push_back(
            {{"x_m", a.x},
             {"peak_normal_acceleration_g", a.model.peak_normal_acceleration_g},
             {"throw_number", a.model.throw_number},
             {"point_mass_transport_velocity_m_s", a.model.transport_velocity}});
      if (const auto lift = lift_off_stretch(estimate.along_deck))
        j["lift_off_from_x_m"] = (*lift)[0], j["lift_off_to_x_m"] = (*lift)[1];
    }
    if (point_mass) {
      j["peak_normal_acceleration_g"] = point_mass->peak_normal_acceleration_g;
      j["point_mass_transport_velocity_m_s"] = point_mass->transport_velocity;
      j["point_mass_cross_velocity_m_s"] = point_mass->cross_velocity;
      j["point_mass_flights_per_period"] = point_mass->flights_per_period;
    }
    for (const auto& d : plan.durations)
      j["contacts"].push_back({{"pair", d.pair},
                               {"reduced_mass_kg", d.reduced_mass},
                               {"contact_duration_s", d.contact_duration},
                               {"stability_limit_s", d.stability_limit}});
    std::printf("%s\n", j.dump(2).c_str());
    return 0;
  }
  std::printf("%s: valid\n", options.config.c_str());
  std::printf("kernel variant:        %s\n", variant.name().c_str());
  std::printf("particles at start:    %zu\n", particle_count(scene));
  if (scene.screen) print_deck_motion(scene, estimate);
  if (scene.screen) print_lower_decks(scene);
  for (const auto& shape : scene.shapes) {
    // dimensionless, so that they hold for every size class the shape is scaled to
    const MassProperties m = mass_properties(shape.members);
    const double d = m.volume_equivalent_diameter, vd2 = m.volume * d * d;
    std::printf(
        "shape %-16s %zu spheres; sieve / volume-equivalent diameter %.4f; principal "
        "moments / (V d^2) %.5f %.5f %.5f (%d voxels along its longest extent)\n",
        shape.name.c_str(), shape.members.size(), m.sieve_diameter / d,
        m.principal_moments[0] / vd2, m.principal_moments[1] / vd2, m.principal_moments[2] / vd2,
        m.resolution);
  }
  std::printf("contacts:\n");
  for (const auto& d : plan.durations)
    std::printf("  %-40s m* = %.6g kg, T_c = %.6g s, stable dt < %.6g s\n", d.pair.c_str(),
                d.reduced_mass, d.contact_duration, d.stability_limit);
  if (uses_hertz(scene))
    std::printf(
        "Hertz-Mindlin:         contacts at the largest impact speed %.4g m/s; Rayleigh "
        "time %.6g s (smallest sphere)\n",
        plan.impact_speed, plan.rayleigh_time);
  if (scene.cohesion.active()) print_cohesion(cohesion_facts(scene));
  std::printf("shortest contact:      %.6g s\n", plan.shortest_contact_duration);
  std::printf("critical time step:    %.6g s\n", plan.stability_limit);
  std::printf("chosen time step:      %.6g s (%s)\n", plan.time_step,
              plan.capped ? fmt::format("auto, capped at {:g} of the stability limit: "
                                        "time_step_fraction = {:g} would be above it",
                                        TimeStepReport::stable_share, scene.time_step_fraction)
                                .c_str()
              : plan.automatic
                  ? fmt::format("auto, T_c / {:g}", 1.0 / scene.time_step_fraction).c_str()
                  : "configured");
  std::printf("steps to end time:     %.0f\n", steps);
  std::printf(
      "particle-steps:        %.3g (steps x particles at the start and the expected "
      "hold-up)\n",
      estimate.particle_steps);
  std::printf("memory estimate:       %.3g MB\n", estimate.memory_bytes / 1e6);
  return 0;
}

}  // namespace screendem
