#pragma once
// A banana deck's panels in the frame of the first one (x along it toward the discharge, z normal
// to it, the frame every particle lives in): panel k starts where panel k-1 ends, turned about y
// by alpha_1 - alpha_k (a flatter panel rises in this frame), and the deck's x becomes the path
// length s along the panels. One panel is the flat deck, exactly: s = x, height = z.

#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <cmath>
#include <optional>
#include <type_traits>
#include <vector>

namespace screendem {

struct PanelFrame {
  double path_start = 0.0, length = 0.0;  // s at its start, and its length along the deck
  double origin_x = 0.0, origin_z = 0.0;  // its start in the first panel's frame
  double cos_turn = 1.0, sin_turn = 0.0;  // direction t = (cos, 0, sin), normal n = (-sin, 0, cos)
  double x_end = 0.0;                     // the frame x of its end

  // a point's path length and height above this panel (its plane)
  double path(double x, double z) const {
    return path_start + (x - origin_x) * cos_turn + (z - origin_z) * sin_turn;
  }
  double height(double x, double z) const {
    return (z - origin_z) * cos_turn - (x - origin_x) * sin_turn;
  }
  // a vector of this panel's frame (along, across, normal) in the first panel's frame
  Eigen::Vector3d to_frame(const Eigen::Vector3d& v) const {
    return {v.x() * cos_turn - v.z() * sin_turn, v.y(), v.x() * sin_turn + v.z() * cos_turn};
  }
  Eigen::Vector3d from_frame(const Eigen::Vector3d& v) const {
    return {v.x() * cos_turn + v.z() * sin_turn, v.y(), v.z() * cos_turn - v.x() * sin_turn};
  }
};

// The panel whose frame-x range holds x (the first before the deck, the last after it). Above a
// valley joint the panel a point belongs to is this one or a neighbour, whose height is at least
// this one's times the cosine of the turn between them (at least half: turns are below 60 deg).
template <class Frames>
std::size_t panel_below(const Frames& frames, std::size_t count, double x) {
  // the count of panel ends behind x (they increase): no branch on x, which the contacts of a
  // bed across a joint would mispredict
  std::size_t k = 0;
  for (std::size_t j = 0; j + 1 < count; ++j) k += x > frames[j].x_end;
  return k;
}

// The one panel of frames[0 .. count) a point belongs to: the last one whose start it is past,
// along that panel (before the deck the first). Above a joint of panels that get flatter (a
// valley) the wedge between the two panels' normals goes to the earlier one, whose end is then its
// nearest point; at the switch both panels' nearest point is the joint, so a contact moves over
// continuously. (Steeper later panels, a ridge, are refused: there the rule would be wrong.)
// below: panel_below(frames, count, x), which the caller has already.
template <class Frames>
std::size_t panel_of(const Frames& frames, std::size_t count, std::size_t below, double x,
                     double z) {
  std::size_t k = below;
  while (k > 0 && !(frames[k].path(x, z) > frames[k].path_start)) --k;
  while (k + 1 < count && frames[k + 1].path(x, z) > frames[k + 1].path_start) ++k;
  return k;
}

// The panels as columns for the sinks' loop over every particle (vectorised): the panel below a
// point is the number of panel ends before its x (ends past the last panel are +inf).
struct PanelColumns {
  static constexpr int most = 8;
  int count = 0;
  std::array<double, most> x_end{}, origin_x{}, origin_z{}, cos_turn{}, sin_turn{}, path_start{};
};

// The panel below frame x (panel_below: the count of panel ends behind x) and a point's path
// length and height above it, as Panels - 1 blends of broadcast values: no search and no gather,
// so that a loop over many particles vectorises. Panels: the deck's count (with_panel_count).
template <int Panels>
inline void locate_on_panels(const PanelColumns& c, double x, double z, int& panel, double& path,
                             double& height) {
  double k = 0.0;  // (a double: blends of one width vectorise, an int among doubles did not)
  double origin_x = c.origin_x[0], origin_z = c.origin_z[0], cos_turn = c.cos_turn[0],
         sin_turn = c.sin_turn[0], path_start = c.path_start[0];
  for (int j = 1; j < Panels; ++j) {
    const bool past = x > c.x_end[j - 1];
    k = past ? j : k;
    origin_x = past ? c.origin_x[j] : origin_x, origin_z = past ? c.origin_z[j] : origin_z;
    cos_turn = past ? c.cos_turn[j] : cos_turn, sin_turn = past ? c.sin_turn[j] : sin_turn;
    path_start = past ? c.path_start[j] : path_start;
  }
  // PanelFrame::path and height, term by term
  const double dx = x - origin_x, dz = z - origin_z;
  panel = static_cast<int>(k);
  path = path_start + dx * cos_turn + dz * sin_turn;
  height = dz * cos_turn - dx * sin_turn;
}

// f(std::integral_constant<int, count>{}) for a count of 1 .. PanelColumns::most panels.
template <class F>
decltype(auto) with_panel_count(int count, F&& f) {
  static_assert(PanelColumns::most == 8);
  switch (count) {
    case 1:
      return f(std::integral_constant<int, 1>{});
    case 2:
      return f(std::integral_constant<int, 2>{});
    case 3:
      return f(std::integral_constant<int, 3>{});
    case 4:
      return f(std::integral_constant<int, 4>{});
    case 5:
      return f(std::integral_constant<int, 5>{});
    case 6:
      return f(std::integral_constant<int, 6>{});
    case 7:
      return f(std::integral_constant<int, 7>{});
    default:
      return f(std::integral_constant<int, 8>{});
  }
}

struct DeckPath {
  std::vector<PanelFrame> panels;
  PanelColumns columns;

