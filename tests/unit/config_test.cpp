// Bad input gives "file:line:column: message" and exit code 2 (DESIGN.md §4), through the program.

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "screendem_process.hpp"

namespace screendem::testing {
namespace {

std::string config_text(const std::string& config) {
  std::ifstream in(config_path(config));
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes the config (N3.toml unless named) with `from` replaced by `to`; returns the path and the
// 1-based line of the change.
std::pair<std::string, int> variant_of(const std::string& name, const std::string& from,
                                       const std::string& to,
                                       const std::string& config = "validation/N3.toml") {
  std::string text = config_text(config);
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const int line =
      1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  const auto dir = fresh_output_dir("config_" + name);
  const std::string path = (dir / "scene.toml").string();
  std::ofstream(path) << text;
  return {path, line};
}

void expect_refused(const std::string& name, const std::string& from, const std::string& to,
                    const std::string& message, const std::string& config = "validation/N3.toml") {
  const auto [path, line] = variant_of(name, from, to, config);
  for (std::string command : {"check", "run"}) {
    std::vector<std::string> args{command, path};
    if (command == "run")
      args.insert(args.end(), {"--out", fresh_output_dir("config_out_" + name).string()});
    const auto r = run_screendem(args);
    SCOPED_TRACE(fmt::format("{} {}", command, name));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(fmt::format("{}:{}:", path, line)), std::string::npos)
        << "no file:line in: " << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  }
}

TEST(Config, UnknownKeyIsAnError) {
  expect_refused("unknown", "friction = 0.0", "fricton = 0.0",
                 "contact.fricton: unknown key in [contact]");
}

TEST(Config, WrongTypeIsAnError) {
  expect_refused("type", "normal_stiffness = 1.0e6", "normal_stiffness = \"stiff\"",
                 "contact.normal_stiffness: must be a number (> 0 N/m)");
}

TEST(Config, NegativeStiffnessIsAnError) {
  expect_refused("stiffness", "normal_stiffness = 1.0e6", "normal_stiffness = -1.0e6",
                 "contact.normal_stiffness: is -1e+06; allowed: > 0 N/m");
}

TEST(Config, RestitutionOutsideZeroToOneIsAnError) {
  expect_refused("e_zero", "restitution = 0.6", "restitution = 0.0", "allowed: 0 < e <= 1");
  expect_refused("e_big", "restitution = 0.6", "restitution = 1.5", "allowed: 0 < e <= 1");
}

TEST(Config, NonPositiveRadiusIsAnError) {
  expect_refused("radius", "radius = 0.0025", "radius = 0.0",
                 "particles.radius: is 0; allowed: > 0 m");
}

TEST(Config, SyntaxErrorNamesItsPlace) {
  expect_refused("syntax", "restitution = 0.6", "restitution = = 0.6", "");
}

TEST(Config, UnknownSectionIsAnError) {
  expect_refused("section", "[domain]", "[domian]", "domian: unknown key");
}

TEST(Config, SetOverridesAreValidatedLikeTheFile) {
  auto r =
      run_screendem({"check", config_path("validation/N3.toml"), "--set", "contact.restitution=2"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("--set"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("contact.restitution: is 2; allowed: 0 < e <= 1"), std::string::npos)
      << r.output;
  r = run_screendem({"check", config_path("validation/N3.toml"), "--set", "contact.bogus=1"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("contact.bogus: unknown key"), std::string::npos) << r.output;
  r = run_screendem({"check", config_path("validation/N3.toml"), "--set", "no_equals_sign"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("expected KEY=VALUE"), std::string::npos) << r.output;
  r = run_screendem(
      {"check", config_path("validation/N3.toml"), "--set", "simulation.time_step=auto"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(Config, MissingFileAndBadCommandLineExit2) {
  auto r = run_screendem({"run", "/nonexistent/scene.toml"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/scene.toml"), std::string::npos) << r.output;
  r = run_screendem({"run", config_path("validation/N3.toml"), "--no-such-option"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run_screendem({"frobnicate"});
  EXPECT_EQ(r.exit_code, 2) << r.output;
  r = run_screendem({"--version"});
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("screendem 0."), std::string::npos) << r.output;
}

TEST(Config, EffectiveConfigurationIsWrittenWithDefaultsAndRerunsIdentically) {
  const auto out = fresh_output_dir("effective");
  auto r = run_screendem({"run", config_path("validation/N3.toml"), "--out", out.string(),
                          "--quiet", "--set", "contact.restitution=0.3"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto again = fresh_output_dir("effective_again");
  r = run_screendem({"run", (out / "config.toml").string(), "--out", again.string(), "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_json(out / "summary.json")["state_digest"],
            read_json(again / "summary.json")["state_digest"]);
}

TEST(ConfigErrors, ScreenGeometryAndFeedAreChecked) {
  const std::string screen = "validation/screen_section.toml";
  expect_refused("width_not_whole_pitches", "width = 0.03", "width = 0.031",
                 "a periodic width must be a whole number of pitches", screen);
  expect_refused("negative_aperture", "aperture = 0.006", "aperture = -0.006",
                 "screen.aperture: is -0.006; allowed: > 0 m", screen);
  expect_refused("fractions_not_one", "mass_fraction = 0.4", "mass_fraction = 0.5",
                 "the mass fractions sum to 1.1; they must sum to 1", screen);
  expect_refused("wire_thicker_than_pitch", "wire_diameter = 0.0015",
                 "wire_diameter = 0.008\npitch = 0.0075", "thicker than the pitch 0.0075 m",
                 screen);
  expect_refused("pitch_disagrees", "wire_diameter = 0.0015",
                 "pitch = 0.008\nwire_diameter = 0.0015",
                 "screen.pitch: is 0.008 m, but aperture + wire_diameter = 0.0075 m", screen);
  expect_refused("wire_shape", "wire_shape = \"round\"", "wire_shape = \"oval\"",
                 "allowed: \"round\" or \"square\"", screen);
  expect_refused("drop_height", "drop_height = 0.03", "drop_height = 0.003",
                 "feed.drop_height: is 0.003 m", screen);
  expect_refused("unknown_screen_key", "feed_length = 0.06", "feed_lenght = 0.06",
                 "screen.feed_lenght: unknown key", screen);
  expect_refused("domain_with_screen", "[screen]\n", "[domain]\nlower = [0, 0, 0]\n[screen]\n",
                 "a screen scene derives its domain from [screen]", screen);
}

TEST(ConfigErrors, TheDeckMotionIsChecked) {
  const std::string circular = "validation/V_circular.toml";
  expect_refused("motion_kind", "motion = \"circular\"", "motion = \"orbital\"",
                 "allowed: \"linear\", \"circular\", \"elliptical\" or \"harmonics\"", circular);
  // a linear key under a circular stroke is not silently ignored
  expect_refused("stroke_angle_in_circle", "radius = 0.003",
                 "stroke_angle_deg = 45.0\nradius = 0.003",
                 "screen.vibration.stroke_angle_deg: unknown key", circular);
  expect_refused("no_radius", "[screen.vibration]\nmotion = \"circular\"\nradius = 0.003\n",
                 "[screen.vibration]\nmotion = \"circular\"\n",
                 "screen.vibration.radius: is required", circular);
  expect_refused("sense", "sense = \"with_flow\"", "sense = \"clockwise\"",
                 "allowed: \"with_flow\" or \"against_flow\"", circular);
  const std::string ellipse = "validation/V_elliptical.toml";
  expect_refused("minor_above_major", "minor = 0.0015", "minor = 0.005",
                 "screen.vibration.minor: is 0.005; allowed: 0 <= m <= major = 0.004", ellipse);
  expect_refused("major_angle", "angle_deg = 45.0", "angle_deg = 180.0",
                 "screen.vibration.angle_deg: is 180; allowed: 0 <= degrees < 180", ellipse);
  expect_refused("no_harmonics", "[screen.vibration]\nmotion = \"elliptical\"",
                 "[screen.vibration]\nmotion = \"harmonics\"",
                 "needs at least one [[screen.vibration.harmonics]]", ellipse);
  expect_refused("harmonic_axis", "motion = \"elliptical\"\nmajor = 0.004\n",
                 "harmonics = [{ axis = \"w\", amplitude = 0.001, frequency = 15.0 }]\nmotion = "
                 "\"harmonics\"\n",
                 "allowed: \"x\", \"y\" or \"z\"", ellipse);
}

TEST(ConfigErrors, ASlottedPanelIsChecked) {
  const std::string panel = "validation/G_slotted.toml";
  expect_refused("slot_shorter_than_wide", "slot_length = 0.02", "slot_length = 0.006",
                 "screen.slot_length: is 0.006; allowed: >= aperture = 0.008 m", panel);
  expect_refused("wire_on_a_panel", "thickness = 0.004", "wire_diameter = 0.002\nthickness = 0.004",
                 "screen.wire_diameter: unknown key", panel);
  expect_refused("negative_side_bar", "side_bar = 0.004", "side_bar = -0.004",
                 "screen.side_bar: is -0.004; allowed: > 0 m", panel);
  expect_refused("slots_way", "thickness = 0.004", "slots = \"diagonal\"\nthickness = 0.004",
                 "allowed: \"along_flow\" or \"across_flow\"", panel);
  // the periodic width in pitches across: 12 mm along the flow, 24 mm across it
  expect_refused("panel_width", "width = 0.372               # 31 pitches across, periodic",
                 "width = 0.372\nslots = \"across_flow\"",
                 "a periodic width must be a whole number of pitches (a slot and a bar across = "
                 "0.024 m)",
                 panel);
}

TEST(ConfigErrors, ShapesAreChecked) {
  // [[shapes]] are read and their mass properties printed; a particle must name one of them
  const std::string shapes =
      "[[shapes]]\nname = \"d\"\nbuiltin = \"dimer\"\naspect = 2.0\n"
      "[[shapes]]\nname = \"own\"\nspheres = [[0.0, 0.0, 0.0, 1.0], [1.0, 0.0, 0.0, 0.5]]\n";
  const auto [path, line] = variant_of("shapes_ok", "[[particles]]", shapes + "[[particles]]");
  const auto ok = run_screendem({"check", path});
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  // two touching spheres: sieve / volume-equivalent diameter 2 / (2 cbrt 2) = 0.7937
  EXPECT_NE(
      ok.output.find("shape d                2 spheres; sieve / volume-equivalent diameter 0.79"),
      std::string::npos)
      << ok.output;
  // the message points at the offending key, two lines into the inserted [[shapes]] table
  for (const auto& [name, member, message] :
       {std::tuple{"shape_builtin", std::string("builtin = \"banana\""),
                   std::string("unknown built-in shape \"banana\"")},
        std::tuple{"shape_member", std::string("spheres = [[0.0, 0.0, 1.0]]"),
                   std::string("each member is [x, y, z, radius]")}}) {
    const auto [bad, at] = variant_of(name, "[[particles]]",
                                      "[[shapes]]\nname = \"x\"\n" + member + "\n[[particles]]");
    const auto r = run_screendem({"check", bad});
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(fmt::format("{}:{}:", bad, at + 2)), std::string::npos) << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << r.output;
  }
  expect_refused("shape_unknown", "radius = 0.0025", "shape = \"d\"",
                 "particles.shape: \"d\" is not one of the [[shapes]]");
}

}  // namespace
}  // namespace screendem::testing
