#pragma once
// results.h5: the screening results of a run in one HDF5 file (the same numbers as results/*.csv),
// written to a temporary name and renamed.

#include <filesystem>

#include "analysis/screening_record.hpp"
#include "analysis/screening_results.hpp"

namespace screendem {

// Groups /residual_mass_flow, /partition, /transport, /residence, /events; the window and the
// steady state as attributes of the root. Throws std::runtime_error on an HDF5 failure.
void write_results_h5(const std::filesystem::path& path, const ScreeningRecord& record,
                      const ScreeningResults& results);

}  // namespace screendem
