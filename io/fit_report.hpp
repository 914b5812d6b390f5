#pragma once
// What `screendem fit` writes and prints: fit.json (every model's parameters with standard errors,
// SSE, RMSE, R², AICc, max |error|, degrees of freedom; the rankings; the prediction),
// fit/<key>.csv (each fitted curve on a fine grid), fit/prediction.csv and
// fit/prediction_partition.csv (with
// --deck-length), and the table for the terminal.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/screening_fit.hpp"

namespace screendem {

nlohmann::json fit_json(const ScreeningData& data, const ScreeningFit& fit);

// fit.json and fit/*.csv in the results directory, each written to a temporary name and renamed.
void write_fit_files(const std::filesystem::path& directory, const ScreeningData& data,
                     const ScreeningFit& fit);

std::string fit_table(const std::filesystem::path& directory, const ScreeningData& data,
                      const ScreeningFit& fit);

}  // namespace screendem
