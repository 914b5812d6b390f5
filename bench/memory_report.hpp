#pragma once
// Prints a run's arrays per particle (Simulation::memory_use) against the budget of 500 bytes per
// particle (issue 20), and the process's resident size.

#include <cstdio>
#include <fstream>

#include "solver/simulation.hpp"

namespace screendem::bench {

inline void print_memory(const Simulation& sim) {
  const auto& p = sim.particles();
  const double per = 1.0 / static_cast<double>(p.size() - p.first_owned);
  double total = 0.0, fixed = 0.0;
  std::printf("memory per particle (bytes allocated / particles owned):\n");
  for (const ArrayBytes& a : sim.memory_use()) {
    if (a.fixed) {
      fixed += static_cast<double>(a.bytes);
      std::printf("  %-58s %7.2f MB in all\n", a.name.c_str(), static_cast<double>(a.bytes) / 1e6);
      continue;
    }
    total += static_cast<double>(a.bytes);
    if (a.bytes > 0)
      std::printf("  %-58s %7.1f\n", a.name.c_str(), static_cast<double>(a.bytes) * per);
  }
  long pages = 0, resident = 0;
  std::ifstream("/proc/self/statm") >> pages >> resident;
  std::printf(
      "memory: %.0f B per particle in the arrays (budget 500), %.1f MB fixed; process resident "
      "%.1f MB\n",
      total * per, fixed / 1e6, static_cast<double>(resident) * 4096.0 / 1e6);
}

}  // namespace screendem::bench
