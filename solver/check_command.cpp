// screendem check: validate a scene and print what it will cost, without running it.

#include <fmt/format.h>

#include <cstdio>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "scene_setup.hpp"

namespace screendem {

int check_command(const CheckOptions& options) {
  auto prepared = prepare_scene(options.config, options.overrides, std::nullopt, false);
  if (!prepared) return 2;
  const Scene& scene = prepared->loaded.scene;
  const TimeStepReport& plan = prepared->time_step;
  const KernelVariant variant = choose_variant(scene);
  const std::size_t particles = particle_count(scene);
  // per particle: ~35 doubles of state; per list entry (about 12 partners): index, id, damping,
  // spring (3 doubles); walls: 3 doubles each
  const double bytes_per_particle =
      35 * 8 + 2 + 12 * (4 + 8 + 8 + 24) + 24.0 * static_cast<double>(scene.walls.size());
  const double memory = bytes_per_particle * static_cast<double>(particles);
  const double steps = scene.end_time / plan.time_step;

  if (options.json) {
    nlohmann::json j;
    j["kernel_variant"] = variant.name();
    j["particles"] = particles;
    j["time_step_s"] = plan.time_step;
    j["time_step_automatic"] = plan.automatic;
    j["stability_limit_s"] = plan.stability_limit;
    j["shortest_contact_duration_s"] = plan.shortest_contact_duration;
    j["steps"] = steps;
    j["memory_bytes"] = memory;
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
  std::printf("particles at start:    %zu\n", particles);
  std::printf("contacts:\n");
  for (const auto& d : plan.durations)
    std::printf("  %-40s m* = %.6g kg, T_c = %.6g s, stable dt < %.6g s\n", d.pair.c_str(),
                d.reduced_mass, d.contact_duration, d.stability_limit);
  std::printf("shortest contact:      %.6g s\n", plan.shortest_contact_duration);
  std::printf("critical time step:    %.6g s\n", plan.stability_limit);
  std::printf("chosen time step:      %.6g s (%s)\n", plan.time_step,
              plan.automatic
                  ? fmt::format("auto, T_c / {:g}", 1.0 / scene.time_step_fraction).c_str()
                  : "configured");
  std::printf("steps to end time:     %.0f\n", steps);
  std::printf("memory estimate:       %.3g MB\n", memory / 1e6);
  return 0;
}

}  // namespace screendem
