// Derived quantities of the contact law against the N3 table (VALIDATION.md).

#include "contact/contact_law.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
}  // namespace screendem
