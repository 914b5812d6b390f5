#pragma once
// What `screendem fit` reads from a run's output directory: results/residual_mass_flow.csv
// (x_m, retained_<class>...), results/partition.csv (diameter_m, partition_number) and, from the
// run's config.toml, the aperture, wire diameter, deck length and feed fractions.

#include <filesystem>

#include "analysis/screening_fit.hpp"

namespace screendem {

// Throws ConfigError with "file:line:column: what is wrong" for a missing file or column, a value
// that is not a number, or a run that is not a screen run.
ScreeningData read_fit_input(const std::filesystem::path& results_directory);

}  // namespace screendem
