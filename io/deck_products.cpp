#include "io/deck_products.hpp"

#include <fmt/format.h>

#include <cmath>
#include <numeric>

#include "analysis/fixed_point.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_table.hpp"
#include "io/results_output.hpp"

namespace screendem {
namespace {

// A record's sums over every block, in mass units: fed, underflow, overflow, escaped.
std::array<std::int64_t, 4> totals(const ScreeningRecord& record) {
  std::array<std::int64_t, 4> t{0, 0, 0, 0};
  auto add = [](const std::vector<std::int64_t>& v) {
    return std::accumulate(v.begin(), v.end(), std::int64_t{0});
  };
  for (const Block& b : record.blocks()) {
    t[0] += add(b.fed), t[1] += add(b.underflow), t[2] += add(b.overflow);
    t[3] += add(b.escaped);
  }
  return t;
}

}  // namespace

std::string deck_results_folder(std::size_t k) {
  return k == 0 ? "results" : fmt::format("results/deck_{}", k + 1);
}

void write_products(const std::filesystem::path& directory,
                    const std::vector<ScreeningRecord>& records,
                    const std::vector<ScreeningResults>& results) {
  const std::size_t classes = records.front().classes();
  write_atomically(directory / "products.csv", [&](std::ostream& s) {
    s << "product,deck,kind,mass_kg,window_from_s,window_to_s,window_mass_kg,window_rate_kg_s";
    for (double d : records.front().layout().diameters) s << ",fraction_" << class_label(d);
    s << "\n";
    for (std::size_t k = 0; k < records.size(); ++k) {
      const bool last = k + 1 == records.size();
      for (const ExitKind kind : {ExitKind::overflow, ExitKind::underflow}) {
        if (kind == ExitKind::underflow && !last) continue;  // the next deck's feed
        const ScreeningResults& r = results[k];
        // in mass units, as the balance: exact sums in any order
        std::int64_t total_units = 0, window_units = 0;
        std::vector<std::int64_t> by_class(classes, 0);
        for (const RemovalEvent& e : records[k].events()) {
          if (e.kind != kind) continue;
          total_units += mass_units(e.mass);
          if (e.t < r.window_from || e.t > r.window_to) continue;
          window_units += mass_units(e.mass);
          if (e.size_class >= 0 && e.size_class < static_cast<int>(classes))
            by_class[e.size_class] += mass_units(e.mass);
        }
        const double total = mass_kg(total_units), window = mass_kg(window_units);
        const double span = r.window_to - r.window_from;
        s << (kind == ExitKind::overflow ? fmt::format("overflow of deck {}", k + 1)
                                         : std::string("fines"))
          << "," << k + 1 << "," << exit_kind_name(kind) << "," << csv_number(total) << ","
          << csv_number(r.window_from) << "," << csv_number(r.window_to) << ","
          << csv_number(window) << "," << csv_number(span > 0.0 ? window / span : std::nan(""));
        for (std::int64_t m : by_class)
          s << "," << csv_number(window > 0.0 ? mass_kg(m) / window : std::nan(""));
        s << "\n";
      }
    }
  });
}

nlohmann::json decks_summary(const std::vector<ScreeningRecord>& records,
                             const std::vector<ScreeningResults>& results,
                             const std::vector<std::int64_t>& on_deck_units) {
  nlohmann::json decks = nlohmann::json::array();
  for (std::size_t k = 0; k < records.size(); ++k) {
    const auto [fed, underflow, overflow, escaped] = totals(records[k]);
    nlohmann::json d;
    d["deck"] = k + 1;
    d["results"] = deck_results_folder(k);
    d["mass_fed_kg"] = mass_kg(fed);
    d["mass_underflow_kg"] = mass_kg(underflow);
    d["mass_overflow_kg"] = mass_kg(overflow);
    d["mass_escaped_kg"] = mass_kg(escaped);
    d["mass_on_deck_kg"] = mass_kg(on_deck_units[k]);
    // the same in the exact integer units: fed = underflow + overflow + escaped + on deck
    d["mass_units"] = {{"fed", fed},
                       {"underflow", underflow},
                       {"overflow", overflow},
                       {"escaped", escaped},
                       {"on_deck", on_deck_units[k]}};
    add_results(d, results[k]);
    decks.push_back(d);
  }
  return decks;
}

}  // namespace screendem
