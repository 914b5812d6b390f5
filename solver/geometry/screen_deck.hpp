#pragma once
// The screen deck of PHYSICS.md §3 in the deck frame (x along the deck toward the discharge, y
// across, z normal): a solid feed plate before x = 0, a wire mesh between x = 0 and x = L, moving
// rigidly with the deck's stroke, a sum of harmonics in the deck frame (harmonic_motion.hpp; the
// linear stroke s(t) = A sin(2 pi f t) e_s with e_s = (cos beta, 0, sin beta) is one).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "solver/geometry/deck_path.hpp"
#include "solver/geometry/harmonic_motion.hpp"
#include "solver/geometry/rocking.hpp"

namespace screendem {

enum class WireShape { round, square };
// square: wires along x and along y; slots: wires along x only (a harp deck, and W1's two wires);
// slotted: a panel of thickness t with rectangular openings between bars (polyurethane panels)
enum class MeshKind { square, slots, slotted };

// A mesh's openings: its aperture and wires (a wire mesh), or its slots and bars (a slotted panel).
struct Openings {
  double aperture = 0.01;        // w, clear opening, m (a slotted panel: the slot's width)
  double wire_diameter = 0.002;  // d_w, m (0 for a slotted panel)
  WireShape wire_shape = WireShape::round;
  double slot_length = 0.0, side_bar = 0.0, cross_bar = 0.0;  // a slotted panel's
};

// One panel of a banana deck: its length along the deck and its inclination, and its own openings
// where they are not the deck's (of the deck's mesh kind; a slotted panel keeps the deck's
// thickness, so that the faces of panels join flush).
struct PanelSpec {
  double length = 0.0, inclination_deg = 0.0;
  std::optional<Openings> openings;
};

struct ScreenSpec : Openings {  // the deck's openings: every panel's that has none of its own
  double length = 1.0;          // L, mesh from x = 0 to x = L (a banana deck: its path length), m
  double width = 0.12;          // W, m
  double inclination_deg =
      0.0;  // alpha, deck sloping down toward the discharge (the first panel's)
  // a banana deck: its panels in order, each joined to the last (empty: one flat panel)
  std::vector<PanelSpec> panels;
  MeshKind mesh = MeshKind::square;
  bool periodic_width = true;
  double feed_length = 0.1;  // solid plate from x = -feed_length to 0, m
  int material = 0;          // of its wires or panels, plate and walls (index into the materials)
  double height = 0.25;      // top of the domain above the deck, m
  // the deck's stroke, which the mesh, the feed plate and the deck's walls share; at rest when
  // empty. motion_kind names the config's shortcut ("linear", "circular", ...) for the reports.
  HarmonicMotion motion;
  std::string motion_kind = "linear";
  // a rocking rotation of the whole machine on top of the stroke (none unless it moves)
  Rocking rocking;

  // a slotted panel (its openings: slots of aperture x slot_length, side bars between slots side
  // by side, cross bars between slots end to end): its thickness, and the slots' length along the
  // flow (x) or across it (y)
  double thickness = 0.0;
  bool slots_along_flow = true;
  // a lower deck of a multi-deck screen ([[decks]]): its feed end this far below the feed end of
  // the deck above, normal to the top deck (0 for the top deck)
  double spacing = 0.0;

  // The deck as panel k sees it: with that panel's own openings if it has them (a flat deck, or a
  // panel without: the deck itself). Its contacts, its picture and its checks use this.
  ScreenSpec of_panel(std::size_t k) const {
    ScreenSpec s = *this;
    if (k < panels.size() && panels[k].openings) static_cast<Openings&>(s) = *panels[k].openings;
    return s;
  }
  std::size_t panel_count() const { return std::max<std::size_t>(1, panels.size()); }
  // over every panel: the highest top and the deepest depth (what reaches and sinks must cover)
  double highest_top() const {
    double t = 0.0;
    for (std::size_t k = 0; k < panel_count(); ++k) t = std::max(t, of_panel(k).top());
    return t;
  }
  double largest_depth() const {
    double d = 0.0;
    for (std::size_t k = 0; k < panel_count(); ++k) d = std::max(d, of_panel(k).depth());
    return d;
  }

