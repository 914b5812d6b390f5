// bench_variants: what each piece of physics costs, and that a scene pays only for what it uses
// (issue 15 §4). The resting bed of bed_scene.hpp (4 layers, 8,100 spheres), settled, in variants
// that each add or drop one thing - friction, rolling resistance, a vibrating floor, the clump path
// (every sphere a clump of one), the canonical order, the Hertz-Mindlin law, cohesion by a surface
// energy or by liquid bridges, particles of two materials meeting by three laws - timed alternately
// in chunks in one run, so that the ratios to the base (spheres, friction, static floor, one rank)
// are measured on the same machine minute. The kernel a variant gets is chosen by one dispatch at
// start-up (KernelVariant): what a scene does not have is not compiled into its loop. Usage:
// bench_variants [timed_steps=1000] [rounds=4] [settle_seconds=0.05] Prints one line per variant:
// name, kernel variant, PSPS (median of the rounds), ratio to the base.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "bed_scene.hpp"
#include "solver/bodies/clump_shape.hpp"
#include "solver/simulation.hpp"

namespace {

using namespace screendem;

// The bed's spheres as explicit particles at the lattice's own positions, unjittered (the jitter's
// generator belongs to the lattice), of material (i + j + k) % materials.
Scene as_particles(Scene s, int materials) {
  const LatticeSpec l = s.lattices.front();
  s.lattices.clear();
  while (static_cast<int>(s.materials.size()) < materials) {
    Material m = s.materials.front();
    m.name += std::to_string(s.materials.size());
    s.materials.push_back(m);
  }
  for (int i = 0; i < l.counts[0]; ++i)
    for (int j = 0; j < l.counts[1]; ++j)
      for (int k = 0; k < l.counts[2]; ++k) {
        ParticleSpec p;
        p.position = l.origin + l.spacing * Eigen::Vector3d(i, j, k);
        p.radius = l.radius;
        p.material = (i + j + k) % materials;
        s.particles.push_back(p);
      }
  return s;
}

// The bed with every sphere a clump of one member: the same contacts through the clump path.
Scene as_clumps(Scene s) {
  ClumpTemplate sphere = builtin_template("sphere");
  sphere.name = "sphere";
  s = as_particles(s, 1);
  s.shapes = {sphere};
  for (ParticleSpec& p : s.particles) p.shape = 0, p.diameter = 2.0 * p.radius;
  return s;
}

struct Variant {
  std::string name;
  Scene scene;
};

}  // namespace

int main(int argc, char** argv) {
  const long steps = argc > 1 ? std::atol(argv[1]) : 1000;
  const int rounds = argc > 2 ? std::atoi(argv[2]) : 4;
  const double settle = argc > 3 ? std::atof(argv[3]) : 0.05;

  std::vector<Variant> variants;
  const Scene base = bench::bed_scene(4);
  variants.push_back({"base: spheres, friction, static floor", base});
  {
    Scene s = base;
    s.particle_law.friction = s.wall_law.friction = 0.0;
    variants.push_back({"friction off", s});
  }
  {
    Scene s = base;
    s.particle_law.rolling_friction = s.wall_law.rolling_friction = 0.02;
    variants.push_back({"rolling resistance on", s});
  }
  {
    Scene s = base;
    // a floor vibrating by a nanometre: the moving-wall kernel on the same bed
    s.walls.front().motion = HarmonicMotion::linear(1e-9, 15.0, {0, 0, 1});
    variants.push_back({"vibrating floor", s});
  }
  variants.push_back({"clumps of one sphere", as_clumps(base)});
  {
    Scene s = base;
    s.canonical_order = false;
    variants.push_back({"each pair once (not canonical)", s});
  }
  {
    // Hertz-Mindlin with E* = 3e8 Pa: the bottom layer's static overlap about the linear law's
    Scene s = base;
    const double youngs = 5.6e8, poisson = 0.25;
    for (ContactLaw* law : {&s.particle_law, &s.wall_law}) {
      law->model = ContactModel::hertz_mindlin;
      law->effective_modulus = effective_modulus(youngs, poisson, youngs, poisson);
      law->effective_shear_modulus = effective_shear_modulus(youngs, poisson, youngs, poisson);
    }
    variants.push_back({"Hertz-Mindlin", s});
  }
  {
    // a surface energy whose pull (1.5 pi gamma R* = 0.47 mN) is 0.6 of a sphere's weight
    Scene s = base;
    s.cohesion.model = CohesionModel::surface_energy;
    s.cohesion.surface_energy = 0.1;
    variants.push_back({"cohesion: surface energy", s});
  }
  {
    // water bridges of 0.1 mm^3 (0.3 % of a sphere's volume) pulling with up to 1.1 weights:
    // rupture at 0.46 mm, a quarter of the radius, which the list reaches beyond contact
    Scene s = base;
    s.cohesion.model = CohesionModel::liquid_bridge;
    s.cohesion.liquid_volume = 1e-10;
    s.cohesion.surface_tension = 0.072;
    s.cohesion.contact_angle = 0.0;
    variants.push_back({"cohesion: liquid bridges", s});
  }

  {
    // two materials in a checkerboard meeting by three laws (PairLaws), against the same
    // explicit, unjittered bed with one law: what grouping the entries by law costs
    const Scene one = as_particles(base, 1);
    variants.push_back({"explicit spheres, one law", one});
    Scene s = as_particles(base, 2);
    ContactLaw soft = s.particle_law, softer = s.particle_law;
    soft.normal_stiffness *= 0.5, soft.tangential_stiffness *= 0.5, soft.restitution = 0.4;
    softer.normal_stiffness *= 0.25, softer.tangential_stiffness *= 0.25, softer.friction = 0.8;
    s.pair_laws.laws = {s.particle_law, soft, softer};
    s.pair_laws.law_of = {0, 1, 1, 2};
    s.pair_laws.materials = 2;
    variants.push_back({"two materials, three laws", s});
  }

  std::vector<Simulation> sims;
  for (const auto& v : variants) {
    sims.emplace_back(v.scene);
    sims.back().advance(static_cast<std::int64_t>(settle / sims.back().time_step() + 0.5));
  }
  std::vector<std::vector<double>> psps(variants.size());
  for (int r = 0; r < rounds; ++r)
    for (std::size_t k = 0; k < sims.size(); ++k) {
      const auto start = std::chrono::steady_clock::now();
      sims[k].advance(steps);
      const double wall =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      psps[k].push_back(static_cast<double>(sims[k].particles().size()) *
                        static_cast<double>(steps) / wall);
    }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
  };
  const double reference = median(psps.front());
  std::printf("%-34s %-58s %12s %8s\n", "variant", "kernel", "PSPS", "ratio");
  for (std::size_t k = 0; k < sims.size(); ++k)
    std::printf("%-34s %-58s %12.4g %8.3f\n", variants[k].name.c_str(),
                sims[k].variant().name().c_str(), median(psps[k]), median(psps[k]) / reference);
  return 0;
}
