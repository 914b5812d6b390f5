#pragma once
// A rigid translation as a sum of harmonics, s(t) = sum_k A_k sin(2 pi f_k t + phase_k) e_k, with
// its analytic velocity and acceleration, which every contact with a moving surface uses
// (PHYSICS.md §2, §3): the deck's stroke (linear, circular, elliptical or any sum), shared by the
// wire mesh, the feed plate and the deck's walls, and a vibrating plane wall's own motion. The
// shortcuts below say how each named stroke is written as harmonics (README, "Deck motion").

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace screendem {

// One harmonic: A sin(2 pi f t + phase) e.
struct Harmonic {
  double amplitude = 0.0;              // A, m (>= 0, the config refuses negatives)
  double frequency = 0.0;              // f, Hz (>= 0)
  double phase = 0.0;                  // rad
  Eigen::Vector3d direction{0, 0, 1};  // e, unit

  bool moves() const { return amplitude > 0.0 && frequency > 0.0; }
  double omega() const { return 2.0 * std::numbers::pi * frequency; }
};

struct HarmonicMotion {
  std::vector<Harmonic> harmonics;  // none: at rest

  // A sin(2 pi f t) e: today's linear stroke and a vibrating wall.
  static HarmonicMotion linear(double amplitude, double frequency, const Eigen::Vector3d& e) {
    return {{{amplitude, frequency, 0.0, e}}};
  }
  // In the x-z plane, major half-axis a along (cos theta, 0, sin theta), minor half-axis b along
  // (-sin theta, 0, cos theta), a quarter period apart: s = a sin(wt) e_a + b sin(wt + sense pi/2)
  // e_b. sense = +1 moves the deck toward the discharge at the top of its path (with the flow),
  // -1 against it. b = 0 is the linear stroke along theta.
  static HarmonicMotion elliptical(double a, double b, double theta, double frequency, int sense) {
    const Eigen::Vector3d major(std::cos(theta), 0.0, std::sin(theta));
    const Eigen::Vector3d minor(-std::sin(theta), 0.0, std::cos(theta));
    return {{{a, frequency, 0.0, major}, {b, frequency, sense * 0.5 * std::numbers::pi, minor}}};
  }
  // A circle of radius R in the x-z plane: z = R sin(wt), x = R sin(wt - sense pi/2) (the
  // elliptical stroke with a = b = R at theta = 90 deg, written on the axes exactly).
  static HarmonicMotion circular(double radius, double frequency, int sense) {
    return {{{radius, frequency, 0.0, {0, 0, 1}},
             {radius, frequency, -sense * 0.5 * std::numbers::pi, {1, 0, 0}}}};
  }

  bool moves() const {
    for (const Harmonic& h : harmonics)
      if (h.moves()) return true;
    return false;
  }
  Eigen::Vector3d displacement(double t) const {
    Eigen::Vector3d s = Eigen::Vector3d::Zero();
    for (const Harmonic& h : harmonics)
      s += h.amplitude * std::sin(h.omega() * t + h.phase) * h.direction;
    return s;
  }
  Eigen::Vector3d velocity(double t) const {
    Eigen::Vector3d u = Eigen::Vector3d::Zero();
    for (const Harmonic& h : harmonics)
      u += h.amplitude * h.omega() * std::cos(h.omega() * t + h.phase) * h.direction;
    return u;
  }
  Eigen::Vector3d acceleration(double t) const {
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (const Harmonic& h : harmonics)
      a -= h.amplitude * h.omega() * h.omega() * std::sin(h.omega() * t + h.phase) * h.direction;
    return a;
  }
  // The highest and lowest frequency of the harmonics that move (0 at rest).
  double highest_frequency() const {
    double f = 0.0;
    for (const Harmonic& h : harmonics)
      if (h.moves()) f = std::max(f, h.frequency);
    return f;
  }
  double lowest_frequency() const {
    double f = 0.0;
    for (const Harmonic& h : harmonics)
      if (h.moves()) f = f > 0.0 ? std::min(f, h.frequency) : h.frequency;
    return f;
  }
  // A bound on |s(t)| at every t: the sum of the amplitudes.
  double reach() const {
    double r = 0.0;
    for (const Harmonic& h : harmonics) r += h.amplitude;
    return r;
  }
  // A bound on the speed |ds/dt|: the sum of A 2 pi f.
  double peak_speed() const {
    double v = 0.0;
    for (const Harmonic& h : harmonics) v += h.amplitude * h.omega();
    return v;
  }
};

}  // namespace screendem
