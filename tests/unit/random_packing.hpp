#pragma once
// A dense random polydisperse packing for the pair kernel's tests.

#include <random>

#include "solver/contact/pair_contact.hpp"

namespace screendem::test_support {

struct Packing {
  ParticleStore p;
  NeighbourList list;
  PairConstants constants{};
};

// Polydisperse spheres in a periodic box, dense enough that most have several contacts, with
// random velocities and random springs (the same spring, negated, on both sides of a pair); the
// store holds the columns `held` (zeros).
inline Packing random_packing(std::size_t n, std::uint64_t seed,
                              const ParticleStore::Columns& held = {}) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Packing k;
  const double side = 0.012;
  CellBox box{{0, 0, 0}, {side, side, side}, {true, true, false}};
  k.p.set_columns(held);
  k.p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    k.p.x[i] = side * u(rng), k.p.y[i] = side * u(rng), k.p.z[i] = side * u(rng);
    k.p.radius[i] = 0.0008 + 0.0004 * u(rng);
    k.p.mass[i] = 1e-5 * (1.0 + u(rng));
    k.p.inv_inertia[i] = 1e9 * (1.0 + u(rng));
    k.p.id[i] = 5000 + 3 * (n - i);
    double v[6];
    for (int c = 0; c < 3; ++c) v[c] = u(rng) - 0.5;
    for (int c = 3; c < 6; ++c) v[c] = 100.0 * (u(rng) - 0.5);
    k.p.set_predicted_velocity(i, v[0], v[1], v[2], v[3], v[4], v[5]);
  }
  NeighbourSearch search(box, 0.0003, 0.0012);
  search.rebuild(k.p, k.list);
  for (std::uint32_t i = 0; i < k.p.size(); ++i)
    for (std::uint32_t e = k.list.offset[i]; e < k.list.offset[i + 1]; ++e) {
      if (!sets_pair(i, k.list.partner[e], 0))
        continue;  // each pair once (the other side reads -s)
      const double sx = 1e-5 * (u(rng) - 0.5), sy = 1e-5 * (u(rng) - 0.5);
      set_spring(k.list, i, e, {sx, sy, 1e-5 * (u(rng) - 0.5)});
    }
  k.constants.law = ContactLaw{1e4, 0.5, 2.0 / 7.0 * 1e4, 0.5, 0.05};
  k.constants.damping_per_sqrt_mass = 0.3;
  k.constants.dt = 1e-6;
  k.constants.box.length = {side, side, side};
  k.constants.box.inv_length = search.inv_length();
  return k;
}

}  // namespace screendem::test_support
