#pragma once
// Multi-sphere clump templates (PHYSICS.md §1): member spheres in the body frame, the built-in
// shapes, and the mass properties of their union (overlaps counted once) by voxel integration.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace screendem {

struct MemberSphere {
  Eigen::Vector3d centre{0, 0, 0};
  double radius = 0.0;
};

// A template as given; clump_shape() scales it to a class's volume-equivalent diameter.
struct ClumpTemplate {
  std::string name;
  std::vector<MemberSphere> members;
};

// Built-in templates, members of radius 1 before scaling:
//   sphere; dimer (aspect = length / width, 1..2: two spheres 2 (aspect - 1) apart); tetra (four
//   touching spheres at a tetrahedron's corners); cube8 (2 x 2 x 2 spheres 1.5 apart, overlapping);
//   rod (count spheres in a row, 1 apart). Throws std::invalid_argument on a bad parameter.
ClumpTemplate builtin_template(const std::string& name, double aspect = 1.5, int count = 4);

struct MassProperties {
  double volume = 0.0;                  // m^3
  Eigen::Vector3d centre{0, 0, 0};      // centre of mass in the template's frame
  Eigen::Matrix3d inertia_per_density;  // about the centre of mass, m^5 (times density: kg m^2)
  Eigen::Vector3d principal_moments{0, 0, 0};  // per density, ascending
  Eigen::Matrix3d principal_axes;              // columns, right-handed
  double volume_equivalent_diameter = 0.0;     // (6 V / pi)^(1/3)
  double sieve_diameter = 0.0;                 // the second largest extent along the principal axes
  int resolution = 0;                          // voxels along the longest extent
};

// The union of the members: the spheres' exact moments, less the overlaps (counted more than once),
// which are integrated on a grid of `resolution` voxels along the longest extent of the bounding
// box (midpoint rule). Members that only touch are exact; overlaps come to about 0.1 % at 200.
MassProperties mass_properties(const std::vector<MemberSphere>& members, int resolution = 200);
// The mass of a sphere, kg (every sphere's mass in the scene comes from here).
double sphere_mass(double radius, double density);

// The template moved to its centre of mass, turned to its principal axes and scaled so that its
// volume-equivalent diameter is `diameter`.
ClumpTemplate scaled_to(const ClumpTemplate& t, double diameter);

}  // namespace screendem
