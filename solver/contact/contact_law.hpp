#pragma once
// The linear spring-dashpot law with a Coulomb-capped tangential spring (PHYSICS.md §2): its
// parameters and the quantities derived from them (damping, contact duration, stability limits).

namespace screendem {

struct ContactLaw {
  double normal_stiffness = 0.0;      // k_n, N/m
  double restitution = 1.0;           // e in (0, 1]
  double tangential_stiffness = 0.0;  // k_t, N/m
  double friction = 0.0;              // Coulomb mu
  double rolling_friction = 0.0;      // mu_r (dimensionless, times r_eff |F_n|)
};

// zeta = -ln e / sqrt(pi^2 + ln^2 e)
double damping_ratio(double restitution);
// gamma_n = damping_per_sqrt_mass * sqrt(m*), i.e. 2 zeta sqrt(k_n)
double damping_per_sqrt_mass(const ContactLaw& law);
// T_c = pi / sqrt(k/m* - (gamma/2m*)^2), s
double contact_duration(const ContactLaw& law, double reduced_mass);
// Largest stable step of the normal mode as the time step integrates it (velocity Verlet, the
// dashpot fed the velocity predicted at the end of the step), (2/omega0)(sqrt(1+4 zeta^2) - 2
// zeta), and of the tangential mode of a solid sphere, 2/sqrt((7/2) k_t/m); the smaller of the two,
// s.
double stability_limit(const ContactLaw& law, double reduced_mass);

}  // namespace screendem
