#pragma once
// Capacity of the per-particle and per-entry arrays: what they hold allocated (the memory report,
// solver/memory_use.hpp, adds it up) and how the neighbour list and the history grow. std::vector
// doubles when it runs out (a bed's list of 184,000 entries held up to twice that); growing by an
// eighth keeps the slack under 12.5 % at the price of more (rare) reallocations. The particle
// store grows the same way: where its thirty-odd arrays fall within a page is fixed by the
// staggered allocator, not by how much room each holds.

#include <cstddef>

namespace screendem {

template <class... Vectors>
std::size_t allocated_bytes(const Vectors&... v) {
  return ((v.capacity() * sizeof(typename Vectors::value_type)) + ... + std::size_t{0});
}

// Makes room for n values, with an eighth more when it has to reallocate.
template <class Vector>
void reserve_with_slack(Vector& v, std::size_t n) {
  if (v.capacity() < n) v.reserve(n + n / 8);
}

}  // namespace screendem
