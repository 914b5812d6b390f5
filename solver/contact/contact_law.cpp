#include "contact/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace screendem {

double damping_ratio(double restitution) {
  const double log_e = std::log(restitution);
  return -log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
}

double damping_per_sqrt_mass(const ContactLaw& law) {
  return 2.0 * damping_ratio(law.restitution) * std::sqrt(law.normal_stiffness);
}

double contact_duration(const ContactLaw& law, double reduced_mass) {
  const double gamma = damping_per_sqrt_mass(law) * std::sqrt(reduced_mass);
  const double half_rate = gamma / (2.0 * reduced_mass);
  return std::numbers::pi / std::sqrt(law.normal_stiffness / reduced_mass - half_rate * half_rate);
}

double stability_limit(const ContactLaw& law, double reduced_mass) {
  const double zeta = damping_ratio(law.restitution);
  const double omega0 = std::sqrt(law.normal_stiffness / reduced_mass);
  // One step of d'' = -w0^2 d - 2 zeta w0 d' as integrator.hpp takes it (the dashpot sees
  // v_half + a dt/2) has the characteristic polynomial, h = w0 dt,
  //   l^3 - 2 l^2 + l + h^2 l^2 + h zeta (3 l^2 - 4 l + 1) = 0,
  // whose root l = -1 leaves the unit circle at h = 2 (sqrt(1 + 4 zeta^2) - 2 zeta). (The textbook
  // 2 (sqrt(1 + zeta^2) - zeta), for a dashpot fed the exact velocity, lets a bed resting at e =
  // 0.6 grow without bound between 0.86 and 1 of it; scripts/dashpot_predictor prints both.)
  double limit = 2.0 / omega0 * (std::sqrt(1.0 + 4.0 * zeta * zeta) - 2.0 * zeta);
  if (law.tangential_stiffness > 0.0 && law.friction > 0.0) {
    // rolling couples translation and rotation of a solid sphere: omega_t^2 = (7/2) k_t / m
    const double omega_t = std::sqrt(3.5 * law.tangential_stiffness / reduced_mass);
    limit = std::min(limit, 2.0 / omega_t);
  }
  return limit;
}

}  // namespace screendem
