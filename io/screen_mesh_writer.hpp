#pragma once
// screen.h5 + screen.xdmf: the deck at rest as a surface mesh ParaView draws solid (DESIGN.md §4),
// in the lab frame: each round wire a 12-sided prism, each square wire a box, the feed plate, the
// back wall and the side walls as quadrilaterals; every panel of a banana deck and every deck of a
// multi-deck screen.

#include <filesystem>
#include <vector>

#include "solver/geometry/screen_deck.hpp"

namespace screendem {

// Writes both files into directory (each to a temporary name, then renamed).
// lower: a multi-deck screen's decks below the top one (Scene::lower_decks).
void write_screen_mesh(const std::filesystem::path& directory, const ScreenSpec& screen,
                       const std::vector<ScreenSpec>& lower = {});

}  // namespace screendem
