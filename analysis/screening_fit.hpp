#pragma once
// The process models fitted to one run (PHYSICS.md §5, `screendem fit`): every spatial model to
// the fractions retained R_i(x), every separation curve to the partition numbers T(d_i), S10 from
// the fitted K4, both families ranked by RMSE and by AICc, and, for a deck of another length,
// the spatial models' prediction of R_i and of the partition curve.

#include <optional>
#include <string>
#include <vector>

#include "analysis/model_fit.hpp"

namespace screendem {

// What a run measured, as the models take it.
struct ScreeningData {
  ScreenClasses screen;
  // R_i(x) at the bin edges x > 0 where measured (R_i(0) = 1 by definition is left out)
  ModelData retained;
  ModelData partition;  // T(d_i) where measured: points (i, d_i)
};

struct PredictionByModel {
  std::string key;
  bool shared_law = false;       // predicts any diameter, not only the simulated classes
  std::vector<double> retained;  // R_i(L) per class: the predicted partition numbers
};

struct Prediction {
  double deck_length = 0.0;
  std::vector<double> simulated;          // R_i(L) of the run per class (NaN: L beyond the data)
  std::vector<PredictionByModel> models;  // the fitted spatial models
};

struct ScreeningFit {
  double fit_length = 0.0;                                      // the spatial models saw x <= this
  std::vector<ModelFit> spatial, separation;                    // separation ends with S10
  std::vector<ProcessModel> spatial_models, separation_models;  // in the same order
  std::vector<std::size_t> spatial_by_rmse, spatial_by_aicc, separation_by_rmse, separation_by_aicc;
  std::optional<Prediction> prediction;
};

// Fits every model. fit_length: the spatial models see x <= fit_length only (default: all);
// deck_length: also predict for a deck of that length. Throws std::invalid_argument, saying how
// many points there are, when a family has no more points than its smallest model's parameters.
ScreeningFit fit_screening(const ScreeningData& data, std::optional<double> fit_length,
                           std::optional<double> deck_length);

// The run's R_i at x, linear between the measured bin edges (x = 0: 1); NaN beyond the data.
double simulated_retained(const ModelData& retained, int size_class, double x);

}  // namespace screendem
