#include "solver/contact/contact_law.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace screendem {

double effective_modulus(double e1, double nu1, double e2, double nu2) {
  return 1.0 / ((1.0 - nu1 * nu1) / e1 + (1.0 - nu2 * nu2) / e2);
}

double effective_shear_modulus(double e1, double nu1, double e2, double nu2) {
  const double g1 = e1 / (2.0 * (1.0 + nu1)), g2 = e2 / (2.0 * (1.0 + nu2));
  return 1.0 / ((2.0 - nu1) / g1 + (2.0 - nu2) / g2);
}

double damping_ratio(double restitution) {
  const double log_e = std::log(restitution);
  return -log_e / std::sqrt(std::numbers::pi * std::numbers::pi + log_e * log_e);
}

double damping_per_sqrt_mass(const ContactLaw& law) {
  if (law.hertz())  // 2 sqrt(5/6) zeta sqrt(2 E*) (Tsuji et al. 1992; EDEM, LIGGGHTS)
    return 2.0 * std::sqrt(5.0 / 6.0) * damping_ratio(law.restitution) *
           std::sqrt(2.0 * law.effective_modulus);
  return 2.0 * damping_ratio(law.restitution) * std::sqrt(law.normal_stiffness);
}

double hertz_max_overlap(const ContactLaw& law, const Meeting& m) {
  return std::pow(15.0 * m.reduced_mass * m.speed * m.speed /
                      (16.0 * law.effective_modulus * std::sqrt(m.reduced_radius)),
                  0.4);
}

double contact_duration(const ContactLaw& law, const Meeting& m) {
  if (law.hertz()) {
    // t = 2 overlap_max / v times the integral of (1 - x^(5/2))^(-1/2) over 0..1, which is
    // (2/5) B(2/5, 1/2)
    const double integral = 0.4 * std::tgamma(0.4) * std::tgamma(0.5) / std::tgamma(0.9);  // 1.4716
    return 2.0 * integral * hertz_max_overlap(law, m) / m.speed;
  }
  const double gamma = damping_per_sqrt_mass(law) * std::sqrt(m.reduced_mass);
  const double half_rate = gamma / (2.0 * m.reduced_mass);
  return std::numbers::pi /
         std::sqrt(law.normal_stiffness / m.reduced_mass - half_rate * half_rate);
}

double stability_limit(const ContactLaw& law, const Meeting& m) {
  double zeta = damping_ratio(law.restitution);
  double kn = law.normal_stiffness, kt = law.tangential_stiffness;
  if (law.hertz()) {
    const double a = std::sqrt(m.reduced_radius * hertz_max_overlap(law, m));
    kn = 2.0 * law.effective_modulus * a;
    kt = 8.0 * law.effective_shear_modulus * a;
    zeta *= std::sqrt(5.0 / 6.0);
  }
  const double omega0 = std::sqrt(kn / m.reduced_mass);
  // One step of d'' = -w0^2 d - 2 zeta w0 d' as integrator.hpp takes it (the dashpot sees
  // v_half + a dt/2) has the characteristic polynomial, h = w0 dt,
  //   l^3 - 2 l^2 + l + h^2 l^2 + h zeta (3 l^2 - 4 l + 1) = 0,
  // whose root l = -1 leaves the unit circle at h = 2 (sqrt(1 + 4 zeta^2) - 2 zeta). (The textbook
  // 2 (sqrt(1 + zeta^2) - zeta), for a dashpot fed the exact velocity, lets a bed resting at e =
  // 0.6 grow without bound between 0.86 and 1 of it; scripts/dashpot_predictor prints both.)
  double limit = 2.0 / omega0 * (std::sqrt(1.0 + 4.0 * zeta * zeta) - 2.0 * zeta);
  if (kt > 0.0 && law.friction > 0.0) {
    // rolling couples translation and rotation of a solid sphere: omega_t^2 = (7/2) k_t / m
    const double omega_t = std::sqrt(3.5 * kt / m.reduced_mass);
    limit = std::min(limit, 2.0 / omega_t);
  }
  return limit;
}

double rayleigh_time(double radius, double density, double youngs_modulus, double poisson_ratio) {
  const double shear_modulus = youngs_modulus / (2.0 * (1.0 + poisson_ratio));
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) /
         (0.1631 * poisson_ratio + 0.8766);
}

}  // namespace screendem
