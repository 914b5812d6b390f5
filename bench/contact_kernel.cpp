// Google Benchmark of the particle-particle contact kernel alone, on the settled bed, with and
// without friction; reports particle-steps per second of the kernel as "items_per_second".

#include <benchmark/benchmark.h>

#include "bed_scene.hpp"
#include "contact/pair_contact.hpp"
#include "simulation.hpp"

namespace {

using namespace screendem;

const Simulation& settled_bed() {
  static Simulation sim = [] {
    Simulation s(bench::bed_scene(4));
    s.advance(4000);
    return s;
  }();
  return sim;
}

template <bool Friction>
void contact_kernel(benchmark::State& state) {
  ParticleStore particles = settled_bed().particles();
  NeighbourList list = settled_bed().neighbours();
  const Scene scene = bench::bed_scene(4);
  PairConstants c{scene.particle_law, 1e-5, {0.198, 0.198, 0.1}, {1.0 / 0.198, 1.0 / 0.198, 0.0}};
  for (auto _ : state) {
    for (std::uint32_t i = 0; i < particles.size(); ++i) {
      ContactSum sum;
      pair_contacts<Friction, false>(i, particles, list, c, sum);
      particles.fx[i] = sum.fx;
      particles.fy[i] = sum.fy;
      particles.fz[i] = sum.fz;
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * particles.size()));
}

BENCHMARK(contact_kernel<true>)->Name("pair_contacts/friction")->Unit(benchmark::kMicrosecond);
BENCHMARK(contact_kernel<false>)->Name("pair_contacts/frictionless")->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
