// The deck's motion as harmonics (geometry/harmonic_motion.hpp) and the point-mass model of a
// particle on it (geometry/throw_theory.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "solver/geometry/deck_pose.hpp"
#include "solver/geometry/harmonic_motion.hpp"
#include "solver/geometry/throw_theory.hpp"

namespace screendem {
namespace {

constexpr double pi = std::numbers::pi, g = 9.81;

// the velocity and acceleration are the derivatives of the displacement (central differences)
void expect_consistent(const HarmonicMotion& m) {
  const double h = 1e-6;
  for (double t : {0.0, 0.0123, 0.04, 0.3}) {
    const Eigen::Vector3d v = (m.displacement(t + h) - m.displacement(t - h)) / (2 * h);
    const Eigen::Vector3d a = (m.velocity(t + h) - m.velocity(t - h)) / (2 * h);
    EXPECT_LT((v - m.velocity(t)).norm(), 1e-6 * m.peak_speed()) << t;
    EXPECT_LT((a - m.acceleration(t)).norm(), 1e-5 * m.peak_speed() * 2 * pi * 15) << t;
  }
}

TEST(DeckMotion, TheShortcutsTraceTheirPaths) {
  const double r = 0.003, f = 15.0, w = 2 * pi * f;
  const HarmonicMotion circle = HarmonicMotion::circular(r, f, 1);
  for (double t = 0.0; t < 1.0 / f; t += 0.001) {
    const Eigen::Vector3d s = circle.displacement(t);
    EXPECT_NEAR(s.norm(), r, 1e-15);
    EXPECT_EQ(s.y(), 0.0);
  }
  // with the flow: at the top of the circle (w t = pi/2) the deck moves toward the discharge
  EXPECT_NEAR(circle.velocity(0.25 / f).x(), r * w, 1e-12);
  EXPECT_NEAR(HarmonicMotion::circular(r, f, -1).velocity(0.25 / f).x(), -r * w, 1e-12);
  // an ellipse: s . e_a / a and s . e_b / b on the unit circle, e_a at 30 deg
  const double a = 0.005, b = 0.002, theta = 30 * pi / 180;
  const HarmonicMotion ellipse = HarmonicMotion::elliptical(a, b, theta, f, 1);
  const Eigen::Vector3d ea(std::cos(theta), 0, std::sin(theta)),
      eb(-std::sin(theta), 0, std::cos(theta));
  for (double t = 0.0; t < 1.0 / f; t += 0.001) {
    const Eigen::Vector3d s = ellipse.displacement(t);
    EXPECT_NEAR(std::pow(s.dot(ea) / a, 2) + std::pow(s.dot(eb) / b, 2), 1.0, 1e-12);
  }
  // b = 0 is the linear stroke along theta, to the bit
  const HarmonicMotion flat = HarmonicMotion::elliptical(a, 0.0, theta, f, 1);
  const HarmonicMotion line = HarmonicMotion::linear(a, f, ea);
  for (double t : {0.0, 0.01, 0.0234}) EXPECT_EQ(flat.displacement(t), line.displacement(t));
  expect_consistent(circle);
  expect_consistent(ellipse);
  expect_consistent({{{0.002, 15.0, 0.3, {1, 0, 0}}, {0.001, 30.0, -1.0, {0, 0, 1}}}});
  EXPECT_FALSE(HarmonicMotion{}.moves());
  EXPECT_FALSE(HarmonicMotion::linear(0.0, 15.0, ea).moves());
}

// For the linear stroke the integrated point mass reproduces the closed form of PHYSICS.md §3
// (lift-off phase, K_v, mean transport velocity), with and without inclination.
TEST(PointMass, TheLinearStrokeGivesTheClosedFormThrowTheory) {
  for (double inclination : {0.0, 10.0})
    for (double frequency : {11.0, 13.0, 15.0, 16.0}) {  // 1 < K_v < 3.297
      ScreenSpec s;
      s.inclination_deg = inclination;
      const double beta = 45 * pi / 180;
      s.motion = HarmonicMotion::linear(0.004, frequency, {std::cos(beta), 0, std::sin(beta)});
      const ThrowTheory closed = *throw_theory(s, g);
      const PointMassTransport m =
          point_mass_transport(s.motion, s.deck_gravity(Eigen::Vector3d(0, 0, -g)));
      SCOPED_TRACE(testing::Message() << inclination << " deg, " << frequency << " Hz");
      EXPECT_NEAR(m.throw_number, closed.throw_number, 1e-5 * closed.throw_number);
      EXPECT_NEAR(m.lift_off_phase_deg, closed.lift_off_phase_deg, 1e-6);
      EXPECT_NEAR(m.transport_velocity, closed.transport_velocity,
                  1e-4 * closed.transport_velocity);
      EXPECT_NEAR(m.flights_per_period, 1.0, 1e-12);
      EXPECT_EQ(m.cross_velocity, 0.0);
    }
}

TEST(PointMass, BelowThrowNumberOneTheMassRidesWithTheDeck) {
  const HarmonicMotion m = HarmonicMotion::circular(0.001, 15.0, 1);  // R w^2 / g = 0.905
  const PointMassTransport p = point_mass_transport(m, {0, 0, -g});
  EXPECT_NEAR(p.throw_number, 0.001 * std::pow(2 * pi * 15, 2) / g, 1e-5);
  EXPECT_TRUE(std::isnan(p.lift_off_phase_deg));
  EXPECT_EQ(p.flights_per_period, 0.0);
  EXPECT_LT(std::fabs(p.transport_velocity), 1e-12);
}

// A circle thrown with the flow carries forward, against it back, at the same speed (mirror
// images on a flat deck); a sideways harmonic in phase with the throw carries across.
TEST(PointMass, TheSenseOfACircleSetsTheDirectionOfTransport) {
  const PointMassTransport with =
      point_mass_transport(HarmonicMotion::circular(0.003, 15.0, 1), {0, 0, -g});
  const PointMassTransport against =
      point_mass_transport(HarmonicMotion::circular(0.003, 15.0, -1), {0, 0, -g});
  EXPECT_GT(with.transport_velocity, 0.05);
  EXPECT_NEAR(against.transport_velocity, -with.transport_velocity, 1e-6 * with.transport_velocity);
  EXPECT_NEAR(with.lift_off_phase_deg, std::asin(g / (0.003 * std::pow(2 * pi * 15, 2))) * 180 / pi,
              1e-6);
  HarmonicMotion sideways = HarmonicMotion::linear(0.004, 15.0, {0, 0, 1});
  sideways.harmonics.push_back({0.002, 15.0, 0.0, {0, 1, 0}});
  const PointMassTransport across = point_mass_transport(sideways, {0, 0, -g});
  EXPECT_GT(across.cross_velocity, 0.05);
  EXPECT_LT(std::fabs(across.transport_velocity), 1e-12);
}

// A rocking deck's pose: a deck point carried to the lab and back is itself, the deck's velocity
// at a lab point is the time derivative of that point's position, and a far pivot with a tiny
// angle is a translation along x (what the point-mass model sees of it too).
TEST(DeckPose, RockingMapsDeckPointsBothWaysAndMovesThemAtTheirVelocity) {
  const HarmonicMotion stroke =
      HarmonicMotion::linear(0.004, 15.0, {std::sqrt(0.5), 0, std::sqrt(0.5)});
  const Rocking rocking{0.5 * pi / 180, 15.0, 0.3, -0.4, -0.7};
  const double xd = 0.35, zd = 0.02, h = 1e-7;
  for (double t : {0.0, 0.011, 0.05}) {
    const DeckPose pose = DeckPose::at(stroke, rocking, t);
    ASSERT_TRUE(pose.rocks);
    const Eigen::Vector3d lab = Eigen::Vector3d(xd, 0, zd) + pose.displacement_of(xd, zd);
    double bx, bz;
    pose.to_deck(lab.x(), lab.z(), bx, bz);
    EXPECT_NEAR(bx, xd, 1e-15);
    EXPECT_NEAR(bz, zd, 1e-15);
    const Eigen::Vector3d velocity =
        (DeckPose::at(stroke, rocking, t + h).displacement_of(xd, zd) -
         DeckPose::at(stroke, rocking, t - h).displacement_of(xd, zd)) /
        (2 * h);
    EXPECT_LT((velocity - pose.velocity_of(xd, zd)).norm(), 1e-7) << t;
    double nx = 0.0, nz = 1.0;  // the deck's normal, turned with it
    pose.turn_to_lab(nx, nz);
    EXPECT_NEAR(nx, std::sin(rocking.angle(t)), 1e-15);
  }
  // without rocking, the pose is the stroke's shift, bit for bit
  const DeckPose still = DeckPose::at(stroke, Rocking{}, 0.011);
  double x, z;
  still.to_deck(0.3, 0.01, x, z);
  EXPECT_EQ(x, 0.3 - stroke.displacement(0.011).x());
  EXPECT_EQ(z, 0.01 - stroke.displacement(0.011).z());
  // a pivot 1000 m below turning 3e-6 rad: the stroke plus 3 mm along x
  const Rocking far{0.003 / 1000.0, 15.0, 0.0, 0.0, -1000.0};
  HarmonicMotion with_x = stroke;
  with_x.harmonics.push_back({0.003, 15.0, 0.0, {1, 0, 0}});
  const PointMassTransport a = point_mass_transport(stroke, far, 0.0, 0.0, {0, 0, -g});
  const PointMassTransport b = point_mass_transport(with_x, {0, 0, -g});
  EXPECT_NEAR(a.transport_velocity, b.transport_velocity, 1e-3 * b.transport_velocity);
  // (the rocking's centripetal part, theta'^2 1000 m, is 3e-6 of the throw)
  EXPECT_NEAR(a.throw_number, b.throw_number, 1e-5 * b.throw_number);
}

}  // namespace
}  // namespace screendem
