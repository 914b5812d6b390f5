// Derived quantities of the contact law against the N3 table (VALIDATION.md).

#include "solver/contact/contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace screendem {
namespace {

constexpr double mass = 2.61799e-4;  // N3 sphere

TEST(ContactLaw, DampingAndContactDurationMatchTheN3Table) {
  struct Row {
    double e, gamma, duration;
  };
  for (Row row : {Row{0.2, 14.7547, 5.71139e-5}, Row{0.6, 5.19362, 5.14992e-5},
                  Row{0.99, 0.103524, 5.08319e-5}, Row{1.0, 0.0, 5.08316e-5}}) {
    ContactLaw law{1e6, row.e, 2.0 / 7.0 * 1e6, 0.0, 0.0};
    EXPECT_NEAR(damping_per_sqrt_mass(law) * std::sqrt(mass), row.gamma, 1e-5 * row.gamma + 1e-12);
    EXPECT_NEAR(contact_duration(law, mass), row.duration, 1e-5 * row.duration);
  }
}

TEST(ContactLaw, StabilityLimitIsTwoOverOmegaWithoutDamping) {
  ContactLaw law{1e6, 1.0, 2.0 / 7.0 * 1e6, 0.0, 0.0};
  EXPECT_NEAR(stability_limit(law, mass), 2.0 * std::sqrt(mass / 1e6), 1e-12);  // 3.236e-5 s (X1)
  // with damping, the limit of the scheme the time step runs (the dashpot fed the predicted
  // velocity): 2 zeta where the textbook formula for an exact-velocity dashpot has zeta
  law.restitution = 0.6;
  const double zeta = damping_ratio(0.6);
  EXPECT_NEAR(stability_limit(law, mass),
              2.0 * std::sqrt(mass / 1e6) * (std::sqrt(1 + 4 * zeta * zeta) - 2 * zeta), 1e-12);
}

TEST(ContactLaw, StifferTangentialSpringLowersTheLimitWithFriction) {
  ContactLaw law{1e6, 1.0, 1e6, 0.5, 0.0};  // k_t = k_n: (7/2) k_t / m dominates
  EXPECT_NEAR(stability_limit(law, mass), 2.0 / std::sqrt(3.5e6 / mass), 1e-12);
}

TEST(ContactLaw, HertzModuliOfTwoEqualMaterials) {
  // E* = E / (2 (1 - nu^2)), G* = G / (2 (2 - nu)) with G = E / (2 (1 + nu))
  EXPECT_NEAR(effective_modulus(4.8e10, 0.2, 4.8e10, 0.2), 2.5e10, 1.0);
  EXPECT_NEAR(effective_shear_modulus(4.8e10, 0.2, 4.8e10, 0.2), 2e10 / 3.6, 1.0);
}

TEST(ContactLaw, HertzDurationAndLimitAtTheImpactSpeed) {
  ContactLaw law;
  law.model = ContactModel::hertz_mindlin;
  law.effective_modulus = 2.5e10, law.effective_shear_modulus = 2e10 / 3.6;
  law.restitution = 1.0;
  const Meeting glass{0.5 * 2800.0 * 4.0 / 3.0 * std::numbers::pi * 1e-6, 0.005, 10.0};
  const double overlap = hertz_max_overlap(law, glass);
  EXPECT_NEAR(overlap, 1.57436e-4, 1e-9);
  EXPECT_NEAR(contact_duration(law, glass), 2.9432 * overlap / 10.0, 1e-4 * 2.9432 * overlap / 10);
  // twice as fast: a contact 2^(-1/5) as long
  Meeting faster = glass;
  faster.speed = 20.0;
  EXPECT_NEAR(contact_duration(law, faster) / contact_duration(law, glass), std::pow(2.0, -0.2),
              1e-12);
  // undamped, frictionless: 2 / omega with the stiffness 2 E* sqrt(R* overlap_max)
  const double stiffness = 2.0 * 2.5e10 * std::sqrt(0.005 * overlap);
  EXPECT_NEAR(stability_limit(law, glass), 2.0 * std::sqrt(glass.reduced_mass / stiffness), 1e-15);
  // the damping coefficient per sqrt(m*) sqrt(a): 2 sqrt(5/6) zeta sqrt(2 E*)
  law.restitution = 0.5;
  EXPECT_NEAR(damping_per_sqrt_mass(law),
              2.0 * std::sqrt(5.0 / 6.0) * damping_ratio(0.5) * std::sqrt(5e10), 1e-6);
}

}  // namespace
}  // namespace screendem
