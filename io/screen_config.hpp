#pragma once
// Reading [screen], [feed] and [analysis] (DESIGN.md §4, PHYSICS.md §3-4), with the same strictness
// as the rest of the config; a screen scene derives its domain from the deck.

#include "io/toml_reader.hpp"
#include "solver/scene/scene.hpp"

namespace screendem {

// [screen] and [screen.vibration] into scene.screen.
void read_screen(TomlReader& screen, Scene& scene);
// [feed] and its [[feed.size_classes]] into scene.feed (needs scene.screen and the materials).
void read_feed(TomlReader& feed, Scene& scene);
// The feed classes of a distribution: one per size bin (size_bins' count: 0 is its own default).
std::vector<SizeClass> bin_classes(const SizeDistribution& distribution, int count);
// [[decks]] into scene.lower_decks (needs scene.screen and scene.feed): a multi-deck screen's decks
// below the top one, each checked against the one above (room between them, its length).
void read_lower_decks(TomlReader& top, toml::array& decks, Scene& scene);
// [analysis] into scene.analysis.
void read_analysis(TomlReader& analysis, Scene& scene);
// The box a screen scene runs in: the deck with room around it, periodic across when the width is.
void derive_screen_domain(Scene& scene);

// The index of the material named by key "material" (default: the one at index fallback).
int material_index(const Scene& scene, TomlReader& reader, int fallback);
// The index into scene.shapes of the shape named by key "shape" (required).
int shape_index(const Scene& scene, TomlReader& reader);

}  // namespace screendem
