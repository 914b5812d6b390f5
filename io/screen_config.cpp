#include "io/screen_config.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "solver/geometry/deck_stack.hpp"

namespace screendem {
namespace {

const auto positive = [](double v) { return v > 0.0 && std::isfinite(v); };
constexpr std::int64_t max_size_bins = 200;
const auto non_negative = [](double v) { return v >= 0.0 && std::isfinite(v); };

// Room around the deck: thrown or falling particles stay inside the cells' box.
// below: how far the lowest deck reaches under the top deck (a rocking moves it farthest)
double deck_margin(const Scene& s, double below) {
  double largest = 0.0;
  if (s.feed)
    for (const auto& c : s.feed->classes) largest = std::max(largest, c.largest);
  return std::max(0.05, 2.0 * (largest + s.screen->motion_reach(below)));
}

constexpr double degree = std::numbers::pi / 180.0;

int read_sense(TomlReader& v) {
  return v.choice("sense", "with_flow", {"with_flow", "against_flow"},
                  "(the deck moves toward the discharge, or back, at the top of its path)") == 0
             ? 1
             : -1;
}

// [screen.vibration]: the deck's stroke in the deck frame, by a named shortcut or as harmonics.
void read_vibration(TomlReader& v, ScreenSpec& d) {
  const std::size_t kind =
      v.choice("motion", "linear", {"linear", "circular", "elliptical", "harmonics"});
  d.motion_kind = std::array{"linear", "circular", "elliptical", "harmonics"}[kind];
  if (kind == 0) {  // today's keys: A sin(2 pi f t) (cos beta, 0, sin beta)
    const double amplitude = v.number("amplitude", 0.0, non_negative, ">= 0 m (half stroke)");
    const double frequency = v.number("frequency", 0.0, non_negative, ">= 0 Hz");
    const double angle =
        v.number(
            "stroke_angle_deg", 45.0, [](double b) { return b >= 0.0 && b <= 90.0; },
            "0 <= degrees <= 90 (from the deck, toward the discharge and up)") *
        std::numbers::pi / 180.0;
    d.motion =
        HarmonicMotion::linear(amplitude, frequency, {std::cos(angle), 0.0, std::sin(angle)});
  } else if (kind == 1) {
    const double radius = v.number("radius", std::nullopt, positive, "> 0 m (of the circle)");
    const double frequency = v.number("frequency", std::nullopt, positive, "> 0 Hz");
    d.motion = HarmonicMotion::circular(radius, frequency, read_sense(v));
  } else if (kind == 2) {
    const double major = v.number("major", std::nullopt, positive, "> 0 m (half-axis)");
    const double minor = v.number(
        "minor", std::nullopt, [&](double b) { return b >= 0.0 && b <= major; },
        fmt::format("0 <= m <= major = {:g} (half-axis; 0 is the linear stroke)", major));
    const double angle = v.number(
        "angle_deg", std::nullopt, [](double a) { return a >= 0.0 && a < 180.0; },
        "0 <= degrees < 180 (of the major axis, from the deck toward the discharge and up)");
    const double frequency = v.number("frequency", std::nullopt, positive, "> 0 Hz");
    d.motion = HarmonicMotion::elliptical(major, minor, angle * degree, frequency, read_sense(v));
  } else {
    toml::array* list = v.array_of_tables("harmonics");
    if (!list || list->empty())
      v.fail("harmonics",
             "motion = \"harmonics\" needs at least one [[screen.vibration.harmonics]] (axis, "
             "amplitude, frequency, phase_deg)");
    for (auto& node : *list) {
      TomlReader h(*node.as_table(), "screen.vibration.harmonics", v.file());
      Harmonic k;
      const std::size_t axis = h.choice("axis", std::nullopt, {"x", "y", "z"},
                                        "(of the deck frame: along, across, normal to the deck)");
      k.direction = Eigen::Vector3d::Unit(static_cast<Eigen::Index>(axis));
      k.amplitude = h.number("amplitude", std::nullopt, non_negative, ">= 0 m");
      k.frequency = h.number("frequency", std::nullopt, positive, "> 0 Hz");
      k.phase = h.number(
                    "phase_deg", 0.0, [](double p) { return std::isfinite(p); }, "finite degrees") *
                degree;
      d.motion.harmonics.push_back(k);
      h.finish();
    }
  }
}

// [screen.vibration.rocking]: a rotation of the deck about a y-parallel axis through the pivot
// (x, z of the deck frame at rest), on top of the stroke; its frequency is the stroke's by default
// where the stroke has one.
void read_rocking(TomlReader& k, ScreenSpec& d) {
  Rocking& r = d.rocking;
  r.amplitude = k.number(
                    "angle_deg", std::nullopt, [](double a) { return a > 0.0 && a <= 10.0; },
                    "0 < degrees <= 10 (the angle's amplitude; a positive angle turns the deck's "
                    "discharge end down)") *
                degree;
  const double stroke = d.motion.highest_frequency();
  const bool one_frequency = stroke > 0.0 && d.motion.lowest_frequency() == stroke;
  r.frequency =
      k.number("frequency", one_frequency ? std::optional(stroke) : std::nullopt, positive,
               "> 0 Hz; by default the stroke's, where the stroke moves at one frequency");
  r.phase = k.number(
                "phase_deg", 0.0, [](double p) { return std::isfinite(p); }, "finite degrees") *
            degree;
  r.pivot_x = k.number(
      "pivot_x", std::nullopt, [](double x) { return std::isfinite(x); },
      "finite m (the axis's x in the deck frame at rest, from the mesh's start)");
  r.pivot_z = k.number(
      "pivot_z", std::nullopt, [](double z) { return std::isfinite(z); },
      "finite m (the axis's height above the deck, normal to it; below it is negative)");
}

// A banana panel's default for one of its openings' keys: its deck's value (none for the deck).
std::optional<double> deck_default(const Openings* deck, double Openings::*key) {
  return deck ? std::optional(deck->*key) : std::nullopt;
}

// The wire meshes: wire diameter and shape, and the aperture or the pitch; a banana panel's keys
// default to its deck's (deck), the deck's are required.
void read_wires(TomlReader& r, Openings& o, const Openings* deck = nullptr) {
  o.wire_diameter =
      r.number("wire_diameter", deck_default(deck, &Openings::wire_diameter), positive, "> 0 m");
  // the mesh is given by its clear aperture, or by its pitch (aperture = pitch - wire diameter)
  std::optional<double> pitch_given;
  if (r.has("pitch")) {
    pitch_given = r.number("pitch", std::nullopt, positive, "> 0 m (aperture + wire_diameter)");
    if (o.wire_diameter >= *pitch_given)
      r.fail(r.has("wire_diameter") ? "wire_diameter" : "pitch",
             fmt::format("is {:g} m, thicker than the pitch {:g} m; allowed: less than the pitch",
                         o.wire_diameter, *pitch_given));
  }
  o.aperture = r.number("aperture",
                        pitch_given ? std::optional(*pitch_given - o.wire_diameter)
                                    : deck_default(deck, &Openings::aperture),
                        positive, "> 0 m (clear opening)");
  if (pitch_given && std::fabs(o.aperture + o.wire_diameter - *pitch_given) > 1e-9 * *pitch_given)
    r.fail("pitch", fmt::format("is {:g} m, but aperture + wire_diameter = {:g} m; give two of the "
                                "three",
                                *pitch_given, o.aperture + o.wire_diameter));
  const bool square_by_default = deck && deck->wire_shape == WireShape::square;
  o.wire_shape =
      r.choice("wire_shape", square_by_default ? "square" : "round", {"round", "square"}) == 0
          ? WireShape::round
          : WireShape::square;
}

// A slotted panel's openings: slots of aperture x slot_length between side and cross bars (a
// banana panel's keys default to its deck's, the deck's are required).
void read_slots(TomlReader& r, Openings& o, const Openings* deck = nullptr) {
  o.wire_diameter = 0.0;
  o.aperture = r.number("aperture", deck_default(deck, &Openings::aperture), positive,
                        "> 0 m (the slots' clear width)");
  o.slot_length = r.number(
      "slot_length", deck_default(deck, &Openings::slot_length),
      [&](double l) { return l >= o.aperture && std::isfinite(l); },
      fmt::format(">= aperture = {:g} m (the slots' clear length)", o.aperture));
  o.side_bar = r.number("side_bar", deck_default(deck, &Openings::side_bar), positive,
                        "> 0 m (the bar between slots side by side)");
  o.cross_bar = r.number("cross_bar", deck_default(deck, &Openings::cross_bar), positive,
                         "> 0 m (the bar between slots end to end)");
}

// A slotted panel: its slots, the panel's thickness, and which way the slots run.
void read_panel(TomlReader& r, ScreenSpec& d) {
  read_slots(r, d);
  d.thickness = r.number("thickness", std::nullopt, positive, "> 0 m (of the panel)");
  d.slots_along_flow = r.choice("slots", "along_flow", {"along_flow", "across_flow"},
                                "(the slots' length along the deck, or across it)") == 0;
}

// A banana panel's own openings, if it gives any of its deck's mesh keys (the others are the
// deck's); the keys of the deck alone, or of another kind of mesh, are refused by name.
std::optional<Openings> read_panel_openings(TomlReader& p, const ScreenSpec& d) {
  const std::string allowed = d.panel() ? "aperture, slot_length, side_bar, cross_bar"
                                        : "aperture, wire_diameter, pitch, wire_shape";
  for (const char* key : {"mesh", "thickness", "slots"})
    if (p.has(key))
      p.fail(key, fmt::format("is the deck's, the same on every panel; a panel may give its own "
                              "{}",
                              allowed));
  const auto& others = d.panel() ? std::vector<const char*>{"wire_diameter", "pitch", "wire_shape"}
                                 : std::vector<const char*>{"slot_length", "side_bar", "cross_bar"};
  for (const char* key : others)
    if (p.has(key))
      p.fail(key, fmt::format("is not a key of this deck's mesh ({}); a panel may give its own {}",
                              d.panel() ? "a slotted panel" : "wires", allowed));
  bool own = false;
  for (const char* key :
       {"aperture", "wire_diameter", "pitch", "wire_shape", "slot_length", "side_bar", "cross_bar"})
    own |= p.has(key);
  if (!own) return std::nullopt;
  Openings o;
  if (d.panel())
    read_slots(p, o, &d);
  else
    read_wires(p, o, &d);
  return o;
}

// [[screen.panels]] (or [[decks.panels]]): a banana deck's panels, each with its length and
// inclination and, if it gives them, its own openings; the deck's length is their sum and its
// frame the first one's. The deck's mesh is read before.
void read_panels(TomlReader& r, toml::array& list, ScreenSpec& d) {
  constexpr std::size_t most = 8;
  const std::string table = r.name() + ".panels";
  if (list.size() > most)
    r.fail("panels", fmt::format("has {} panels; allowed: 1 to {}", list.size(), most));
  for (const char* key : {"length", "inclination_deg"})
    if (r.has(key))
      r.fail(key, fmt::format("is given by [[{}]] (the sum of their lengths, the first one's "
                              "inclination); give the panels or the one flat deck",
                              table));
  d.length = 0.0;
  for (auto& node : list) {
    TomlReader p(*node.as_table(), table, r.file());
    PanelSpec panel;
    panel.length = p.number("length", std::nullopt, positive, "> 0 m (along the deck)");
    panel.inclination_deg = p.number(
        "inclination_deg", std::nullopt, [](double a) { return a >= 0.0 && a < 60.0; },
        "0 <= degrees < 60 (sloping down toward the discharge)");
    // each joint a valley: the rule that gives a point to one panel (DeckPath::panel_of) holds
    if (!d.panels.empty() && panel.inclination_deg > d.panels.back().inclination_deg)
      p.fail("inclination_deg",
             fmt::format("is {:g} deg, steeper than the panel before ({:g} deg); allowed: at most "
                         "that (a banana deck gets flatter toward the discharge)",
                         panel.inclination_deg, d.panels.back().inclination_deg));
    panel.openings = read_panel_openings(p, d);
    p.finish();
    d.length += panel.length;
    d.panels.push_back(panel);
  }
  d.inclination_deg = d.panels.front().inclination_deg;
}

// A deck's own keys, in [screen] or a [[decks]] entry: its mesh and openings, its length or
// panels (each may have openings of its own), its inclination (by default default_inclination).
void read_deck(TomlReader& r, ScreenSpec& d, double default_inclination) {
  constexpr std::array meshes{MeshKind::square, MeshKind::slots, MeshKind::slotted};
  d.mesh = meshes[r.choice("mesh", "square", {"square", "slots", "slotted"},
                           "(wires both ways, wires along the deck only, or a slotted panel)")];
  if (d.panel())
    read_panel(r, d);
  else
    read_wires(r, d);
  d.panels.clear();
  toml::array* panels = r.array_of_tables("panels");
  if (panels && !panels->empty())
    read_panels(r, *panels, d);
  else
    d.length = r.number("length", std::nullopt, positive, "> 0 m (mesh from x = 0 to x = length)");
  if (d.panels.empty())
    d.inclination_deg = r.number(
        "inclination_deg", default_inclination, [](double a) { return a >= 0.0 && a < 60.0; },
        "0 <= degrees < 60 (sloping down toward the discharge)");
  const std::string along = d.panel() ? "a slot and a bar along x" : "aperture + wire_diameter";
  if (d.panels.empty() && d.length < d.pitch_x())
    r.fail("length", fmt::format("is {:g} m, shorter than one pitch ({} = {:g} m)", d.length, along,
                                 d.pitch_x()));
  for (std::size_t k = 0; k < d.panels.size(); ++k) {
    const double pitch = d.of_panel(k).pitch_x();
    if (d.panels[k].length < pitch)
      TomlReader(*panels->get(k)->as_table(), r.name() + ".panels", r.file())
          .fail("length", fmt::format("is {:g} m, shorter than one pitch ({} = {:g} m)",
                                      d.panels[k].length, along, pitch));
  }
}

// The deck's openings across against the machine's width (named at key of r).
void check_width(TomlReader& r, const char* key, const ScreenSpec& d) {
  const double pitch_y = d.pitch_y();
  const std::string across = d.panel() ? "a slot and a bar across" : "aperture + wire_diameter";
  const std::string width = std::string(key) == "width" ? "is" : "the width is";
  if (d.periodic_width) {
    const double pitches = d.width / pitch_y;
    if (std::fabs(pitches - std::round(pitches)) > 1e-6 * std::max(1.0, pitches) ||
        std::round(pitches) < 1.0)
      r.fail(key, fmt::format("{} {:g} m = {:.4g} pitches; a periodic width must be a whole "
                              "number of pitches ({} = {:g} m), e.g. {:g} or {:g} m",
                              width, d.width, pitches, across, pitch_y,
                              std::max(1.0, std::floor(pitches)) * pitch_y,
                              std::ceil(pitches) * pitch_y));
  }
  // with side walls at y = 0 and W, an opening wider than the deck has no wire along x inside it
  if (!d.periodic_width && d.width < pitch_y)
    r.fail(key, fmt::format("{} {:g} m, narrower than one pitch ({} = {:g} m) between the side "
                            "walls; allowed: at least one pitch",
                            width, d.width, across, pitch_y));
}

// The openings of the deck (named at key of r) and of each banana panel with its own (named at
// the panel's first mesh key) against the machine's width.
void check_widths(TomlReader& r, const char* key, const ScreenSpec& d) {
  check_width(r, key, d);
  toml::array* panels = r.array_of_tables("panels");
  for (std::size_t k = 0; k < d.panels.size(); ++k) {
    if (!d.panels[k].openings) continue;
    TomlReader p(*panels->get(k)->as_table(), r.name() + ".panels", r.file());
    for (const char* own : {"aperture", "pitch", "wire_diameter", "slot_length", "side_bar",
                            "cross_bar", "wire_shape"})
      if (p.has(own)) {
        check_width(p, own, d.of_panel(k));
        break;
      }
  }
}

}  // namespace

void read_screen(TomlReader& r, Scene& s) {
  ScreenSpec d;
  read_deck(r, d, 0.0);
  d.width = r.number("width", std::nullopt, positive, "> 0 m");
  d.periodic_width = r.boolean("periodic_width", true);
  d.feed_length =
      r.number("feed_length", 0.1, non_negative, ">= 0 m (solid plate before the mesh)");
  check_widths(r, "width", d);
  d.height = r.number("height", 0.25, positive, "> 0 m (top of the domain above the deck)");
  d.material = material_index(s, r, s.wall_material);  // of its mesh, plate and walls
  {
    TomlReader v(r.table("vibration"), "screen.vibration", r.file());
    read_vibration(v, d);
    if (v.has("rocking")) {
      TomlReader k(v.table("rocking"), "screen.vibration.rocking", v.file());
      read_rocking(k, d);
      k.finish();
    }
    v.finish();
  }
  r.finish();
  s.screen = d;
}

namespace {

// [[feed.size_classes]]: discrete classes, each one diameter.
std::vector<SizeClass> read_size_classes(TomlReader& r, Scene& s) {
  toml::array* classes = r.array_of_tables("size_classes");
  if (!classes || classes->empty())
    r.fail("size_classes",
           "at least one [[feed.size_classes]] (diameter, mass_fraction) or a "
           "[feed.distribution] is required");
  std::vector<SizeClass> list;
  double total = 0.0;
  toml::table* last_class = nullptr;
  for (auto& node : *classes) {
    last_class = node.as_table();
    TomlReader c(*node.as_table(), "feed.size_classes", r.file());
    SizeClass k;
    k.diameter = c.number("diameter", std::nullopt, positive,
                          "> 0 m (a clump's volume-equivalent diameter)");
    k.smallest = k.largest = k.diameter;
    k.mass_fraction = c.number(
        "mass_fraction", std::nullopt, [](double v) { return v > 0.0 && v <= 1.0; }, "0 < f <= 1");
    if (c.has("shape")) k.shape = shape_index(s, c);
    for (const auto& other : list)
      if (other.diameter == k.diameter)
        c.fail("diameter", fmt::format("{:g} m is given twice", k.diameter));
    total += k.mass_fraction;
    list.push_back(k);
    c.finish();
  }
  if (std::fabs(total - 1.0) > 1e-6)
    TomlReader(*last_class, "feed.size_classes", r.file())
        .fail("mass_fraction",
              fmt::format("the mass fractions sum to {:.6g}; they must sum to 1", total));
  return list;
}

// [feed.distribution]: a sieve table, Rosin-Rammler or log-normal by mass, truncated.
SizeDistribution read_distribution(TomlReader& r) {
  using Kind = SizeDistribution::Kind;
  SizeDistribution d;
  d.kind = static_cast<Kind>(r.choice("kind", std::nullopt,
                                      {"sieve_table", "rosin_rammler", "log_normal"},
                                      "(a measured sieve analysis, or a law by mass)"));
  if (d.kind == Kind::sieve_table) {
    toml::array* rows = r.table_array_of_arrays("table");
    const std::string what =
        "each row is [opening m, cumulative mass fraction passing 0..1], openings increasing, "
        "passing not decreasing from 0 (the smallest particle) to 1 (the largest)";
    for (auto& row : *rows) {
      auto fail_row = [&](const std::string& message) {
        throw ConfigError(r.where(row) + "feed.distribution.table: " + message + "; " + what);
      };
      const auto* a = row.as_array();
      if (!a || a->size() != 2) fail_row("a row is not two numbers");
      const auto size = a->get(0)->value<double>(), passing = a->get(1)->value<double>();
      if (!size || !passing || !std::isfinite(*size) || !std::isfinite(*passing))
        fail_row("a row is not two numbers");
      if (!(*size > 0.0)) fail_row(fmt::format("opening {:g} m is not > 0", *size));
      if (*passing < 0.0 || *passing > 1.0)
        fail_row(fmt::format("passing {:g} is not a fraction 0..1", *passing));
      if (!d.table.empty() && !(*size > d.table.back()[0]))
        fail_row(
            fmt::format("opening {:g} m does not follow {:g} m upward", *size, d.table.back()[0]));
      if (!d.table.empty() && *passing < d.table.back()[1])
        fail_row(
            fmt::format("passing {:g} at {:g} m is below {:g} at the smaller {:g} m: not "
                        "monotone",
                        *passing, *size, d.table.back()[1], d.table.back()[0]));
      if (d.table.empty() && *passing != 0.0)
        fail_row(fmt::format("the first row passes {:g}; the smallest opening passes 0", *passing));
      d.table.push_back({*size, *passing});
    }
    if (d.table.size() < 2) r.fail("table", "needs at least two rows; " + what);
    if (std::fabs(d.table.back()[1] - 1.0) > 1e-9)
      throw ConfigError(r.where(rows->back()) +
                        fmt::format("feed.distribution.table: the last row passes {:g}; the table "
                                    "must reach 1 (100 % passing at the largest opening)",
                                    d.table.back()[1]));
    d.table.back()[1] = 1.0;
    d.smallest = d.table.front()[0], d.largest = d.table.back()[0];
    return d;
  }
  if (d.kind == Kind::rosin_rammler) {
    d.size = r.number("d63", std::nullopt, positive, "> 0 m (63.2 % passing)");
    d.spread = r.number("uniformity", std::nullopt, positive, "> 0 (the exponent n)");
  } else {
    d.size = r.number("d50", std::nullopt, positive, "> 0 m (the median by mass)");
    d.spread = r.number("sigma", std::nullopt, positive, "> 0 (the standard deviation of ln d)");
  }
  d.smallest = r.number("smallest", std::nullopt, positive, "> 0 m (no particle below it)");
  d.largest = r.number(
      "largest", std::nullopt, [&](double v) { return v > d.smallest && std::isfinite(v); },
      fmt::format("> smallest = {:g} m (no particle above it)", d.smallest));
  return d;
}

}  // namespace

// The classes a distribution is fed in: one per size bin.
std::vector<SizeClass> bin_classes(const SizeDistribution& distribution, int count) {
  std::vector<SizeClass> classes;
  for (const SizeBin& b : size_bins(distribution, count)) {
    SizeClass k;
    k.diameter = bin_diameter(b.smallest, b.largest);
    k.mass_fraction = b.mass_fraction;
    k.smallest = b.smallest, k.largest = b.largest;
    classes.push_back(k);
  }
  return classes;
}

void read_feed(TomlReader& r, Scene& s) {
  const ScreenSpec& d = *s.screen;
  FeedSpec f;
  f.mass_flow_rate = r.number("mass_flow_rate", std::nullopt, positive, "> 0 kg/s (whole width)");
  const double upstream = d.feed_length + d.length;
  f.inlet_length = r.number(
      "inlet_length", std::min(0.1, upstream), [&](double v) { return v > 0.0 && v <= upstream; },
      fmt::format("0 < m <= feed_length + length = {:g}", upstream));
  f.drop_height = r.number("drop_height", 0.05, positive, "> 0 m (centres above the deck)");
  f.inlet_velocity = r.vector3("inlet_velocity", Eigen::Vector3d::Zero());
  if (!f.inlet_velocity.allFinite()) r.fail("inlet_velocity", "must be finite");
  f.random_velocity = r.number("random_velocity", 0.01, non_negative, ">= 0 m/s");
  f.material = material_index(s, r, 0);
  if (r.has("distribution")) {
    if (r.has("size_classes"))
      r.fail("distribution",
             "and [[feed.size_classes]] both given; allowed: one of them (a size distribution, or "
             "discrete classes)");
    TomlReader t(r.table("distribution"), "feed.distribution", r.file());
    f.distribution = read_distribution(t);
    t.finish();
    f.classes = bin_classes(*f.distribution, 0);
  } else {
    f.classes = read_size_classes(r, s);
  }
  double largest = 0.0;
  for (const SizeClass& c : f.classes) largest = std::max(largest, c.largest);
  std::sort(f.classes.begin(), f.classes.end(),
            [](const SizeClass& a, const SizeClass& b) { return a.diameter < b.diameter; });
  if (f.inlet_length < largest)
    r.fail("inlet_length", fmt::format("is {:g} m, shorter than the largest diameter {:g} m",
                                       f.inlet_length, largest));
  if (d.periodic_width ? d.width < largest : d.width < 1.01 * largest)
    r.fail(f.distribution ? "distribution" : "size_classes",
           fmt::format("the largest diameter {:g} m does not fit in the width "
                       "{:g} m",
                       largest, d.width));
  const double lowest = 0.5 * largest + d.highest_top() + d.motion_reach();
  if (f.drop_height <= lowest || f.drop_height + 1.5 * largest >= d.height)
    r.fail("drop_height",
           fmt::format("is {:g} m; the largest sphere must start clear of the vibrating deck and "
                       "below the domain top (centres enter up to one diameter higher): {:g} m < "
                       "drop_height < screen.height - 1.5 diameters = {:g} m",
                       f.drop_height, lowest, d.height - 1.5 * largest));
  r.finish();
  s.feed = f;
}

void read_lower_decks(TomlReader& top, toml::array& list, Scene& s) {
  constexpr std::size_t most = Scene::most_lower_decks;
  if (list.empty()) return;
  if (list.size() > most)
    top.fail("decks", fmt::format("has {} decks; allowed: 1 to {} below the top one ([screen]'s), "
                                  "2 to {} decks in all",
                                  list.size(), most, most + 1));
  // the largest feed particle's size: a sphere's diameter, a clump's twice its reach
  double largest = 0.0;
  if (s.feed)
    for (const SizeClass& c : s.feed->classes) {
      largest = std::max(largest, c.largest);
      if (c.shape >= 0)
        for (const MemberSphere& m : scaled_to(s.shapes[c.shape], c.diameter).members)
          largest = std::max(largest, 2.0 * (m.centre.norm() + m.radius));
    }
  const ScreenSpec& machine = *s.screen;
  const double room = 2.0 * largest + 2.0 * machine.motion.reach();
  std::vector<ScreenSpec> decks{machine};
  for (auto& node : list) {
    TomlReader r(*node.as_table(), "decks", top.file());
    ScreenSpec d = machine;  // the width, the feed plate and the stroke are the machine's
    d.spacing = r.number("spacing", std::nullopt, positive,
                         "> 0 m (from the feed end of the deck above, normal to the top deck)");
    read_deck(r, d, decks.back().inclination_deg);
    d.material = material_index(s, r, machine.material);
    check_widths(r, d.panel() ? "slot_length" : "aperture", d);
    r.finish();
    decks.push_back(d);
    const std::vector<DeckPath> paths =
        deck_paths(machine, std::vector<ScreenSpec>(decks.begin() + 1, decks.end()));
    const DeckPath &upper = paths[paths.size() - 2], &lower = paths.back();
    const ScreenSpec& above = decks[decks.size() - 2];
    const std::size_t k = decks.size();  // this deck's number, from 1 at the top
    // what passes the deck above anywhere must land on this one
    if (lower.x_end() < upper.x_end() - 1e-9)
      r.fail("length", fmt::format("deck {} ends {:g} m along the top deck's frame, before deck {} "
                                   "above it ({:g} m): what passes that deck near its end would "
                                   "miss this one; allowed: at least as long along the deck",
                                   k, lower.x_end(), k - 1, upper.x_end()));
    const DeckGap gap =
        narrowest_gap(upper, above.largest_depth() - above.highest_top(), lower, d.highest_top());
    if (gap.gap < room)
      r.fail("spacing",
             fmt::format(
                 "leaves {:.4g} m between deck {} and deck {} at x = {:g} m (the decks "
                 "intersect where it is below 0); allowed: at least two of the largest "
                 "feed particle's size and two stroke reaches, {:.4g} m (a particle on the lower "
                 "deck and one thrown above it, with the deck's travel)",
                 gap.gap, k - 1, k, gap.x, room));
  }
  s.lower_decks.assign(decks.begin() + 1, decks.end());
}

void read_analysis(TomlReader& r, Scene& s) {
  AnalysisSpec a;
  const std::int64_t bins = r.integer("bins", 0, 0);
  if (bins > 1'000'000)
    r.fail("bins", fmt::format("is {}; allowed: 0 (one per pitch) to 1000000", bins));
  a.bins = static_cast<int>(bins);
  a.interval = static_cast<int>(r.integer("interval", 100, 1));
  a.steady_from = r.number_or_auto("steady_state", non_negative, "a start time >= 0 s");
  // a window that starts at or after the end would be empty (and was reported steady)
  if (a.steady_from && *a.steady_from >= s.end_time && s.end_time > 0.0)
    r.fail("steady_state",
           fmt::format("{:g} s is not before simulation.end_time = {:g} s; allowed: a start time "
                       "before the end, or \"auto\"",
                       *a.steady_from, s.end_time));
  a.block_duration = r.number("block_duration", 1.0, positive, "> 0 s");
  a.fit = r.boolean("fit", false);
  if (r.has("size_bins")) {
    if (!s.feed || !s.feed->distribution)
      r.fail("size_bins",
             "bins a [feed.distribution]; this feed has discrete [[feed.size_classes]], which are "
             "its classes");
    const std::int64_t size_bins = r.integer("size_bins", 0, 1);
    if (size_bins > max_size_bins)
      r.fail("size_bins", fmt::format("is {}; allowed: 1 to {} bins", size_bins, max_size_bins));
    a.size_bins = static_cast<int>(size_bins);
    s.feed->classes = bin_classes(*s.feed->distribution, a.size_bins);
  }
  r.finish();
  s.analysis = a;
}

void derive_screen_domain(Scene& s) {
  const ScreenSpec& d = *s.screen;
  // a banana deck's later panels rise (or fall) in the first one's frame; a multi-deck screen's
  // lower decks lie below
  const std::vector<DeckPath> paths = deck_paths(d, s.lower_decks);
  double x_end = 0.0, lowest = 0.0;
  for (std::size_t k = 0; k < paths.size(); ++k) {
    x_end = std::max(x_end, paths[k].x_end());
    lowest = std::min(lowest, paths[k].lowest_z() - s.deck(k).largest_depth());
  }
  const double margin = deck_margin(s, -lowest);
  s.domain_lower = {-d.feed_length - margin, 0.0, lowest - margin};
  s.domain_upper = {x_end + margin, d.width, paths[0].highest_z() + d.height};
  s.periodic = {false, d.periodic_width, false};
}

}  // namespace screendem
