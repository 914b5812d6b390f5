#pragma once
// What `screendem fit` reads from a run's output directory for one deck: its results folder's
// residual_mass_flow.csv (x_m, retained_<class>...) and partition.csv (diameter_m, feed_kg,
// partition_number) and, from the run's config.toml, the deck's aperture, wire diameter and length
// and the feed fractions (a lower deck's: the shares of what the deck above passed to it).

#include <cstddef>
#include <filesystem>

#include "analysis/screening_fit.hpp"

namespace screendem {

// Throws ConfigError with "file:line:column: what is wrong" for a missing file or column, a value
// that is not a number, a run that is not a screen run, or a deck the run does not have.
// deck: 0 the top deck ([screen]), k the k-th of [[decks]].
ScreeningData read_fit_input(const std::filesystem::path& results_directory, std::size_t deck = 0);

// Where a deck's fit.json and fit/*.csv go: the run's folder for the top deck, a lower deck's
// results folder (results/deck_<k + 1>) for the others, beside the results they fit.
std::filesystem::path fit_directory(const std::filesystem::path& results_directory,
                                    std::size_t deck);

}  // namespace screendem
