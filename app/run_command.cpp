// screendem run: the time loop with trace and progress, then summary.json, the screening results
// and final_state.csv. With several ranks every rank runs the loop and the collective gathers;
// rank 0 writes the files.

#include <fmt/format.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "analysis/screening_results.hpp"
#include "app/commands.hpp"
#include "app/scene_estimate.hpp"
#include "app/scene_setup.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_file.hpp"
#include "io/deck_products.hpp"
#include "io/results_h5.hpp"
#include "io/results_output.hpp"
#include "io/screen_mesh_writer.hpp"
#include "io/snapshot_writer.hpp"
#include "io/state_output.hpp"

namespace screendem {
namespace {

namespace fs = std::filesystem;

// Collective: every rank calls it; the summary is complete on rank 0.
nlohmann::json summary_of(const Simulation& sim, const ParticleStore& all, double wall_seconds,
                          const std::string& status) {
  const PhaseTimes& t = sim.phase_times();
  const MassBalance b = sim.global_balance();
  const std::array<double, 3> loop = sim.loop_seconds_per_rank();
  // this process's particle-steps over its loop time (a restart's steps before the checkpoint
  // are not in the loop time)
  const std::int64_t particle_steps = sim.global_particle_steps_since_start();
  const double loop_seconds = t.neighbour + t.contacts + t.integration + t.screen;
  std::int64_t mass = 0;
  for (double m : all.mass) mass += mass_units(m);
  nlohmann::json j;
  j["version"] = SCREENDEM_VERSION;
  j["status"] = status;
  j["ranks"] = sim.ranks();
  j["steps"] = sim.step();
  j["time_step_s"] = sim.time_step();
  j["sim_time_s"] = sim.time();
  j["wall_time_s"] = wall_seconds;

  // (every rank's loop takes as long as the slowest, which it waits for in the exchanges)
  j["particle_steps"] = particle_steps;
  j["particle_steps_per_second"] =
      loop_seconds > 0.0 ? static_cast<double>(particle_steps) / loop_seconds : 0.0;
  j["particles_final"] = all.size();
  j["mass_fed_kg"] = mass_kg(b.fed_mass);
  j["mass_underflow_kg"] = mass_kg(b.underflow_mass);
  j["mass_overflow_kg"] = mass_kg(b.overflow_mass);
  j["mass_escaped_kg"] = mass_kg(b.escaped_mass);
  j["mass_on_deck_kg"] = mass_kg(mass);
  j["particles_fed"] = b.fed;
  j["particles_underflow"] = b.underflow;
  j["particles_overflow"] = b.overflow;
  j["particles_escaped"] = b.escaped;
  j["feed_backlog"] = sim.feed_backlog();
  j["neighbour_rebuilds"] = sim.rebuilds();
  j["phase_seconds"] = {
      {"neighbour", t.neighbour},     {"contacts", t.contacts}, {"wall_contacts", t.wall_contacts},
      {"integration", t.integration}, {"screen", t.screen},     {"halo", t.halo}};
  // the share of rank 0's loop time in ghost refreshes and the step's reductions (part of
  // neighbour and contacts)
  j["halo_fraction"] = loop_seconds > 0 ? t.halo / loop_seconds : 0.0;
  j["load_balance"] = {{"min", loop[0]}, {"mean", loop[1]}, {"max", loop[2]}};
  j["repartitions"] = sim.repartitions();
  j["clump_migrations"] = sim.global_clump_migrations();
  j["state_digest"] = state_digest(all);
  j["kernel_variant"] = sim.variant().name();
  return j;
}

// A write of the run's output failed (a full disk, a file size limit, a folder gone): the run
// stops with exit 5.
struct OutputFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Collective: throws OutputFailure on every rank when a rank's write failed (failure: its message,
// empty where it did not).
void stop_if_output_failed(const Simulation& sim, const std::string& failure) {
  if (sim.any_rank(!failure.empty()))
    throw OutputFailure(failure.empty() ? "writing the output failed on another rank" : failure);
}

// What a run writes into its folder: all of it goes before a run starts, so that nothing of an
// earlier run is left beside the new results (the checkpoint a restart reads stays).
const char* const run_outputs[] = {"summary.json", "final_state.csv", "emergency_state.csv",
                                   "trace.csv",    "particles.h5",    "particles.xdmf",
                                   "results",      "results.h5",      "screen.h5",
                                   "screen.xdmf",  "fit.json",        "fit",
                                   "checkpoint.h5"};

// Refuses (false, with a message) a folder holding a run of another configuration, unless
// overwrite; then clears what an earlier run wrote.
bool claim_output_folder(const fs::path& out, const std::string& relevant_config,
                         const RunOptions& options) {
  if (fs::exists(out / "config.toml") && !options.overwrite) {
    std::string theirs;
    try {
      theirs = restart_relevant_config(toml::parse_file((out / "config.toml").string()));
    } catch (const std::exception&) {
    }
    if (theirs != relevant_config) {
      std::fprintf(stderr,
                   "screendem: %s holds the results of a run of another configuration; give "
                   "another --out, or --overwrite to replace them\n",
                   out.c_str());
      return false;
    }
  }
  std::error_code same;
  for (const char* name : run_outputs) {
    const fs::path path = out / name;
    if (!options.restart.empty() && fs::equivalent(path, options.restart, same)) continue;
    fs::remove_all(path);
    fs::remove_all(fs::path(path.string() + ".tmp"));
  }
  return true;
}

}  // namespace

int run_command(const RunOptions& options) {
  auto prepared =
      prepare_scene(options.config, options.overrides, options.end_time, options.restart.empty());
  if (!prepared) return 2;
  const std::string relevant_config = restart_relevant_config(prepared->loaded.effective);
  if (!options.restart.empty()) {
    // every rank reads the checkpoint and takes its slab of it
    try {
      const CheckpointState state = read_checkpoint(options.restart, relevant_config);
      prepared->simulation = std::make_unique<Simulation>(prepared->loaded.scene, &state);
      // it would end at once, at the checkpoint's time, and say nothing
      if (prepared->simulation->time() > prepared->loaded.scene.end_time)
        throw std::invalid_argument(fmt::format(
            "{}: the checkpoint is at t = {:g} s, after simulation.end_time = {:g} s; give a "
            "later --end-time",
            options.restart, prepared->simulation->time(), prepared->loaded.scene.end_time));
    } catch (const std::exception& e) {
      if (Communicator::world_rank() == 0)
        std::fprintf(stderr, "screendem: --restart %s\n", e.what());
      return 2;
    }
  }
  Simulation& sim = *prepared->simulation;
  const bool writer = sim.rank() == 0;
  const Scene& scene = prepared->loaded.scene;
  const TimeStepReport& plan = prepared->time_step;
  if (writer && plan.capped)
    std::fprintf(stderr,
                 "screendem: warning: time_step_fraction = %g would put the automatic step above "
                 "the stability limit; it is capped at %g of it (%.4g s)\n",
                 scene.time_step_fraction, TimeStepReport::stable_share, sim.time_step());
  if (writer && sim.time_step() > plan.shortest_contact_duration / 10.0)
    std::fprintf(stderr,
                 "screendem: warning: time step %.4g s is above a tenth of the shortest contact "
                 "duration (%.4g s): contacts are resolved by fewer than 10 steps\n",
                 sim.time_step(), plan.shortest_contact_duration);

  const fs::path out =
      options.out.empty() ? fs::path("output") / scene.name : fs::path(options.out);
  int cannot_write = 0;
  if (writer) {
    try {
      fs::create_directories(out);
      if (!claim_output_folder(out, relevant_config, options)) {
        cannot_write = 1;  // said; every rank stops below
      } else {
        write_atomically(out / "config.toml",
                         [&](std::ostream& s) { s << prepared->loaded.effective << "\n"; });
        if (scene.screen) write_screen_mesh(out, *scene.screen, scene.lower_decks);
      }
    } catch (const std::exception& e) {
      std::fprintf(stderr, "screendem: cannot write to %s: %s\n", out.c_str(), e.what());
      cannot_write = 1;
    }
  }
  if (sim.ranks() > 1) cannot_write = static_cast<int>(sim.broadcast_flag(cannot_write != 0));
  if (cannot_write) return 2;

  const std::int64_t total_steps = steps_for(scene.end_time, sim.time_step());
  const std::int64_t trace_every =
      scene.trace_interval > 0.0
          ? std::max<std::int64_t>(1, std::llround(scene.trace_interval / sim.time_step()))
          : 0;
  std::optional<StagedFile> trace;
  auto trace_rows = [&] {
    const ParticleStore all = sim.gather_particles();
    std::string failure;
    if (writer) {
      write_trace_rows(trace->stream(), sim.time(), all);
      if (!trace->stream())
        failure = fmt::format("writing {} failed: {}", (out / "trace.csv").string(),
                              std::strerror(errno));
    }
    stop_if_output_failed(sim, failure);
  };
  if (trace_every) {
    if (writer) {
      trace.emplace(out / "trace.csv");
      write_trace_header(trace->stream());
    }
    trace_rows();
  }

  const std::int64_t snapshot_every =
      scene.snapshot_interval > 0.0
          ? std::max<std::int64_t>(1, std::llround(scene.snapshot_interval / sim.time_step()))
          : 0;
  std::optional<SnapshotWriter> snapshots;
  double snapshot_seconds = 0.0;
  auto snapshot = [&] {
    const auto begin = std::chrono::steady_clock::now();
    std::string failure;
    errno = 0;
    try {
      snapshots->write(sim.time(), sim.step(), sim.particles(), sim.member_orientations(),
                       sim.member_clumps());
    } catch (const std::exception& e) {
      // HDF5 does not say why; the failed system call's errno may, where HDF5 leaves it
      const int error = errno;
      failure = fmt::format("writing {} failed: {}{}", (out / "particles.h5").string(), e.what(),
                            error ? std::string(" (") + std::strerror(error) + ")" : "");
    }
    stop_if_output_failed(sim, failure);
    snapshot_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  };
  if (snapshot_every) {
    snapshots.emplace(
        out, scene.compression,
        scene.screen ? LabFrame::of_inclination(scene.screen->inclination()) : LabFrame{});
    snapshot();
  }

  const std::int64_t checkpoint_every =
      scene.checkpoint_interval > 0.0
          ? std::max<std::int64_t>(1, std::llround(scene.checkpoint_interval / sim.time_step()))
          : 0;
  double checkpoint_seconds = 0.0;
  auto checkpoint = [&] {
    const auto begin = std::chrono::steady_clock::now();
    CheckpointState state = sim.checkpoint();  // collective
    std::string failure;
    if (writer) try {
        state.config = relevant_config;
        write_checkpoint(out / "checkpoint.h5", state);
      } catch (const std::exception& e) {
        failure = e.what();
      }
    stop_if_output_failed(sim, failure);
    checkpoint_seconds +=
        std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  };

  const auto start = std::chrono::steady_clock::now();
  const std::int64_t first_step = sim.step();  // a restart's: its rates count from here
  auto last_progress = start;
  auto elapsed = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  std::string status = "done";
  int exit_code = 0;
  try {
    while (sim.step() < total_steps) {
      std::int64_t chunk = std::min<std::int64_t>(total_steps - sim.step(), 2000);
      if (trace_every) chunk = std::min(chunk, trace_every - sim.step() % trace_every);
      if (snapshot_every) chunk = std::min(chunk, snapshot_every - sim.step() % snapshot_every);
      if (checkpoint_every)
        chunk = std::min(chunk, checkpoint_every - sim.step() % checkpoint_every);
      sim.advance(chunk);
      if (checkpoint_every && sim.step() % checkpoint_every == 0 && sim.step() < total_steps)
        checkpoint();
      if (trace_every && sim.step() % trace_every == 0) trace_rows();
      if (snapshot_every && sim.step() % snapshot_every == 0) snapshot();
      const auto now = std::chrono::steady_clock::now();
      // rank 0's clock decides, and every rank joins the sums it prints
      bool report =
          !options.quiet && std::chrono::duration<double>(now - last_progress).count() > 2.0;
      if (sim.ranks() > 1) report = sim.broadcast_flag(report);
      if (report) {
        last_progress = now;
        const MassBalance b = sim.global_balance();
        const std::int64_t on_deck = b.fed - b.underflow - b.overflow - b.escaped;
        const std::int64_t particle_steps = sim.global_particle_steps_since_start();
        const double wall = elapsed();
        const double done = static_cast<double>(sim.step() - first_step) /
                            static_cast<double>(total_steps - first_step);
        if (writer)
          std::fprintf(stderr,
                       "t = %.4f s of %.4f s, %.0f steps/s, %.3g PSPS, %lld particles on deck, "
                       "fed %lld = on deck + underflow %lld + overflow %lld + escaped %lld, "
                       "ETA %.0f s\n",
                       sim.time(), scene.end_time,
                       static_cast<double>(sim.step() - first_step) / wall,
                       static_cast<double>(particle_steps) / wall, static_cast<long long>(on_deck),
                       static_cast<long long>(b.fed), static_cast<long long>(b.underflow),
                       static_cast<long long>(b.overflow), static_cast<long long>(b.escaped),
                       wall * (1.0 - done) / std::max(done, 1e-9));
      }
    }
  } catch (const OutputFailure& failure) {
    // the disk is full or the folder unwritable: stop, keep the last good checkpoint
    if (writer)
      std::fprintf(stderr, "screendem: %s; the run stops at step %lld\n", failure.what(),
                   static_cast<long long>(sim.step()));
    status = fmt::format("output failed at step {}: {}", sim.step(), failure.what());
    exit_code = 5;
  } catch (const NumericalFailure& failure) {
    if (writer)
      std::fprintf(stderr,
                   "screendem: numerical failure at step %lld (t = %.9g s), particle %llu: %s\n",
                   static_cast<long long>(failure.step), sim.time(),
                   static_cast<unsigned long long>(failure.particle_id), failure.what());
    status = fmt::format("numerical failure at step {}, particle {}: {}", failure.step,
                         failure.particle_id, failure.what());
    exit_code = 3;
  }

  const double wall = elapsed();
  if (writer && sim.feed_backlog() > 0)
    std::fprintf(stderr,
                 "screendem: warning: the feed is %lld particles behind at the end: the inlet "
                 "(feed.inlet_length x the width) cannot place feed.mass_flow_rate; "
                 "feed_backlog in summary.json\n",
                 static_cast<long long>(sim.feed_backlog()));
  // the end of every run, and the emergency checkpoint of exit 3 (not after a failed write: the
  // last good checkpoint stays)
  if (exit_code != 5) try {
      checkpoint();
    } catch (const OutputFailure& e) {
      if (writer) std::fprintf(stderr, "screendem: %s\n", e.what());
      if (exit_code == 0) {
        status = fmt::format("output failed at the end: {}", e.what());
        exit_code = 5;
      }
    }
  // collective: every rank takes part, rank 0 writes
  const ParticleStore all = sim.gather_particles();
  nlohmann::json summary = summary_of(sim, all, wall, status);
  summary["output_seconds"] = {{"snapshots", snapshot_seconds},
                               {"checkpoints", checkpoint_seconds}};
  summary["restarted_from"] =
      options.restart.empty() ? nlohmann::json(nullptr) : nlohmann::json(options.restart);
  summary["snapshots"] = snapshots ? snapshots->snapshots() : 0;
  const std::vector<ScreeningRecord> records = sim.global_records();
  const std::vector<BalanceSample> balance = sim.global_balance_samples();
  if (!writer) return exit_code;
  try {
    if (exit_code == 5) {
      // the disk is full: only the summary, which says so (tried; the trace's .tmp is removed)
      write_atomically(out / "summary.json",
                       [&](std::ostream& s) { s << summary.dump(2) << "\n"; });
      return exit_code;
    }
    if (trace) trace->commit();
    if (exit_code == 3) {
      // the emergency state: what the particles were when the failure was found
      write_final_state(out / "emergency_state.csv", all);
    } else if (scene.final_state) {
      write_final_state(out / "final_state.csv", all);
    }
    if (!records.empty()) {
      // the top deck's results in results/, a lower deck's in results/deck_k/ (k from 1 at the
      // top), the products of several decks in results/products.csv
      std::vector<ScreeningResults> results;
      for (std::size_t k = 0; k < records.size(); ++k) {
        const ScreenSpec& deck = scene.deck(k);
        const fs::path folder = out / deck_results_folder(k);
        results.push_back(screening_results(records[k], scene.analysis.steady_from, sim.time()));
        write_results(folder, records[k], results.back(), k == 0 ? &balance : nullptr);
        if (deck.panels.size() > 1) {
          std::vector<double> starts;
          for (const PanelFrame& f : deck.path().panels) starts.push_back(f.path_start);
          write_panel_results(folder, records[k], results.back(), starts, deck.length);
        }
      }
      write_results_h5(out / "results.h5", records.front(), results.front());
      add_results(summary, results.front());
      if (records.size() > 1) {
        write_products(out / "results", records, results);
        std::vector<std::int64_t> on_deck(records.size(), 0);
        for (std::size_t i = 0; i < all.size(); ++i)
          on_deck[all.deck_level_of(i)] += mass_units(all.mass[i]);
        summary["decks"] = decks_summary(records, results, on_deck);
      }
    }
    write_atomically(out / "summary.json", [&](std::ostream& s) { s << summary.dump(2) << "\n"; });
    if (!records.empty() && scene.analysis.fit && exit_code == 0)
      fit_after_run(out, options.quiet, records.size());
    if (!options.quiet)
      std::fprintf(stderr, "screendem: %lld steps in %.2f s (%.3g PSPS); results in %s\n",
                   static_cast<long long>(sim.step()), wall,
                   summary["particle_steps_per_second"].get<double>(), out.c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "screendem: writing results to %s failed: %s\n", out.c_str(), e.what());
    return 5;
  }
  return exit_code;
}

}  // namespace screendem
