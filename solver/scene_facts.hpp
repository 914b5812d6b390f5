#pragma once
// Facts of a scene that several parts of the solver need, each computed in one place.

#include <cstddef>
#include <utility>
#include <vector>

#include "solver/scene/kernel_variant.hpp"
#include "solver/scene/scene.hpp"

namespace screendem {

// (radius, mass) of every kind of sphere the scene can hold: explicit, lattices and feed classes
// (a clump member with its whole clump's mass), sorted, each once.
std::vector<std::pair<double, double>> sphere_kinds(const Scene& scene);
// The largest distance of a member's centre from its clump's centre of mass over the clumps the
// scene can hold (0 without clumps): how far outside its owner's slab a member can lie.
double clump_reach(const Scene& scene);
bool scene_has_clumps(const Scene& scene);
// The kernel variant the scene needs.
KernelVariant choose_variant(const Scene& scene);
// Number of particles the scene starts with.
std::size_t particle_count(const Scene& scene);
// The Verlet skin the scene runs with: simulation.skin, or half the smallest radius.
double neighbour_skin(const Scene& scene);

}  // namespace screendem
