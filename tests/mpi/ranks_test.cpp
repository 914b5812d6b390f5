// The same bits at any rank count (DESIGN.md §3): `mpiexec -n P screendem run` for P = 1..4 gives
// the same state_digest, events and results/*.csv as one rank, with round and square wires,
// periodic width and side walls, on a banana deck and a double deck (also rocking), with
// re-partitioning during the run, and with clumps; migration keeps every particle once and carries
// its springs across slab faces; restarts continue bit for bit on another rank count.

#include <gtest/gtest.h>

#include <set>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

const std::vector<std::string> result_files{
    "results/events.csv",    "results/partition.csv", "results/residual_mass_flow.csv",
    "results/transport.csv", "results/residence.csv", "results/mass_balance.csv"};

std::filesystem::path run_on(int ranks, const std::string& name, const std::string& config,
                             const std::vector<std::string>& sets) {
  const auto out = fresh_output_dir(name + "_P" + std::to_string(ranks));
  std::vector<std::string> args{"run", config_path(config), "--out", out.string(), "--quiet"};
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const auto r = run_screendem_ranks(ranks, args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

std::string digest(const std::filesystem::path& out) {
  return read_json(out / "summary.json")["state_digest"].get<std::string>();
}

// P = 1 against each of `ranks`: digest and every results file byte for byte; returns the
// output of the last
std::filesystem::path expect_same_at(const std::vector<int>& ranks, const std::string& name,
                                     const std::string& config,
                                     const std::vector<std::string>& sets,
                                     const std::vector<std::string>& files) {
  const auto one = run_on(1, name, config, sets);
  std::filesystem::path many;
  for (int p : ranks) {
    many = run_on(p, name, config, sets);
    SCOPED_TRACE(name + " at P = " + std::to_string(p));
    EXPECT_EQ(digest(many), digest(one));
    EXPECT_EQ(read_json(many / "summary.json")["ranks"].get<int>(), p);
    for (const auto& f : files) EXPECT_EQ(file_text(many / f), file_text(one / f)) << f;
  }
  return many;
}

const std::string section = "validation/screen_section.toml";

TEST(Ranks, ScreenSectionWithRoundWiresGivesTheSameBitsOnOneToFourRanks) {
  // several hundred particles fed, passing and crossing slab faces; slabs re-partitioned
  expect_same_at({2, 3, 4}, "round", section, {"simulation.end_time=0.8"}, result_files);
}

// a banana deck (configs/banana.toml, three panels at 30, 20, 10 deg): the slabs cut the first
// panel's frame along x, the panels' sinks and results (panels.csv too) are rank-independent
TEST(Ranks, ABananaDeckGivesTheSameBitsOnTwoRanks) {
  std::vector<std::string> files = result_files;
  files.push_back("results/panels.csv");
  expect_same_at({2}, "banana", "banana.toml",
                 {"simulation.end_time=1.0", "output.snapshot_interval=0.0", "analysis.fit=false",
                  "analysis.steady_state=0.5", "analysis.block_duration=0.25"},
                 files);
}

// a double deck's results: both decks' and the products
std::vector<std::string> double_deck_files() {
  std::vector<std::string> files = result_files;
  for (const char* f : {"events", "partition", "residual_mass_flow", "transport", "residence"})
    files.push_back(std::string("results/deck_2/") + f + ".csv");
  files.push_back("results/products.csv");
  return files;
}

// a double deck (validation/double_section.toml): the slabs cut both decks alike along x; the
// passes from one deck to the next, each deck's results and the products are rank-independent
TEST(Ranks, ADoubleDeckGivesTheSameBitsOnTwoRanks) {
  expect_same_at({2}, "double_deck", "validation/double_section.toml",
                 {"simulation.end_time=0.6", "analysis.steady_state=0.3"}, double_deck_files());
}

// the same double deck rocking (issue 18): every deck turned with the machine, its contacts, sinks
// and passes in the turned frame, rank-independent
TEST(Ranks, ARockingDoubleDeckGivesTheSameBitsOnTwoRanks) {
  expect_same_at({2}, "rocking_double_deck", "validation/double_section.toml",
                 {"simulation.end_time=0.6", "analysis.steady_state=0.3",
                  "screen.vibration.rocking.angle_deg=0.2", "screen.vibration.rocking.pivot_x=0.1",
                  "screen.vibration.rocking.pivot_z=-0.3"},
                 double_deck_files());
}

// clumps passing from deck to deck whole, their members on both sides of slab faces
TEST(Ranks, ClumpsOnADoubleDeckGiveTheSameBitsOnTwoRanks) {
  std::vector<std::string> files = result_files;
  for (const char* f : {"events", "partition", "residual_mass_flow"})
    files.push_back(std::string("results/deck_2/") + f + ".csv");
  files.push_back("results/products.csv");
  expect_same_at({2}, "double_clumps", "validation/double_clumps.toml",
                 {"simulation.end_time=0.6", "analysis.steady_state=0.3"}, files);
}

TEST(Ranks, ASieveTableFeedGivesTheSameBitsOnTwoRanks) {
  // each bin's next diameter follows from (seed, bin, particle number), not from who draws it
  expect_same_at({2}, "sieve_table", "validation/sieve_table.toml",
                 {"simulation.end_time=0.4", "analysis.size_bins=8"}, result_files);
}

TEST(Ranks, TheHertzLawGivesTheSameBitsOnThreeRanks) {
  expect_same_at({3}, "hertz_section", "validation/hertz_section.toml",
                 {"simulation.end_time=0.4", "analysis.steady_state=0.2"}, result_files);
}

// liquid bridges (configs/validation/moist_section.toml): each side of a pair keeps its bridge,
// across slab faces too, and migrating particles take theirs along
TEST(Ranks, LiquidBridgesGiveTheSameBitsOnTwoRanks) {
  expect_same_at({2}, "moist_section", "validation/moist_section.toml", {"simulation.end_time=0.6"},
                 result_files);
}

// particles of two materials meeting by three laws (configs/validation/mixed_pile.toml): a ghost
// carries its material, so a pair across a slab face meets by its own law (without it the digest
// at two ranks differs: tried)
TEST(Ranks, ParticlesOfTwoMaterialsGiveTheSameBitsOnTwoRanks) {
  expect_same_at({2}, "mixed_pile", "validation/mixed_pile.toml", {}, {});
}

TEST(Ranks, SquareWiresGiveTheSameBitsOnThreeRanks) {
  expect_same_at({3}, "square", section,
                 {"simulation.end_time=0.6", "screen.wire_shape=\"square\""}, result_files);
}

TEST(Ranks, SideWallsGiveTheSameBitsOnTwoRanks) {
  expect_same_at({2}, "side_walls", section,
                 {"simulation.end_time=0.6", "screen.periodic_width=false"}, result_files);
}

TEST(Ranks, RepartitioningDoesNotChangeTheResults) {
  // the same run on three ranks with the slabs re-cut often, and never
  const auto often = run_on(3, "repartition_often", section,
                            {"simulation.end_time=0.6", "parallel.rebalance_interval=200",
                             "parallel.imbalance_tolerance=1.0"});
  const auto never = run_on(3, "repartition_never", section,
                            {"simulation.end_time=0.6", "parallel.imbalance_tolerance=1000.0"});
  EXPECT_GT(read_json(often / "summary.json")["repartitions"].get<int>(), 3);
  EXPECT_EQ(read_json(never / "summary.json")["repartitions"].get<int>(), 0);
  EXPECT_EQ(digest(often), digest(never));
  for (const auto& f : result_files) EXPECT_EQ(file_text(often / f), file_text(never / f)) << f;
  // and the prefix split as the partitioner
  const auto prefix = run_on(3, "repartition_prefix", section,
                             {"simulation.end_time=0.6", "parallel.partitioner=\"prefix\""});
  EXPECT_EQ(digest(prefix), digest(never));
}

TEST(Ranks, MigrationKeepsEveryParticleOnceAndItsSprings) {
  // a frictional raft sliding across the slab faces: the trace (every particle, sorted by id,
  // every 0.01 s) is the same file on one and on three ranks
  const auto one = run_on(1, "slide", "validation/slide_across.toml", {});
  const auto three = run_on(3, "slide", "validation/slide_across.toml", {});
  EXPECT_EQ(file_text(three / "trace.csv"), file_text(one / "trace.csv"));
  const auto trace = read_csv(three / "trace.csv");
  std::map<double, std::set<double>> ids;
  for (std::size_t k = 0; k < trace.at("t").size(); ++k) {
    const bool fresh = ids[trace.at("t")[k]].insert(trace.at("id")[k]).second;
    ASSERT_TRUE(fresh) << "particle " << trace.at("id")[k] << " twice at t = " << trace.at("t")[k];
  }
  for (const auto& [t, set] : ids) EXPECT_EQ(set.size(), 160u) << t;
  // the raft did slide across faces: it moved more than a slab's minimum width
  const auto state = read_csv(three / "final_state.csv");
  EXPECT_GT(state.at("x")[0] - 0.02, 0.05);
}

TEST(Ranks, TooManyRanksForTheDeckIsRefused) {
  // a 0.136 m domain with a 6 cm cutoff holds two slabs at most
  const auto out = fresh_output_dir("too_many_ranks");
  const auto r = run_screendem_ranks(
      3, {"run", config_path("validation/A1.toml"), "--out", out.string(), "--set",
          "simulation.skin=0.05", "--set", "screen.periodic_width=false"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("use at most 2 ranks"), std::string::npos) << r.output;
}

// Runs config to 0.3 s on `before` ranks, continues from its checkpoint to 0.6 s on `after`
// ranks, for each pair: the same digest and results files as one rank run through to 0.6 s.
void expect_restarts_equal(const std::string& name, const std::string& config,
                           const std::vector<std::pair<int, int>>& rank_pairs,
                           const std::vector<std::string>& files = result_files,
                           const std::string& checkpoint_at = "0.3",
                           const std::string& end = "0.6") {
  const auto whole = run_on(1, name + "_whole", config, {"simulation.end_time=" + end});
  for (const auto& [before, after] : rank_pairs) {
    const std::string run = name + "_" + std::to_string(before) + "_" + std::to_string(after);
    const auto first =
        run_on(before, run + "_first", config, {"simulation.end_time=" + checkpoint_at});
    const auto out = fresh_output_dir(run);
    const auto r = run_screendem_ranks(
        after, {"run", config_path(config), "--out", out.string(), "--quiet", "--set",
                "simulation.end_time=" + end, "--restart", (first / "checkpoint.h5").string()});
    ASSERT_EQ(r.exit_code, 0) << r.output;
    SCOPED_TRACE(run);
    EXPECT_EQ(digest(out), digest(whole));
    for (const auto& f : files) EXPECT_EQ(file_text(out / f), file_text(whole / f)) << f;
  }
}

TEST(Ranks, RestartContinuesBitForBitOnTheSameAndOnAnotherRankCount) {
  expect_restarts_equal("restart", section, {{2, 2}, {2, 3}, {1, 3}});
}

const std::string clumps = "validation/screen_clumps.toml";

TEST(Ranks, ClumpsCrossingSlabFacesGiveTheSameBitsOnOneTwoAndThreeRanks) {
  // rods, dimers and cube8s fed onto the section: each clump belongs to the rank of its centre of
  // mass, its members reach across the faces as ghosts
  const auto three =
      expect_same_at({2, 3}, "clumps", clumps, {"simulation.end_time=0.6"}, result_files);
  // they did cross: hundreds of clumps changed rank on the way
  EXPECT_GT(read_json(three / "summary.json")["clump_migrations"].get<int>(), 100);
}

TEST(Ranks, RestartWithClumpsContinuesBitForBitOnOneAndOnAnotherRankCount) {
  expect_restarts_equal("clump_restart", clumps, {{1, 1}, {2, 3}});
}

// a rocking deck: its pose is a function of time alone, so a restart on another rank count
// continues it bit for bit
TEST(Ranks, RestartOnARockingDeckContinuesBitForBitOnAnotherRankCount) {
  expect_restarts_equal("rocking_restart", "validation/rocking_section.toml", {{1, 2}});
}

// the bridges of pairs apart at the checkpoint come back with it (format 3)
TEST(Ranks, RestartWithLiquidBridgesContinuesBitForBitOnAnotherRankCount) {
  expect_restarts_equal("moist_restart", "validation/moist_section.toml", {{1, 1}, {1, 2}});
}

// particles of two materials: each comes back from the checkpoint with its material, so every
// pair meets by its own law after a restart too
TEST(Ranks, RestartWithTwoMaterialsContinuesBitForBitOnAnotherRankCount) {
  expect_restarts_equal("mixed_restart", "validation/mixed_pile.toml", {{1, 2}}, {});
}

// a periodic x cut into slabs: the first and the last slab are each other's neighbours across the
// box's faces (on two ranks the other rank is both neighbours), and particles that leave through a
// periodic face go to the slab they are in then; the final states byte for byte too. Thrown at
// 0.6 m/s against the floor's friction the bed slides about 3 cm in the 5.3 cm box, so most
// spheres cross the face x = 0.0528 m (the lattice's last column starts 2.2 mm before it).
TEST(Ranks, APeriodicXGivesTheSameBitsOnOneToFourRanks) {
  const auto four = expect_same_at({2, 3, 4}, "periodic_bed", "validation/periodic_bed.toml", {},
                                   {"final_state.csv"});
  EXPECT_EQ(read_csv(four / "final_state.csv").at("id").size(), 432u);
}

TEST(Ranks, RestartWithAPeriodicXContinuesBitForBitOnAnotherRankCount) {
  expect_restarts_equal("periodic_restart", "validation/periodic_bed.toml", {{1, 2}, {3, 2}},
                        {"final_state.csv"}, "0.04", "0.08");
}

TEST(Ranks, ANumericalFailureOnOneRankStopsEveryRankWithExit3) {
  // fed at 300 m/s into the deck: an overlap runs away on the rank that owns the inlet
  const auto out = fresh_output_dir("failure_P2");
  const auto r = run_screendem_ranks(
      2, {"run", config_path(section), "--out", out.string(), "--quiet", "--set",
          "simulation.end_time=0.3", "--set", "feed.inlet_velocity=[0.0, 0.0, -300.0]"});
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("numerical failure at step"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("particle"), std::string::npos) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out / "emergency_state.csv"));
  EXPECT_TRUE(std::filesystem::exists(out / "checkpoint.h5"));
}

}  // namespace
}  // namespace screendem::testing
