// Clump templates, their mass properties (bodies/clump_shape.hpp) and the free rotation of a rigid
// body (bodies/free_rotation.hpp): C1 of VALIDATION.md and analytic unions of spheres.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/bodies/clump_shape.hpp"
#include "solver/bodies/free_rotation.hpp"

namespace screendem {
namespace {

constexpr double pi = std::numbers::pi;

TEST(ClumpMass, TwoTouchingSpheresMatchC1) {
  // C1: r = 1 mm each, rho = 2500: m = 2.0944e-5 kg, I_axial = 8.37758e-12, I_perp = 2.93215e-11
  const double r = 1e-3, rho = 2500.0;
  const MassProperties p = mass_properties({{{-r, 0, 0}, r}, {{r, 0, 0}, r}});
  EXPECT_NEAR(rho * p.volume, 2.0944e-5, 0.005 * 2.0944e-5);
  EXPECT_NEAR(rho * p.principal_moments[0], 8.37758e-12, 0.005 * 8.37758e-12);
  EXPECT_NEAR(rho * p.principal_moments[1], 2.93215e-11, 0.005 * 2.93215e-11);
  EXPECT_NEAR(rho * p.principal_moments[2], 2.93215e-11, 0.005 * 2.93215e-11);
  EXPECT_NEAR(p.centre.norm(), 0.0, 1e-9);
  EXPECT_NEAR(std::fabs(p.principal_axes.col(0).x()), 1.0, 1e-9);  // the axial axis is x
  EXPECT_NEAR(p.sieve_diameter, 2 * r, 1e-12);
}

TEST(ClumpMass, OverlappingSpheresCountTheLensOnce) {
  // two unit spheres 1 apart: the lens of two caps of height h = 1/2 is counted once
  const double d = 1.0, h = 1.0 - d / 2;
  const MassProperties p = mass_properties(builtin_template("dimer", 1.5).members);
  const double sphere = 4.0 / 3.0 * pi, lens = pi * (4 + d) * (2 - d) * (2 - d) / 12;
  EXPECT_NEAR(p.volume, 2 * sphere - lens, 0.005 * (2 * sphere - lens));
  // axial moment: two spheres' 2/5 V r^2 minus the lens (two caps, each pi h^3 (20 - 15 h + 3 h^2)
  // / 30)
  const double cap = pi * h * h * h * (20 - 15 * h + 3 * h * h) / 30;
  const double axial = 2 * 0.4 * sphere - 2 * cap;
  EXPECT_NEAR(p.principal_moments[0], axial, 0.005 * axial);
  EXPECT_NEAR(p.sieve_diameter, 2.0, 1e-12);
}

TEST(ClumpMass, BuiltInShapesScaleToTheirVolumeEquivalentDiameter) {
  for (const char* name : {"sphere", "dimer", "tetra", "cube8", "rod"}) {
    const ClumpTemplate t = scaled_to(builtin_template(name), 0.01);
    const MassProperties p = mass_properties(t.members);
    // integrated again on the turned template's own grid: equal to the integration's accuracy
    EXPECT_NEAR(p.volume_equivalent_diameter, 0.01, 1e-3 * 0.01) << name;
    EXPECT_NEAR(p.centre.norm(), 0.0, 1e-3 * 0.01) << name;
    // in the principal frame the inertia tensor is diagonal
    const Eigen::Matrix3d off =
        p.inertia_per_density - Eigen::Matrix3d(p.inertia_per_density.diagonal().asDiagonal());
    EXPECT_LT(off.norm(), 1e-3 * p.inertia_per_density.norm()) << name;
  }
  const MassProperties sphere = mass_properties(builtin_template("sphere").members);
  EXPECT_NEAR(sphere.volume, 4.0 / 3.0 * pi, 0.005 * 4.0 / 3.0 * pi);
  EXPECT_NEAR(sphere.principal_moments[0], 0.4 * 4.0 / 3.0 * pi, 0.005 * 0.4 * 4.0 / 3.0 * pi);
  EXPECT_THROW(builtin_template("dimer", 2.5), std::invalid_argument);
  EXPECT_THROW(builtin_template("banana"), std::invalid_argument);
}

TEST(C1, FreeClumpPrecessesAboutLAndKeepsItsMomentumAndEnergy) {
  // the C1 clump with omega_axial = 10 rad/s and omega_perp = 5 rad/s: the axis precesses about L
  // at |L| / I_perp = 5.7588 rad/s; over 1000 turns |L| and the energy drift less than 1e-6
  RigidRotation body;
  body.inertia = {8.37758e-12, 2.93215e-11, 2.93215e-11};
  body.momentum_body = body.inertia.cwiseProduct(Eigen::Vector3d(10.0, 5.0, 0.0));
  const Eigen::Vector3d L = body.momentum_lab();
  const double energy = body.energy(), momentum = L.norm();
  const double precession = momentum / body.inertia[1];
  EXPECT_NEAR(precession, 5.7588, 1e-4);
  const double dt = 1e-4, turns = 1000, duration = turns * 2 * pi / precession;
  const auto steps = static_cast<long>(duration / dt);
  // the axis's angle about L, unwrapped, against time
  const Eigen::Vector3d l = L.normalized();
  const Eigen::Vector3d u = l.unitOrthogonal(), v = l.cross(u);
  auto axis_angle = [&] {
    const Eigen::Vector3d axis = body.orientation * Eigen::Vector3d::UnitX();
    return std::atan2(axis.dot(v), axis.dot(u));
  };
  double angle = 0.0, last = axis_angle(), worst_momentum = 0.0, worst_energy = 0.0;
  for (long s = 1; s <= steps; ++s) {
    body.drift(dt);
    if (s % 16 != 0 && s != steps) continue;  // sampled: the axis turns 0.01 rad in 16 steps
    const double now = axis_angle();
    angle += std::remainder(now - last, 2 * pi);
    last = now;
    worst_momentum = std::max(worst_momentum, std::fabs(body.momentum_lab().norm() / momentum - 1));
    worst_energy = std::max(worst_energy, std::fabs(body.energy() / energy - 1));
  }
  EXPECT_LT(worst_momentum, 1e-6);
  EXPECT_LT(worst_energy, 1e-6);
  EXPECT_LT((body.momentum_lab() - L).norm(), 1e-6 * momentum);  // L stays fixed in the lab
  EXPECT_NEAR(angle / (static_cast<double>(steps) * dt), precession, 1e-4 * precession);
}

}  // namespace
}  // namespace screendem
