#pragma once
// The errors of an accuracy sweep's cases against its reference, and what each costs:
// accuracy.csv (a row per case) and the cheapest case within an error budget (`screendem tune`).
// A case's results are the means over its replicates that reached steady state; an error is
// called significant only when it exceeds twice its noise, the standard error of the difference
// of the two means from the replicates' spread.

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "study/accuracy_sweep.hpp"
#include "study/study_plan.hpp"
#include "study/study_table.hpp"

namespace screendem {

// The screen's results compared, each over every size class (and for R_i(x) every x).
enum class AccuracyMetric { partition, retained, d50, transport, residence };
constexpr std::array<AccuracyMetric, 5> all_accuracy_metrics{
    AccuracyMetric::partition, AccuracyMetric::retained, AccuracyMetric::d50,
    AccuracyMetric::transport, AccuracyMetric::residence};
// "partition" (max abs), "retained" (max abs over x), "d50", "transport", "residence" (relative)
const char* metric_name(AccuracyMetric metric);
std::optional<AccuracyMetric> metric_of_name(const std::string& name);

struct CaseAccuracy {
  AccuracyCase sweep_case;
  bool configured = false;                                 // the settings of the config as given
  std::size_t runs = 0, done = 0, failed = 0, steady = 0;  // failed: exit 2 or 3
  double wall_seconds = NAN;                               // mean over the done runs
  double particle_steps_per_second = NAN;                  // mean over the done runs
  double steps = NAN, time_step = NAN;
  std::array<double, 5> error{NAN, NAN, NAN, NAN, NAN};  // by AccuracyMetric
  std::array<double, 5> noise{NAN, NAN, NAN, NAN, NAN};
};

struct AccuracyReport {
  std::vector<CaseAccuracy> cases;  // the reference first
  const CaseAccuracy& reference() const { return cases.front(); }
  const CaseAccuracy* configured() const;
  StudyTable table() const;  // accuracy.csv
  std::string text() const;  // the table printed at the end of `screendem accuracy`
};

// Reads the runs of the sweep that are done (while it runs, those finished so far).
AccuracyReport evaluate_accuracy(const StudyPlan& plan, const std::vector<AccuracyCase>& cases,
                                 const NumericalSettings& configured);

// The case with the smallest mean wall time whose every error in metrics is at most budget and
// whose replicates all reached steady state; none when there is none.
const CaseAccuracy* cheapest_within(const AccuracyReport& report, double budget,
                                    const std::vector<AccuracyMetric>& metrics);

}  // namespace screendem
