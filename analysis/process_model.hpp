#pragma once
// A phenomenological screening model (PHYSICS.md §5): a name, its parameters with bounds and
// starting values, and its value at a point: the fraction retained R_i(x) for the spatial models,
// the partition number T(d) for the separation curves.

#include <Eigen/Core>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

namespace screendem {

struct ModelParameter {
  std::string name;
  double lower, upper;  // open bounds (infinite: unbounded on that side)
  double start;
};

// Where a model is evaluated: a size class and x, the position along the mesh in m (spatial
// models) or the particle diameter in m (separation curves).
struct ModelPoint {
  int size_class = 0;
  double x = 0.0;
};

enum class ModelFamily { spatial, separation };

struct ProcessModel {
  std::string key;   // "K2", "S1", ...
  std::string name;  // what it is, for the table
  ModelFamily family = ModelFamily::spatial;
  std::vector<ModelParameter> parameters;
  std::function<double(const Eigen::VectorXd& parameters, const ModelPoint& at)> value;
  // Optional: puts equivalent parameter sets into one form (K3 is symmetric in its two rates).
  std::function<void(Eigen::VectorXd& parameters)> canonical;
};

// The data a model is fitted to: points and the measured value at each.
struct ModelData {
  std::vector<ModelPoint> points;
  std::vector<double> values;
  std::size_t size() const { return points.size(); }
};

// What the models know of the screen and the feed: the mesh's aperture w and wire diameter d_w
// (a slotted panel: the slot's width and the bar beside it, and the slot's length and pitch along
// it, 0 for a square mesh), the deck length L, and per size class (in the results' order) its
// diameter and feed mass fraction.
struct ScreenClasses {
  double aperture = 0.0, wire_diameter = 0.0, deck_length = 0.0;
  double slot_length = 0.0, slot_pitch = 0.0;
  std::vector<double> diameters, feed_fractions;
  std::size_t classes() const { return diameters.size(); }
};

constexpr double unbounded = std::numeric_limits<double>::infinity();

// The model of this key among these; throws std::invalid_argument if there is none.
inline ProcessModel model_of_key(std::vector<ProcessModel> models, const std::string& key) {
  for (ProcessModel& m : models)
    if (m.key == key) return std::move(m);
  throw std::invalid_argument("no process model '" + key + "'");
}

}  // namespace screendem
