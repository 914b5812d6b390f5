#pragma once
// Sums that must not depend on the order of their terms (storage order, rank count, reductions):
// masses and velocities are added as integers in fixed units, which is exact and associative.

#include <cmath>
#include <cstdint>

namespace screendem {

constexpr double kg_per_mass_unit = 1e-12;  // 1 ng: a 5 mm bead is 1.6e5 units, 10^4 kg fit
constexpr double speed_per_unit = 1e-9;     // m/s: 10^10 particle samples at 1 m/s fit

inline std::int64_t mass_units(double kg) {
  return std::llround(kg / kg_per_mass_unit);
}
inline double mass_kg(std::int64_t units) {
  return static_cast<double>(units) * kg_per_mass_unit;
}
inline std::int64_t speed_units(double v) {
  return std::llround(v / speed_per_unit);
}
inline double speed_m_s(std::int64_t units) {
  return static_cast<double>(units) * speed_per_unit;
}

}  // namespace screendem
