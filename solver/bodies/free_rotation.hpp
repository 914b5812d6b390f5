#pragma once
// Rotation of a rigid body (PHYSICS.md §1): unit quaternion q (body to lab) and the angular
// momentum, advanced by the symplectic splitting of Dullweber, Leimkuhler and McLachlan (1997):
// the free-rotor flow is composed of exact rotations about the principal axes,
// R1(h/2) R2(h/2) R3(h) R2(h/2) R1(h/2). Each sub-step is a rotation, so |L| is kept to round-off,
// and the energy error stays bounded (second order, no drift), unlike Euler on the quaternion.

#include <Eigen/Geometry>
#include <cmath>

namespace screendem {

struct RigidRotation {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // body frame -> lab frame
  Eigen::Vector3d momentum_body{0, 0, 0};  // angular momentum in the body's principal frame
  Eigen::Vector3d inertia{1, 1, 1};        // principal moments, kg m^2

  Eigen::Vector3d angular_velocity_body() const { return momentum_body.cwiseQuotient(inertia); }
  Eigen::Vector3d angular_velocity_lab() const { return orientation * angular_velocity_body(); }
  Eigen::Vector3d momentum_lab() const { return orientation * momentum_body; }
  double energy() const { return 0.5 * momentum_body.dot(angular_velocity_body()); }

  // Adds a lab-frame torque impulse (torque * time).
  void kick(const Eigen::Vector3d& torque_impulse_lab) {
    momentum_body += orientation.conjugate() * torque_impulse_lab;
  }

  // The torque-free motion over dt.
  void drift(double dt) {
    rotate_about(0, 0.5 * dt);
    rotate_about(1, 0.5 * dt);
    rotate_about(2, dt);
    rotate_about(1, 0.5 * dt);
    rotate_about(0, 0.5 * dt);
    orientation.normalize();
  }

 private:
  // The exact flow of the part of the energy L_a^2 / (2 I_a) over time h: the body turns about its
  // axis a by phi = h L_a / I_a, and the body-frame momentum turns the opposite way.
  void rotate_about(int a, double h) {
    const double phi = h * momentum_body[a] / inertia[a];
    const Eigen::Vector3d axis = Eigen::Vector3d::Unit(a);
    const Eigen::AngleAxisd turn(phi, axis);
    momentum_body = turn.inverse() * momentum_body;
    orientation = orientation * Eigen::Quaterniond(turn);
  }
};

}  // namespace screendem
