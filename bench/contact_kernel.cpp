// Google Benchmark of the particle-particle contact kernel alone, as the time loop calls it (blocks
// of particles), on a settled 4-layer bed, with and without friction; "items_per_second" is
// particles per second of the kernel.

#include <benchmark/benchmark.h>

#include "bed_scene.hpp"
#include "solver/contact/pair_contact.hpp"
#include "solver/simulation.hpp"

namespace {

using namespace screendem;

const Simulation& settled_bed() {
  static Simulation sim = [] {
    Simulation s(bench::bed_scene(4));
    s.advance(10000);  // 0.1 s: at rest
    return s;
  }();
  return sim;
}

// The bed's pair constants: its law, the step, the periodic box of bench::bed_scene(4).
PairConstants bed_constants() {
  const ContactLaw law = bench::bed_scene(4).particle_law;
  return {law,
          1e-5,
          {{0.198, 0.198, 0.1}, {1.0 / 0.198, 1.0 / 0.198, 0.0}},
          nullptr,
          damping_per_sqrt_mass(law)};
}

template <bool Friction, bool Once = true>
void contact_kernel(benchmark::State& state) {
  ParticleStore particles = settled_bed().particles();
  NeighbourList list = settled_bed().neighbours();
  const PairConstants c = bed_constants();
  PairBlockScratch scratch;
  const auto block = static_cast<std::uint32_t>(state.range(0));
  std::vector<ContactSum> sums(block);
  const auto n = static_cast<std::uint32_t>(particles.size());
  for (auto _ : state) {
    for (std::uint32_t first = 0; first < n; first += block) {
      const std::uint32_t last = std::min(n, first + block);
      pair_contacts_block<Friction, false, Once>(first, last, particles, list, c, scratch,
                                                 sums.data());
      for (std::uint32_t i = first; i < last; ++i) particles.fx[i] = sums[i - first].fx;
    }
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * particles.size()));
}

// The touch test alone (pass 1 of the kernel) over the whole bed's list, in each vector width.
template <int Lanes>
void touch_test_bed(benchmark::State& state) {
  const ParticleStore& particles = settled_bed().particles();
  NeighbourList list = settled_bed().neighbours();
  const auto count = static_cast<std::uint32_t>(list.entries());
  const std::vector<std::uint32_t> owner = owners_of_entries(list);
  std::vector<std::uint32_t> touches(count);
  const PeriodicBox box{{0.198, 0.198, 0.1}, {1.0 / 0.198, 1.0 / 0.198, 0.0}};
  for (auto _ : state) {
#if defined(__AVX512F__)
    if constexpr (Lanes == 8)
      touch_test_lanes<8>(particles.view.data(), owner.data(), list.partner.data(), count, box,
                          touches.data());
    else
#endif
#if defined(__AVX2__)
        if constexpr (Lanes == 4)
      touch_test_lanes<4>(particles.view.data(), owner.data(), list.partner.data(), count, box,
                          touches.data());
    else
#endif
      touch_test_portable(particles.view.data(), owner.data(), list.partner.data(), count, box,
                          touches.data());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * particles.size()));
}
BENCHMARK(touch_test_bed<1>)->Name("touch_test/portable")->Unit(benchmark::kMicrosecond);
#if defined(__AVX2__)
BENCHMARK(touch_test_bed<4>)->Name("touch_test/avx2")->Unit(benchmark::kMicrosecond);
#endif
#if defined(__AVX512F__)
BENCHMARK(touch_test_bed<8>)->Name("touch_test/avx512")->Unit(benchmark::kMicrosecond);
#endif

// Pass 2 alone (the contacts of the touching entries, each pair from both sides) over the whole
// bed's list, in each vector width.
template <int Lanes>
void entry_forces_bed(benchmark::State& state) {
  const ParticleStore& particles = settled_bed().particles();
  const NeighbourList& list = settled_bed().neighbours();
  const auto count = static_cast<std::uint32_t>(list.entries());
  const std::vector<std::uint32_t> owner = owners_of_entries(list);
  std::vector<std::uint32_t> touches(count), entry(count + 16);
  NeighbourList springs = list;
  const PairConstants c = bed_constants();
  touch_test_portable(particles.view.data(), owner.data(), list.partner.data(), count, c.box,
                      touches.data());
  PairBlockScratch release;
  release.reserve(count);
  release_springs(touches.data(), owner.data(), list.partner.data(), 0, springs.pair.data(), count,
                  springs, release);
  const std::uint32_t touching = compact_flagged(touches.data(), count, 0, entry.data());
  PairBlockScratch results;
  results.reserve(touching);
  const EntryForceArrays a = results.arrays(springs, 0);
  for (auto _ : state) {
#if defined(__AVX512F__)
    if constexpr (Lanes == 8)
      entry_forces_lanes<8, true, false, true>(particles.view.data(), owner.data(),
                                               list.partner.data(), entry.data(), touching, c, a);
    else
#endif
#if defined(__AVX2__)
        if constexpr (Lanes == 4)
      entry_forces_lanes<4, true, false, true>(particles.view.data(), owner.data(),
                                               list.partner.data(), entry.data(), touching, c, a);
    else
#endif
      entry_forces_portable<true, false, true>(particles.view.data(), owner.data(),
                                               list.partner.data(), entry.data(), 0, touching, c,
                                               a);
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * touching));
}
BENCHMARK(entry_forces_bed<1>)->Name("entry_forces/portable")->Unit(benchmark::kMicrosecond);
#if defined(__AVX2__)
BENCHMARK(entry_forces_bed<4>)->Name("entry_forces/avx2")->Unit(benchmark::kMicrosecond);
#endif
#if defined(__AVX512F__)
BENCHMARK(entry_forces_bed<8>)->Name("entry_forces/avx512")->Unit(benchmark::kMicrosecond);
#endif

// the argument: particles per block (the time loop's is Simulation::pair_block, 1024)
BENCHMARK(contact_kernel<true>)
    ->Name("pair_contacts/friction")
    ->Arg(256)
    ->Arg(1024)
    ->Arg(4096)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(contact_kernel<false>)
    ->Name("pair_contacts/frictionless")
    ->Arg(1024)
    ->Unit(benchmark::kMicrosecond);
BENCHMARK(contact_kernel<true, false>)
    ->Name("pair_contacts/friction/every_pair_twice")
    ->Arg(1024)
    ->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
