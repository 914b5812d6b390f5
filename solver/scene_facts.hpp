#pragma once
// Facts of a scene that several parts of the solver need, each computed in one place.

#include <cstddef>
#include <utility>
#include <vector>

#include "solver/scene/kernel_variant.hpp"
#include "solver/scene/scene.hpp"

namespace screendem {

// A kind of sphere the scene can hold: its radius, the mass its contacts see (a clump member's is
// its whole clump's) and its material.
struct SphereKind {
  double radius = 0.0, mass = 0.0;
  int material = 0;
  auto operator<=>(const SphereKind&) const = default;
};
// Every kind of sphere the scene can hold: explicit, lattices and feed classes, sorted, each once.
std::vector<SphereKind> sphere_kinds(const Scene& scene);
// The largest distance of a member's centre from its clump's centre of mass over the clumps the
// scene can hold (0 without clumps): how far outside its owner's slab a member can lie.
double clump_reach(const Scene& scene);
bool scene_has_clumps(const Scene& scene);
// Every contact law of the scene: the particles', [contact.wall]'s, each surface's against each
// material, each pair of particle materials'.
std::vector<const ContactLaw*> scene_laws(const Scene& scene);
// Whether any of them is Hertz-Mindlin (the impact speed and the Rayleigh time then matter).
bool uses_hertz(const Scene& scene);
// The kernel variant the scene needs.
KernelVariant choose_variant(const Scene& scene);
// Number of particles the scene starts with.
std::size_t particle_count(const Scene& scene);
// The Verlet skin the scene runs with: simulation.skin, or half the smallest radius.
double neighbour_skin(const Scene& scene);

}  // namespace screendem