  double pitch() const { return aperture + wire_diameter; }
  double wire_radius() const { return 0.5 * wire_diameter; }
  // The lattice of the openings: clear opening and bar width along x and along y. Wires: the
  // aperture and the wire diameter both ways.
  bool panel() const { return mesh == MeshKind::slotted; }
  double opening_x() const {
    return !panel() ? aperture : slots_along_flow ? slot_length : aperture;
  }
  double opening_y() const {
    return !panel() ? aperture : slots_along_flow ? aperture : slot_length;
  }
  double bar_x() const {
    return !panel() ? wire_diameter : slots_along_flow ? cross_bar : side_bar;
  }
  double bar_y() const {
    return !panel() ? wire_diameter : slots_along_flow ? side_bar : cross_bar;
  }
  double pitch_x() const { return opening_x() + bar_x(); }
  double pitch_y() const { return opening_y() + bar_y(); }
  // the deck's top and its depth below it: the wires' axes (or the panel's mid-plane) at z = 0
  double top() const { return panel() ? 0.5 * thickness : wire_radius(); }
  double depth() const { return panel() ? thickness : wire_diameter; }
  // Gaudin's untouched-passage fraction of a sphere of diameter d at normal incidence
  double untouched_passage(double d) const {
    return std::max(0.0, (opening_x() - d) / pitch_x()) *
           std::max(0.0, (opening_y() - d) / pitch_y());
  }
  double inclination() const { return inclination_deg * std::numbers::pi / 180.0; }
  // the panels in the first one's frame (deck_path.hpp); one for a flat deck. A lower deck of a
  // multi-deck screen: in the frame of a deck of that inclination, starting at (0, origin_z).
  DeckPath path(std::optional<double> frame_inclination = std::nullopt,
                double origin_z = 0.0) const {
    if (panels.size() <= 1)
      return DeckPath::of({length}, {inclination()}, frame_inclination, origin_z);
    std::vector<double> lengths, inclinations;
    for (const PanelSpec& p : panels) {
      lengths.push_back(p.length);
      inclinations.push_back(p.inclination_deg * std::numbers::pi / 180.0);
    }
    return DeckPath::of(lengths, inclinations, frame_inclination, origin_z);
  }
  // The farthest a point of the deck (its feed plate and panels) is from the rocking's pivot, down
  // to `below` under the top deck and on to `x_end` (a lower deck's, longer; by default its own).
  double farthest_from_pivot(double below = 0.0, std::optional<double> x_end = std::nullopt) const {
    const DeckPath p = path();
    double far = 0.0;
    for (double x : {-feed_length, std::max(p.x_end(), x_end.value_or(0.0))})
      for (double z : {p.lowest_z() - below, p.highest_z()})
        far = std::max(far, std::hypot(x - rocking.pivot_x, z - rocking.pivot_z));
    return far;
  }
  // Bounds on how far and how fast any point of the deck moves: the stroke's and the rocking's.
  double motion_reach(double below = 0.0) const {
    return motion.reach() + rocking.reach(farthest_from_pivot(below));
  }
  double motion_peak_speed(double below = 0.0) const {
    return motion.peak_speed() + rocking.peak_speed(farthest_from_pivot(below));
  }
  bool moves() const { return motion.moves() || rocking.moves(); }
  // Lab gravity (along -z of the lab) seen in the deck frame: g (sin alpha, 0, -cos alpha).
  Eigen::Vector3d deck_gravity(const Eigen::Vector3d& lab_gravity) const {
    const double a = inclination();
    const Eigen::Vector3d ex(std::cos(a), 0.0, -std::sin(a)), ez(std::sin(a), 0.0, std::cos(a));
    return {lab_gravity.dot(ex), lab_gravity.y(), lab_gravity.dot(ez)};
  }
};

}  // namespace screendem
