#pragma once
// A multi-deck screen's products and balance: results/products.csv (each deck's overflow and the
// last deck's underflow, the fines: mass, rate and size distribution in the steady-state window)
// and the "decks" entry of summary.json (each deck's balance, exact in mass units, and its
// results).

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/screening_record.hpp"
#include "analysis/screening_results.hpp"

namespace screendem {

// Where deck k's results go, under a run's output folder: "results" for the top deck (k = 0),
// "results/deck_<k + 1>" for a lower one.
std::string deck_results_folder(std::size_t k);

// records and results: per deck, top to bottom (each deck's window is its own).
void write_products(const std::filesystem::path& directory,
                    const std::vector<ScreeningRecord>& records,
                    const std::vector<ScreeningResults>& results);

// on_deck_units: per deck, the mass on it at the end in the units of analysis/fixed_point.hpp.
nlohmann::json decks_summary(const std::vector<ScreeningRecord>& records,
                             const std::vector<ScreeningResults>& results,
                             const std::vector<std::int64_t>& on_deck_units);

}  // namespace screendem
