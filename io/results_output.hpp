#pragma once
// The screening results of a run as files (DESIGN.md §4): results/*.csv and the size-class part of
// summary.json, each file written to a temporary name and renamed.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "analysis/screening_record.hpp"
#include "analysis/screening_results.hpp"

namespace screendem {

struct BalanceSample;

// results/residual_mass_flow.csv, partition.csv, transport.csv, residence.csv, events.csv and,
// given the balance samples, mass_balance.csv (a lower deck of a multi-deck screen has none: the
// samples are the machine's).
// A banana deck's panels.csv: per panel (from s to s + length along the deck) and size class, the
// mass that passed through it in the steady-state window and its share of the class's feed.
void write_panel_results(const std::filesystem::path& directory, const ScreeningRecord& record,
                         const ScreeningResults& r, const std::vector<double>& panel_starts,
                         double deck_length);

void write_results(const std::filesystem::path& directory, const ScreeningRecord& record,
                   const ScreeningResults& results, const std::vector<BalanceSample>* balance);

// The summary.json keys of the results: size_classes, steady_state_from_s, the window, the
// partition curve's d50, imperfection and Ecart probable.
void add_results(nlohmann::json& summary, const ScreeningResults& results);

// Column label of a size class, e.g. "5mm" for 0.005 m.
std::string class_label(double diameter);

}  // namespace screendem
