#pragma once
// What a run's arrays hold, by name, in bytes allocated (Simulation::memory_use): the benchmarks
// print it per particle against the budget of issue 20 (500 B per particle).

#include <cstddef>
#include <string>

namespace screendem {

struct ArrayBytes {
  std::string name;
  std::size_t bytes = 0;
  bool fixed = false;  // a work space of fixed size (per block of particles), not per particle
};

}  // namespace screendem
