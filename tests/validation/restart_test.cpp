// Checkpoint and restart (DESIGN.md §4, VALIDATION.md "Restart") through `screendem run`: a run
// continued from a checkpoint ends bit for bit where the uninterrupted run does; a run killed while
// it writes a checkpoint restarts from the previous one; foreign and damaged checkpoints are
// refused.

#include <gtest/gtest.h>
#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <fstream>
#include <thread>

#include "io/hdf5_handle.hpp"
#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

const std::string section = "validation/screen_section.toml";
const std::vector<std::string> compared{"results/events.csv", "results/partition.csv",
                                        "results/residual_mass_flow.csv",
                                        "results/mass_balance.csv", "results/residence.csv"};

std::filesystem::path run(const std::string& name, std::vector<std::string> extra,
                          const std::string& config = section) {
  const auto out = fresh_output_dir(name);
  std::vector<std::string> args{"run", config_path(config), "--out", out.string(), "--quiet"};
  args.insert(args.end(), extra.begin(), extra.end());
  const auto r = run_screendem(args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return out;
}

std::string digest(const std::filesystem::path& out) {
  return read_json(out / "summary.json")["state_digest"].get<std::string>();
}

TEST(Restart, ContinuesBitForBit) {
  const auto whole = run("restart_whole", {"--end-time", "0.8"});
  const auto first = run("restart_first", {"--end-time", "0.4"});
  ASSERT_TRUE(std::filesystem::exists(first / "checkpoint.h5"));
  const auto second =
      run("restart_second", {"--end-time", "0.8", "--restart", (first / "checkpoint.h5").string()});
  EXPECT_EQ(digest(second), digest(whole));
  for (const auto& f : compared) EXPECT_EQ(file_text(second / f), file_text(whole / f)) << f;
  EXPECT_EQ(read_json(second / "summary.json")["steps"],
            read_json(whole / "summary.json")["steps"]);
  // a run's particle-steps (and so its PSPS) are its own, not the checkpoint's before them
  EXPECT_EQ(read_json(first / "summary.json")["particle_steps"].get<std::int64_t>() +
                read_json(second / "summary.json")["particle_steps"].get<std::int64_t>(),
            read_json(whole / "summary.json")["particle_steps"].get<std::int64_t>());
}

// a double deck: each particle's deck and every deck's record are in the checkpoint
void expect_double_deck_restart(const std::string& name, const std::string& config) {
  const auto whole = run(name + "_whole", {"--end-time", "0.6"}, config);
  const auto first = run(name + "_first", {"--end-time", "0.3"}, config);
  const auto second =
      run(name + "_second", {"--end-time", "0.6", "--restart", (first / "checkpoint.h5").string()},
          config);
  EXPECT_EQ(digest(second), digest(whole));
  for (const char* f :
       {"results/events.csv", "results/deck_2/events.csv", "results/deck_2/partition.csv",
        "results/deck_2/transport.csv", "results/products.csv"})
    EXPECT_EQ(file_text(second / f), file_text(whole / f)) << f;
}

TEST(Restart, ADoubleDeckContinuesBitForBit) {
  expect_double_deck_restart("restart_decks", "validation/double_section.toml");
}

// clumps on both decks: their members' decks come back with them
TEST(Restart, ClumpsOnADoubleDeckContinueBitForBit) {
  expect_double_deck_restart("restart_decks_clumps", "validation/double_clumps.toml");
}

TEST(Restart, CheckpointsOnTheWayChangeNothing) {
  const auto plain = run("checkpoints_none", {"--end-time", "0.5"});
  const auto often =
      run("checkpoints_often", {"--end-time", "0.5", "--set", "output.checkpoint_interval=0.05"});
  EXPECT_EQ(digest(often), digest(plain));
}

TEST(Restart, AKillDuringACheckpointWriteLeavesThePreviousOneValid) {
  const auto whole = run("kill_whole", {"--end-time", "0.6"});
  const auto out = fresh_output_dir("kill_run");
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string config = config_path(section), dir = out.string();
    execl(SCREENDEM_EXECUTABLE, SCREENDEM_EXECUTABLE, "run", config.c_str(), "--out", dir.c_str(),
          "--quiet", "--end-time", "0.6", "--set", "output.checkpoint_interval=0.02",
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // wait for a checkpoint to exist and the next one to be in the middle of its write, then kill
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  bool killed = false;
  while (std::chrono::steady_clock::now() < deadline) {
    if (std::filesystem::exists(out / "checkpoint.h5") &&
        std::filesystem::exists(out / "checkpoint.h5.tmp")) {
      kill(pid, SIGKILL);
      killed = true;
      break;
    }
    int status = 0;
    if (waitpid(pid, &status, WNOHANG) == pid) break;  // finished before we caught a write
    std::this_thread::sleep_for(std::chrono::microseconds(100));
  }
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(killed) << "never saw a checkpoint being written";
  ASSERT_TRUE(WIFSIGNALED(status));
  // the half-written one is left behind under its temporary name; the previous one restarts
  const auto resumed =
      run("kill_resumed", {"--end-time", "0.6", "--restart", (out / "checkpoint.h5").string()});
  EXPECT_EQ(digest(resumed), digest(whole));
  for (const auto& f : compared) EXPECT_EQ(file_text(resumed / f), file_text(whole / f)) << f;
}

// The frozen checkpoint of an earlier format in tests/configs/checkpoint_format<format> (the
// pile at 0.04 s, with the frozen copy of the pile's config it was written with) continues to the
// same bits as a run from the start.
void expect_the_earlier_format_to_continue_bit_for_bit(int format) {
  const std::string name = "checkpoint_format" + std::to_string(format);
  const std::filesystem::path dir =
      std::filesystem::path(SCREENDEM_SOURCE_DIR) / "tests" / "configs" / name;
  const std::string config = (dir / "pile.toml").string();
  const auto whole = fresh_output_dir(name + "_whole"),
             resumed = fresh_output_dir(name + "_resumed");
  auto r = run_screendem({"run", config, "--out", whole.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_screendem({"run", config, "--out", resumed.string(), "--quiet", "--restart",
                     (dir / "checkpoint.h5").string()});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(digest(resumed), digest(whole));
  EXPECT_EQ(file_text(resumed / "final_state.csv"), file_text(whole / "final_state.csv"));
}

// Format 3 was written by 98ebcef, before the predicted velocities left the particle rows.
TEST(Restart, AnEarlierFormatContinuesBitForBit) {
  expect_the_earlier_format_to_continue_bit_for_bit(3);
}

// Format 4 was written by bebae15, before the inverse mass and the wall damping left the particle
// rows: the pile's spheres touch its five walls, whose dashpot is now computed from the view's
// mass instead of read from the row.
TEST(Restart, AFormat4CheckpointContinuesBitForBit) {
  expect_the_earlier_format_to_continue_bit_for_bit(4);
}

// Format 5 was written by f453388, before the contact-edge corrections left the particle rows.
TEST(Restart, AFormat5CheckpointContinuesBitForBit) {
  expect_the_earlier_format_to_continue_bit_for_bit(5);
}

// The bytes of the checkpoint's dataset `name` (every dataset of a checkpoint is one-dimensional).
std::vector<std::uint8_t> dataset_bytes(const std::filesystem::path& path, const char* name) {
  Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose, "open");
  Hdf5Handle set(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose, "open a dataset");
  Hdf5Handle space(H5Dget_space(set), H5Sclose, "get a dataspace");
  std::vector<std::uint8_t> bytes(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (H5Dread(set, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data()) < 0)
    throw std::runtime_error("HDF5: cannot read a dataset");
  return bytes;
}

// Replaces the checkpoint's dataset `name` by `values` (of HDF5 type `type`): a crafted checkpoint.
template <class T>
void rewrite_dataset(const std::filesystem::path& path, const char* name, hid_t type,
                     const std::vector<T>& values) {
  Hdf5Handle file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "open");
  if (H5Ldelete(file, name, H5P_DEFAULT) < 0) throw std::runtime_error("HDF5: cannot delete");
  const hsize_t size = values.size();
  Hdf5Handle space(H5Screate_simple(1, &size, nullptr), H5Sclose, "make a dataspace");
  Hdf5Handle set(H5Dcreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT),
                 H5Dclose, "create a dataset");
  if (H5Dwrite(set, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()) < 0)
    throw std::runtime_error("HDF5: cannot write a dataset");
}

// The format 3 checkpoint of AnEarlierFormatContinuesBitForBit, made unreadable two ways: a format
// number this version does not read, and particle rows that do not divide into the particle count
// (the conversion of formats 2 and 3 cuts each row).
TEST(Restart, CheckpointsOfAnotherFormatOrWithUnevenRowsAreRefused) {
  const std::filesystem::path dir =
      std::filesystem::path(SCREENDEM_SOURCE_DIR) / "tests" / "configs" / "checkpoint_format3";
  const std::string config = (dir / "pile.toml").string();
  const auto crafted = fresh_output_dir("format_refused");
  auto refused = [&](const std::filesystem::path& checkpoint, const std::string& reason) {
    const auto r = run_screendem({"run", config, "--out", (crafted / "out").string(), "--quiet",
                                  "--restart", checkpoint.string()});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("--restart"), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(checkpoint.filename().string() + ": " + reason), std::string::npos)
        << r.output;
  };
  for (const std::int64_t format : {1, 7}) {
    const auto checkpoint = crafted / ("format" + std::to_string(format) + ".h5");
    std::filesystem::copy_file(dir / "checkpoint.h5", checkpoint);
    rewrite_dataset(checkpoint, "format", H5T_NATIVE_INT64, std::vector<std::int64_t>{format});
    refused(checkpoint, "its format is not one this version reads (formats 2 to 6)");
  }
  const auto uneven = crafted / "uneven_rows.h5";
  std::filesystem::copy_file(dir / "checkpoint.h5", uneven);
  auto particles = dataset_bytes(uneven, "particles");
  ASSERT_GT(particles.size(), 1000u);
  particles.pop_back();
  rewrite_dataset(uneven, "particles", H5T_NATIVE_UINT8, particles);
  refused(uneven, "its particles are damaged");
}

TEST(Restart, ForeignAndDamagedCheckpointsAreRefused) {
  const auto first = run("refuse_first", {"--end-time", "0.1"});
  const auto checkpoint = first / "checkpoint.h5";
  // another contact law
  auto r = run_screendem({"run", config_path(section), "--out",
                          fresh_output_dir("refuse_foreign").string(), "--set",
                          "contact.friction=0.3", "--restart", checkpoint.string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("contact.friction = 0.2999"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0.5 in the checkpoint"), std::string::npos) << r.output;
  // another deck
  r = run_screendem({"run", config_path(section), "--out", fresh_output_dir("refuse_deck").string(),
                     "--set", "screen.wire_shape=\"square\"", "--restart", checkpoint.string()});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("screen.wire_shape = 'square' here, 'round' in the checkpoint"),
            std::string::npos)
      << r.output;
  // truncated
  const auto dir = fresh_output_dir("refuse_damaged");
  const std::string bytes = file_text(checkpoint);
  std::ofstream(dir / "truncated.h5", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  std::ofstream(dir / "garbage.h5", std::ios::binary) << std::string(4096, 'x');
  for (const char* name : {"truncated.h5", "garbage.h5", "missing.h5"}) {
    r = run_screendem({"run", config_path(section), "--out", (dir / "out").string(), "--restart",
                       (dir / name).string()});
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_NE(r.output.find("--restart"), std::string::npos) << r.output;
  }
}

}  // namespace
}  // namespace screendem::testing
