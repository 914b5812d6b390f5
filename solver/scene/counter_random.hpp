#pragma once
// Counter-based random numbers: a value is a pure function of (seed, index, stream), so it does not
// depend on how many ranks drew numbers before, or on a restart (DESIGN.md §3).

#include <cstdint>

namespace screendem {

// SplitMix64 finaliser over the three keys.
constexpr std::uint64_t counter_hash(std::uint64_t seed, std::uint64_t index,
                                     std::uint64_t stream) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull ^
                    (index + 0x632BE59BD9B4E019ull) * 0xBF58476D1CE4E5B9ull ^
                    (stream + 1) * 0x94D049BB133111EBull;
  for (int round = 0; round < 2; ++round) {
    z ^= z >> 30;
    z *= 0xBF58476D1CE4E5B9ull;
    z ^= z >> 27;
    z *= 0x94D049BB133111EBull;
    z ^= z >> 31;
  }
  return z;
}

// Uniform in [0, 1).
constexpr double counter_uniform(std::uint64_t seed, std::uint64_t index, std::uint64_t stream) {
  return static_cast<double>(counter_hash(seed, index, stream) >> 11) * 0x1.0p-53;
}

}  // namespace screendem
