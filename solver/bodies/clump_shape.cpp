#include "solver/bodies/clump_shape.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace screendem {

ClumpTemplate builtin_template(const std::string& name, double aspect, int count) {
  ClumpTemplate t;
  t.name = name;
  if (name == "sphere") {
    t.members = {{{0, 0, 0}, 1.0}};
  } else if (name == "dimer") {
    if (!(aspect >= 1.0 && aspect <= 2.0))
      throw std::invalid_argument("dimer: aspect (length / width) must be in 1..2");
    const double a = aspect - 1.0;
    t.members = {{{-a, 0, 0}, 1.0}, {{a, 0, 0}, 1.0}};
  } else if (name == "tetra") {
    // corners of a regular tetrahedron with edge 2 (touching unit spheres)
    const double s = 1.0 / std::numbers::sqrt2;
    t.members = {{{1, 0, -s}, 1.0}, {{-1, 0, -s}, 1.0}, {{0, 1, s}, 1.0}, {{0, -1, s}, 1.0}};
  } else if (name == "cube8") {
    for (int k = 0; k < 8; ++k)
      t.members.push_back(
          {{k & 1 ? 0.75 : -0.75, k & 2 ? 0.75 : -0.75, k & 4 ? 0.75 : -0.75}, 1.0});
  } else if (name == "rod") {
    if (count < 2) throw std::invalid_argument("rod: count must be at least 2");
    for (int k = 0; k < count; ++k) t.members.push_back({{k - 0.5 * (count - 1), 0, 0}, 1.0});
  } else {
    throw std::invalid_argument("unknown built-in shape \"" + name +
                                "\"; built-in: sphere, dimer, tetra, cube8, rod");
  }
  return t;
}

double sphere_mass(double radius, double density) {
  return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

MassProperties mass_properties(const std::vector<MemberSphere>& members, int resolution) {
  if (members.empty()) throw std::invalid_argument("a clump needs at least one member sphere");
  Eigen::Vector3d lower = Eigen::Vector3d::Constant(INFINITY), upper = -lower;
  for (const auto& m : members) {
    lower = lower.cwiseMin(m.centre - Eigen::Vector3d::Constant(m.radius));
    upper = upper.cwiseMax(m.centre + Eigen::Vector3d::Constant(m.radius));
  }
  const double h = (upper - lower).maxCoeff() / resolution;
  int n[3];
  for (int a = 0; a < 3; ++a) n[a] = static_cast<int>(std::ceil((upper[a] - lower[a]) / h));
  // the members' exact moments (a sphere: V, V c, V (c c^T + r^2/5 1)), less what overlaps count
  // twice: only the voxels inside two or more members are integrated (touching or separate
  // members are exact)
  double volume = 0.0;
  Eigen::Vector3d first = Eigen::Vector3d::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const auto& m : members) {
    const double v = 4.0 / 3.0 * std::numbers::pi * m.radius * m.radius * m.radius;
    volume += v;
    first += v * m.centre;
    second += v * (m.centre * m.centre.transpose() +
                   0.2 * m.radius * m.radius * Eigen::Matrix3d::Identity());
  }
  const double cell = h * h * h;
  if (members.size() > 1)
    for (int i = 0; i < n[0]; ++i)
      for (int j = 0; j < n[1]; ++j)
        for (int k = 0; k < n[2]; ++k) {
          const Eigen::Vector3d p = lower + h * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
          int inside = 0;
          for (const auto& m : members)
            inside += (p - m.centre).squaredNorm() < m.radius * m.radius;
          if (inside < 2) continue;
          const double extra = (inside - 1) * cell;
          volume -= extra;
          first -= extra * p;
          second -= extra * p * p.transpose();
        }
  MassProperties r;
  r.resolution = resolution;
  r.volume = volume;
  r.centre = first / volume;
  // I = integral (|d|^2 1 - d d^T) with d about the centre of mass
  const Eigen::Matrix3d central = second - volume * r.centre * r.centre.transpose();
  r.inertia_per_density = central.trace() * Eigen::Matrix3d::Identity() - central;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(r.inertia_per_density);
  r.principal_moments = solver.eigenvalues();
  r.principal_axes = solver.eigenvectors();
  if (r.principal_axes.determinant() < 0) r.principal_axes.col(2) *= -1.0;
  r.volume_equivalent_diameter = std::cbrt(6.0 * volume / std::numbers::pi);
  // extents along the principal axes
  std::vector<double> extents;
  for (int a = 0; a < 3; ++a) {
    const Eigen::Vector3d e = r.principal_axes.col(a);
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& m : members) {
      lo = std::min(lo, (m.centre - r.centre).dot(e) - m.radius);
      hi = std::max(hi, (m.centre - r.centre).dot(e) + m.radius);
    }
    extents.push_back(hi - lo);
  }
  std::sort(extents.begin(), extents.end());
  r.sieve_diameter = extents[1];
  return r;
}

ClumpTemplate scaled_to(const ClumpTemplate& t, double diameter) {
  const MassProperties p = mass_properties(t.members);
  const double scale = diameter / p.volume_equivalent_diameter;
  ClumpTemplate s;
  s.name = t.name;
  for (const auto& m : t.members)
    s.members.push_back(
        {scale * p.principal_axes.transpose() * (m.centre - p.centre), scale * m.radius});
  return s;
}

}  // namespace screendem
