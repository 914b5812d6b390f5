#pragma once
// The decks of a multi-deck screen in the top deck's frame, the frame every particle lives in:
// the top deck is [screen]'s, each lower deck ([[decks]]) has its feed end `spacing` below the
// feed end of the deck above it (normal to the top deck) and is turned by alpha_top - alpha_k.
// All of them are one vibrating body: they share the stroke, so they never move against each
// other. A one-deck screen is its top deck alone, exactly.

#include <algorithm>
#include <array>
#include <vector>

#include "solver/geometry/deck_path.hpp"
#include "solver/geometry/screen_deck.hpp"

namespace screendem {

// Every deck's panels, end and sink depth, for one pass over the particles of all decks (set up
// once: Simulation::set_up_deck_columns). level[d] is d, but read at run time: with the levels as
// constants the compiler turned the choice between two decks' values into an indexed load, and
// the loop did not vectorise.
struct DeckStackColumns {
  static constexpr int most = 4;  // the top deck and Scene::most_lower_decks
  std::array<PanelColumns, most> decks{};
  std::array<double, most> x_end{}, sink_depth{};
  std::array<int, most> level{};
  int most_panels = 1;      // of any deck
  bool any_framed = false;  // a deck whose panels are not one plane (DeckConstants::framed)
};

inline std::vector<DeckPath> deck_paths(const ScreenSpec& top,
                                        const std::vector<ScreenSpec>& lower) {
  std::vector<DeckPath> paths{top.path()};
  double origin_z = 0.0;
  for (const ScreenSpec& d : lower) {
    origin_z -= d.spacing;
    paths.push_back(d.path(top.inclination(), origin_z));
  }
  return paths;
}

// The narrowest clear gap between a deck's underside (its plane minus below) and the top of the
// deck under it (its plane plus above), over the frame x both decks cover, and where it is; the
// gap is linear between the decks' joints, so those and the ends are where to look.
struct DeckGap {
  double gap = 0.0, x = 0.0;
};
inline DeckGap narrowest_gap(const DeckPath& upper, double below, const DeckPath& lower,
                             double above) {
  const double end = std::min(upper.x_end(), lower.x_end());
  std::vector<double> xs{0.0, end};
  for (const DeckPath* d : {&upper, &lower})
    for (const PanelFrame& f : d->panels)
      if (f.x_end > 0.0 && f.x_end < end) xs.push_back(f.x_end);
  DeckGap narrowest{INFINITY, 0.0};
  for (double x : xs) {
    const double gap = (upper.surface_z(x) - below) - (lower.surface_z(x) + above);
    if (gap < narrowest.gap) narrowest = {gap, x};
  }
  return narrowest;
}

}  // namespace screendem