  // lengths and inclinations (rad, sloping down toward the discharge) of the panels in order, in
  // the frame of a deck of frame_inclination whose start is at (0, origin_z): a multi-deck
  // screen's lower deck in the top deck's frame (deck_stack.hpp); by default its own first panel's
  static DeckPath of(const std::vector<double>& lengths, const std::vector<double>& inclinations,
                     std::optional<double> frame_inclination = std::nullopt,
                     double origin_z = 0.0) {
    DeckPath d;
    const double frame = frame_inclination.value_or(inclinations.front());
    double s = 0.0, x = 0.0, z = origin_z;
    for (std::size_t k = 0; k < lengths.size(); ++k) {
      PanelFrame f;
      const double turn = frame - inclinations[k];
      f.path_start = s, f.length = lengths[k];
      f.origin_x = x, f.origin_z = z;
      f.cos_turn = turn == 0.0 ? 1.0 : std::cos(turn),
      f.sin_turn = turn == 0.0 ? 0.0 : std::sin(turn);
      x += lengths[k] * f.cos_turn, z += lengths[k] * f.sin_turn, s += lengths[k];
      f.x_end = x;
      d.panels.push_back(f);
    }
    PanelColumns& c = d.columns;
    c.count = static_cast<int>(std::min<std::size_t>(d.panels.size(), PanelColumns::most));
    c.x_end.fill(INFINITY);
    for (int k = 0; k < c.count; ++k) {
      const PanelFrame& f = d.panels[k];
      if (k + 1 < c.count) c.x_end[k] = f.x_end;
      c.origin_x[k] = f.origin_x, c.origin_z[k] = f.origin_z;
      c.cos_turn[k] = f.cos_turn, c.sin_turn[k] = f.sin_turn, c.path_start[k] = f.path_start;
    }
    return d;
  }
  bool flat() const { return panels.size() <= 1; }
  // the first panel is the frame's own (not turned, starting at the origin): the flat deck's
  // lookup needs no frames
  bool in_own_frame() const {
    return flat() && (panels.empty() || (panels[0].sin_turn == 0.0 && panels[0].origin_z == 0.0));
  }
  // The panel below a point by x (panel_below): the sinks' and the results' panel, where no
  // contact rule matters (contacts use panel_of).
  const PanelFrame& frame_below(double x) const {
    return panels[panel_below(panels, panels.size(), x)];
  }
  // a centre this far below the panel below it has passed through the deck
  bool passed(double x, double z, double sink_depth) const {
    return frame_below(x).height(x, z) < -sink_depth;
  }
  double x_end() const { return panels.empty() ? 0.0 : panels.back().x_end; }
  // a feed plate behind the deck's start, along its first panel, back to the back wall at
  // x = -feed_length (a lower deck's is longer when it is turned; the top deck's is feed_length)
  double plate_length(double feed_length) const { return feed_length / panels.front().cos_turn; }
  // the frame z of the deck's plane at frame x (its panel below x, extended past the ends)
  double surface_z(double x) const {
    const PanelFrame& f = frame_below(x);
    return f.origin_z + (x - f.origin_x) * f.sin_turn / f.cos_turn;
  }
  // the deck's lowest and highest frame z (its panels' ends)
  double lowest_z() const {
    double z = panels.empty() ? 0.0 : panels[0].origin_z;
    for (const auto& p : panels) z = std::min(z, p.origin_z + p.length * p.sin_turn);
    return z;
  }
  double highest_z() const {
    double z = panels.empty() ? 0.0 : panels[0].origin_z;
    for (const auto& p : panels) z = std::max(z, p.origin_z + p.length * p.sin_turn);
    return z;
  }
};

}  // namespace screendem
