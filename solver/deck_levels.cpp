// A multi-deck screen ([[decks]]): the decks below the top one, and each particle's deck. A
// particle starts on the top deck (level 0); when its centre goes below the deck it is on by that
// deck's sink depth it has passed: the pass is that deck's underflow and the next deck's feed
// (both records, the same time), and the particle goes on to the next deck, whose residence time
// starts then. The last deck's passes are the fines product; each deck's overflow leaves past its
// discharge end. The machine's balance counts what leaves the scene; each deck's is in its record.
// How a particle leaves is this file's rule for every screen; the passes after the drift and the
// statistics samples along the panels are for banana and multi-deck screens (a one-deck screen's
// particles all stay on deck 0; a flat one keeps integrator.hpp's track_deck_crossings).

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "analysis/fixed_point.hpp"
#include "solver/geometry/deck_stack.hpp"
#include "solver/integrator.hpp"
#include "solver/simulation.hpp"

namespace screendem {

namespace {

static_assert(DeckStackColumns::most == Scene::most_lower_decks + 1);

// After the drift, every particle on its own deck in one pass that vectorises: entry onto the
// top deck and where the centre last went below its deck (the path length along the panel below
// it), as track_deck_crossings does for a flat deck; true when one of them is past its deck's end
// or has passed through it. Each deck's locate_on_panels is computed for every particle and the
// particle's own is kept (cheaper than a pass per deck). Decks: the screen's count (1: a banana
// screen, whose particles are all on the top deck: the deck bytes are not read); Panels: the
// most of any deck (a deck with fewer has x_end = +inf past its last, so nothing is past those);
// Rocks: the deck rocks (each centre turned into the deck frame, DeckPose::to_deck).
template <int Decks, int Panels, bool Rocks>
[[gnu::noinline]] bool track_on_decks(ParticleStore& p, const DeckStackColumns& columns, double t,
                                      const DeckPose& pose) {
  const DeckStackColumns c = columns;  // a local copy: no store in the loop can change it
  const double shift_x = pose.shift_x, shift_z = pose.shift_z, px = pose.pivot_x, pz = pose.pivot_z,
               cos_a = pose.cos_angle, sin_a = pose.sin_angle;
  int level_of_deck[Decks];
  for (int d = 0; d < Decks; ++d) level_of_deck[d] = c.level[d];
  const std::size_t first = p.first_owned, n = p.size();
  const double* __restrict x = p.x.data(), * __restrict z = p.z.data();
  const std::uint8_t* __restrict level_of = p.deck_level.data();
  double* __restrict entry = p.entry_time.data(), * __restrict cross = p.cross_x.data();
  int off = 0;
#pragma omp simd reduction(| : off)
  for (std::size_t i = first; i < n; ++i) {
    const int level = Decks == 1 ? 0 : level_of[i];
    double xd = x[i] - shift_x, zd = z[i] - shift_z;
    if constexpr (Rocks) DeckPose::unturn(cos_a, sin_a, px, pz, xd, zd);
    double s = 0.0, h = 0.0;
    bool out = false;  // past its deck's end or through it
    for (int d = 0; d < Decks; ++d) {
      int panel;
      double s_d, h_d;
      locate_on_panels<Panels>(c.decks[d], xd, zd, panel, s_d, h_d);
      // (& and | rather than && and ||: no branch, so that the loop vectorises)
      const bool mine = Decks == 1 || level == level_of_deck[d];
      s = mine ? s_d : s;
      h = mine ? h_d : h;
      out |= mine & ((xd > c.x_end[d]) | (h_d < -c.sink_depth[d]));
    }
    note_entry_and_crossing(level == level_of_deck[0], xd, s, h, t, entry[i], cross[i]);
    off |= out;
  }
  return off != 0;
}

// Decks that are each one plane of the top deck's frame at its height (a flat top deck over lower
// decks that are only lower, DeckConstants::offset_z), not rocking: track_on_decks for them, whose
// path length is x and height z - origin_z as locate_on_panels gives them: the same numbers at
// two thirds of the cost (written as a template flag of track_on_decks, the double deck ran 1.3 %
// slower than with this loop of its own).
template <int Decks>
[[gnu::noinline]] bool track_on_plain_decks(ParticleStore& p, const DeckStackColumns& columns,
                                            double t, double shift_x, double shift_z) {
  double height[Decks], x_end[Decks], sink_depth[Decks];
  int level_of_deck[Decks];
  for (int d = 0; d < Decks; ++d) {
    height[d] = columns.decks[d].origin_z[0], x_end[d] = columns.x_end[d];
    sink_depth[d] = columns.sink_depth[d], level_of_deck[d] = columns.level[d];
  }
  const std::size_t first = p.first_owned, n = p.size();
  const double* __restrict x = p.x.data(), * __restrict z = p.z.data();
  const std::uint8_t* __restrict level_of = p.deck_level.data();
  double* __restrict entry = p.entry_time.data(), * __restrict cross = p.cross_x.data();
  int off = 0;
#pragma omp simd reduction(| : off)
  for (std::size_t i = first; i < n; ++i) {
    const int level = Decks == 1 ? 0 : level_of[i];  // (one deck: the store holds no levels)
    double above = height[0], end = x_end[0], depth = sink_depth[0];
    for (int d = 1; d < Decks; ++d) {  // the particle's deck's, as blends
      const bool mine = level == level_of_deck[d];
      above = mine ? height[d] : above, end = mine ? x_end[d] : end;
      depth = mine ? sink_depth[d] : depth;
    }
    const double xd = x[i] - shift_x, h = (z[i] - shift_z) - above;
    note_entry_and_crossing(level == level_of_deck[0], xd, xd, h, t, entry[i], cross[i]);
    off |= (xd > end) | (h < -depth);
  }
  return off != 0;
}

}  // namespace

void Simulation::set_up_lower_decks(double max_radius, const ScreenLayout& top_layout) {
  if (scene_.lower_decks.empty()) return;
  const std::vector<DeckPath> paths = deck_paths(*scene_.screen, scene_.lower_decks);
  std::int32_t key_offset = deck_.key_span;
  for (std::size_t k = 0; k < scene_.lower_decks.size(); ++k) {
    const ScreenSpec& d = scene_.lower_decks[k];
    ScreenLayout layout = top_layout;
    layout.length = d.length;
    layout.bins = scene_.analysis.bins > 0
                      ? scene_.analysis.bins
                      : std::max(1, static_cast<int>(std::lround(d.length / d.pitch_x())));
    LowerDeck lower{DeckConstants::of(d, deck_.slots, paths[k + 1], key_offset), paths[k + 1],
                    d.largest_depth() + max_radius, ScreeningRecord(layout)};
    key_offset += lower.contacts.key_span;
    lower_decks_.push_back(std::move(lower));
  }
  for (int j = 1; j < decks(); ++j) {
    const DeckPath& above = path_of_deck(j - 1);
    const DeckConstants& d = contacts_of_deck(j - 1);
    const PanelFrame& first = above.panels.front();
    const double plate_end = first.origin_z - d.plate_length * std::fabs(first.sin_turn);
    touches_no_deck_above_below_z_[j] =
        std::min(above.lowest_z(), plate_end) - 2.0 * (max_radius + d.wire_radius);
  }
}

void Simulation::set_up_deck_columns() {
  DeckStackColumns& columns = deck_columns_;
  columns = {};
  for (int k = 0; k < decks(); ++k) {
    const DeckPath& path = path_of_deck(k);
    PanelColumns& c = columns.decks[k];
    c = path.columns;
    for (int j = c.count - 1; j < PanelColumns::most; ++j)
      c.x_end[j] = std::numeric_limits<double>::infinity();
    columns.x_end[k] = path.x_end();
    columns.sink_depth[k] = sink_depth_of_deck(k);
    columns.level[k] = k;
    columns.most_panels = std::max(columns.most_panels, c.count);
    columns.any_framed |= contacts_of_deck(k).framed;
  }
}

bool Simulation::track_deck_levels(double t, const DeckPose& pose) {
  auto& p = particles_;
  const int last = decks() - 1;
  passes_.clear();
  const DeckStackColumns& columns = deck_columns_;
  const int panels = columns.most_panels;
  // some particle is past its deck's end or through it
  const bool plain = !pose.rocks && !columns.any_framed;
  auto track_plain = [&](auto decks) {
    return track_on_plain_decks<decltype(decks)::value>(p, columns, t, pose.shift_x, pose.shift_z);
  };
  auto track = [&](auto decks, auto most_panels, auto rocks) {
    return track_on_decks<decltype(decks)::value, decltype(most_panels)::value,
                          decltype(rocks)::value>(p, columns, t, pose);
  };
  auto on_decks = [&](auto decks) {
    return with_panel_count(panels, [&](auto most_panels) {
      return pose.rocks ? track(decks, most_panels, std::true_type{})
                        : track(decks, most_panels, std::false_type{});
    });
  };
  static_assert(DeckStackColumns::most == 4);
  auto on = [&](auto decks) { return plain ? track_plain(decks) : on_decks(decks); };
  const bool off = last == 0   ? on(std::integral_constant<int, 1>{})
                   : last == 1 ? on(std::integral_constant<int, 2>{})
                   : last == 2 ? on(std::integral_constant<int, 3>{})
                               : on(std::integral_constant<int, 4>{});
  if (!off) return false;
  bool leaves = false;
  // where particle i is past its deck: its end (overflow, or the fines through the last deck) or
  // through it (x: the path length where it went through)
  auto through = [&](std::size_t i, double& x) {
    const int level = p.deck_level_of(i);
    const DeckPath& path = path_of_deck(level);
    double xd, zd;
    pose.to_deck(p.x[i], p.z[i], xd, zd);
    const PanelFrame& f = path.frame_below(xd);
    if (xd > path.x_end()) {  // over this deck's discharge end
      leaves = true;
      return false;
    }
    if (!(f.height(xd, zd) < -sink_depth_of_deck(level))) return false;
    if (level == last) {
      leaves = true;  // the fines
      return false;
    }
    x = std::isfinite(p.cross_x[i]) ? p.cross_x[i] : f.path(xd, zd);
    return true;
  };
  // the particle (or clump) of member i goes on to the next deck
  auto onto_next_deck = [&](std::size_t i) {
    p.deck_level[i] = static_cast<std::uint8_t>(p.deck_level[i] + 1);
    p.entry_time[i] = t;
    p.cross_x[i] = NAN;
  };
  for (std::size_t i = p.first_owned; i < p.size(); ++i) {
    double x = 0.0;
    if (!through(i, x)) continue;
    RemovalEvent e;
    e.t = t;
    e.id = p.id[i];
    e.size_class = p.size_class[i];
    e.kind = ExitKind::underflow;
    e.deck = p.deck_level_of(i);
    e.x = x;
    e.mass = p.mass[i];
    e.residence = t - p.entry_time[i];
    if (const std::int32_t body = p.body_of(i); body != 0) {
      // a clump passes whole when one of its members is through (as it leaves a deck whole,
      // neighbours_and_removals.cpp): its id (its first member's) and mass, where and when the
      // first member through in id order went through and arrived (its other members, on the
      // next deck from now on, are not through that one)
      const ClumpBody& b = bodies_[body - 1];
      for (GlobalId id : b.members) {
        const std::uint32_t m = index_of_id_[id];
        if (through(m, x)) {
          e.x = x, e.residence = t - p.entry_time[m];
          break;
        }
      }
      e.id = b.members.front();
      e.mass = b.mass;
      for (GlobalId id : b.members) onto_next_deck(index_of_id_[id]);
    } else {
      onto_next_deck(i);
    }
    passes_.push_back(e);
  }
  // in id order, as the removals: the records do not depend on the storage order
  std::sort(passes_.begin(), passes_.end(),
            [](const RemovalEvent& a, const RemovalEvent& b) { return a.id < b.id; });
  for (const RemovalEvent& e : passes_) {
    record_of_deck(e.deck).removed(e);
    record_of_deck(e.deck + 1).fed(e.t, e.size_class, e.mass);
  }
  return leaves;
}

bool Simulation::leaves_its_deck(std::size_t i, const DeckPose& pose) const {
  const auto& p = particles_;
  const int level = p.deck_level_of(i);
  const DeckPath& path = path_of_deck(level);
  double xd, zd;
  pose.to_deck(p.x[i], p.z[i], xd, zd);
  return xd > path.x_end() ||
         (level == decks() - 1 && path.passed(xd, zd, sink_depth_of_deck(level)));
}

void Simulation::classify_on_its_deck(std::size_t i, const DeckPose& pose, RemovalEvent& e) const {
  const auto& p = particles_;
  const int level = p.deck_level_of(i);
  const DeckPath& path = path_of_deck(level);
  double xd, zd;
  pose.to_deck(p.x[i], p.z[i], xd, zd);
  e.deck = static_cast<std::uint8_t>(level);
  e.x = path.frame_below(xd).path(xd, zd);
  if (level == decks() - 1 && path.passed(xd, zd, sink_depth_of_deck(level))) {
    e.kind = ExitKind::underflow;
    if (std::isfinite(p.cross_x[i])) e.x = p.cross_x[i];
  } else if (xd > path.x_end()) {
    e.kind = ExitKind::overflow;
  } else {
    e.kind = ExitKind::escaped;
  }
}

void Simulation::sample_decks(double t) {
  const auto& p = particles_;
  const DeckPose pose = deck_pose(t);
  const std::size_t n = owned();
  deck_sample_x_.resize(n), deck_sample_v_.resize(n), deck_sample_mass_.resize(n);
  deck_sample_class_.resize(n);
  for (int k = 0; k < decks(); ++k) {
    // the particles on deck k: where along its panels, and how fast along them
    const DeckPath& path = path_of_deck(k);
    std::size_t count = 0;
    for (std::size_t i = p.first_owned; i < p.size(); ++i) {
      if (p.deck_level_of(i) != k) continue;
      double xd, zd, vx = p.vx[i], vz = p.vz[i];
      pose.to_deck(p.x[i], p.z[i], xd, zd);
      if (pose.rocks) pose.turn_to_deck(vx, vz);  // along the deck as it is turned now
      const PanelFrame& panel = path.frame_below(xd);
      deck_sample_x_[count] = panel.path(xd, zd);
      deck_sample_v_[count] = panel.from_frame({vx, p.vy[i], vz}).x();
      deck_sample_mass_[count] = p.mass[i];
      deck_sample_class_[count] = p.size_class[i];
      ++count;
    }
    record_of_deck(k).sample(t, deck_sample_x_.data(), deck_sample_v_.data(),
                             deck_sample_mass_.data(), deck_sample_class_.data(), count, 0.0);
  }
}

}  // namespace screendem
