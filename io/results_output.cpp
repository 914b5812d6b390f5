#include "io/results_output.hpp"

#include <fmt/format.h>

#include <cmath>

#include "analysis/fixed_point.hpp"
#include "analysis/mass_balance.hpp"
#include "io/atomic_file.hpp"
#include "io/csv_table.hpp"

namespace screendem {
namespace fs = std::filesystem;

std::string class_label(double diameter) {
  return fmt::format("{:g}mm", diameter * 1e3);
}

void write_results(const fs::path& directory, const ScreeningRecord& record,
                   const ScreeningResults& r, const std::vector<BalanceSample>* balance) {
  fs::create_directories(directory);
  const std::size_t bins = r.bin_edges.size() - 1;

  write_atomically(directory / "residual_mass_flow.csv", [&](std::ostream& s) {
    s << "x_m,retained_all";
    for (const auto& c : r.classes) s << ",retained_" << class_label(c.diameter);
    s << ",spread_all";
    for (const auto& c : r.classes) s << ",spread_" << class_label(c.diameter);
    s << "\n";
    for (std::size_t b = 0; b <= bins; ++b) {
      s << csv_number(r.bin_edges[b]) << "," << csv_number(r.retained_all[b]);
      for (const auto& c : r.classes) s << "," << csv_number(c.retained[b]);
      s << "," << csv_number(r.retained_all_spread[b]);
      for (const auto& c : r.classes) s << "," << csv_number(c.retained_spread[b]);
      s << "\n";
    }
  });

  write_atomically(directory / "partition.csv", [&](std::ostream& s) {
    s << "diameter_m,feed_kg,overflow_kg,underflow_kg,partition_number,spread\n";
    for (const auto& c : r.classes)
      s << csv_number(c.diameter) << "," << csv_number(c.feed_kg) << ","
        << csv_number(c.overflow_kg) << "," << csv_number(c.underflow_kg) << ","
        << csv_number(c.partition) << "," << csv_number(c.partition_spread) << "\n";
  });

  write_atomically(directory / "transport.csv", [&](std::ostream& s) {
    s << "x_m,velocity_all_m_s";
    for (const auto& c : r.classes) s << ",velocity_" << class_label(c.diameter) << "_m_s";
    s << "\n";
    for (std::size_t b = 0; b < bins; ++b) {
      s << csv_number(0.5 * (r.bin_edges[b] + r.bin_edges[b + 1])) << ","
        << csv_number(r.slice_velocity_all[b]);
      for (const auto& c : r.classes) s << "," << csv_number(c.slice_velocity[b]);
      s << "\n";
    }
  });

  write_atomically(directory / "residence.csv", [&](std::ostream& s) {
    s << "diameter_m,kind,t_lower_s,t_upper_s,mass_kg,mass_fraction\n";
    for (const auto& c : r.classes)
      for (const auto* stats : {&c.underflow, &c.overflow})
        for (std::size_t b = 0; b < stats->histogram_kg.size(); ++b)
          s << csv_number(c.diameter) << "," << (stats == &c.underflow ? "underflow" : "overflow")
            << "," << csv_number(r.residence_bin_edges[b]) << ","
            << csv_number(r.residence_bin_edges[b + 1]) << "," << csv_number(stats->histogram_kg[b])
            << "," << csv_number(stats->histogram_kg[b] / stats->mass_kg) << "\n";
  });

  write_atomically(directory / "events.csv", [&](std::ostream& s) {
    s << "t_s,id,class,kind,x_m,mass_kg,residence_s\n";
    for (const auto& e : record.events())
      s << csv_number(e.t) << "," << e.id << ","
        << (e.size_class < static_cast<int>(record.classes()) ? e.size_class : -1) << ","
        << exit_kind_name(e.kind) << "," << csv_number(e.x) << "," << csv_number(e.mass) << ","
        << csv_number(e.residence) << "\n";
  });

  if (!balance) return;
  write_atomically(directory / "mass_balance.csv", [&](std::ostream& s) {
    s << "t_s,fed,on_deck,underflow,overflow,escaped,fed_kg,on_deck_kg,underflow_kg,overflow_kg,"
         "escaped_kg\n";
    for (const auto& b : *balance)
      s << csv_number(b.t) << "," << b.balance.fed << "," << b.on_deck << "," << b.balance.underflow
        << "," << b.balance.overflow << "," << b.balance.escaped << ","
        << csv_number(mass_kg(b.balance.fed_mass)) << "," << csv_number(mass_kg(b.on_deck_mass))
        << "," << csv_number(mass_kg(b.balance.underflow_mass)) << ","
        << csv_number(mass_kg(b.balance.overflow_mass)) << ","
        << csv_number(mass_kg(b.balance.escaped_mass)) << "\n";
  });
}

void write_panel_results(const fs::path& directory, const ScreeningRecord& record,
                         const ScreeningResults& r, const std::vector<double>& starts,
                         double deck_length) {
  const std::size_t panels = starts.size(), classes = r.classes.size();
  std::vector<double> passed(panels * classes, 0.0);
  for (const auto& e : record.events()) {
    if (e.kind != ExitKind::underflow || e.t < r.window_from || e.t > r.window_to) continue;
    if (e.size_class < 0 || e.size_class >= static_cast<int>(classes)) continue;
    std::size_t k = 0;  // the panel it passed through: the last one starting before it
    while (k + 1 < panels && e.x >= starts[k + 1]) ++k;
    passed[k * classes + e.size_class] += e.mass;
  }
  write_atomically(directory / "panels.csv", [&](std::ostream& s) {
    s << "panel,from_m,to_m,diameter_m,passed_kg,fraction_of_feed\n";
    for (std::size_t k = 0; k < panels; ++k)
      for (std::size_t c = 0; c < classes; ++c) {
        const double kg = passed[k * classes + c], feed = r.classes[c].feed_kg;
        s << k << "," << csv_number(starts[k]) << ","
          << csv_number(k + 1 < panels ? starts[k + 1] : deck_length) << ","
          << csv_number(r.classes[c].diameter) << "," << csv_number(kg) << ","
          << csv_number(feed > 0.0 ? kg / feed : std::nan("")) << "\n";
      }
  });
}

void add_results(nlohmann::json& j, const ScreeningResults& r) {
  j["steady_state_reached"] = r.steady;
  j["steady_state_from_s"] = r.steady ? nlohmann::json(r.window_from) : nlohmann::json(nullptr);
  j["analysis_window_s"] = {r.window_from, r.window_to};
  j["analysis_blocks"] = r.blocks;
  j["cut_size_d50_m"] = r.d50;
  j["imperfection"] = r.imperfection;
  j["ecart_probable_m"] = r.ecart_probable;
  j["size_classes"] = nlohmann::json::array();
  for (const auto& c : r.classes) {
    const double exits = c.underflow.mass_kg + c.overflow.mass_kg;
    const double mean_residence =
        exits > 0 ? (c.underflow.mass_kg * (c.underflow.mass_kg > 0 ? c.underflow.mean_s : 0.0) +
                     c.overflow.mass_kg * (c.overflow.mass_kg > 0 ? c.overflow.mean_s : 0.0)) /
                        exits
                  : std::nan("");
    j["size_classes"].push_back({{"diameter_m", c.diameter},
                                 {"feed_kg", c.feed_kg},
                                 {"feed_rate_kg_s", c.feed_rate},
                                 {"underflow_kg", c.underflow_kg},
                                 {"overflow_kg", c.overflow_kg},
                                 {"escaped_kg", c.escaped_kg},
                                 {"partition_number", c.partition},
                                 {"partition_spread", c.partition_spread},
                                 {"retained_at_end", c.retained.back()},
                                 {"retained_at_end_spread", c.retained_spread.back()},
                                 {"transport_velocity_m_s", c.transport_velocity},
                                 {"transport_velocity_spread_m_s", c.transport_spread},
                                 {"length_over_residence_m_s", c.length_over_residence},
                                 {"residence_time_s", mean_residence},
                                 {"residence_underflow_s", c.underflow.mean_s},
                                 {"residence_underflow_spread_s", c.underflow.spread_s},
                                 {"residence_overflow_s", c.overflow.mean_s},
                                 {"residence_overflow_spread_s", c.overflow.spread_s}});
  }
}

}  // namespace screendem
