// The particle store's reordering in place, against a plain gather of every array.

#include "solver/particles/particle_store.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

namespace screendem {
namespace {

// A value that says which particle (and which of its per-particle values) it came from.
double tag(std::size_t particle, std::size_t value) {
  return static_cast<double>(particle) + 1e-3 * static_cast<double>(value + 1);
}

ParticleStore tagged_store(std::size_t n) {
  ParticleStore p;
  p.walls = 2;
  p.deck_slots = 3;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = tag(i, 0);
    p.vz[i] = tag(i, 1);
    p.id[i] = 100 + i;
    p.size_class[i] = static_cast<std::uint16_t>(i);
    p.view[i].wy = tag(i, 2);
    for (std::size_t c = 0; c < 6; ++c) p.wall_shear[6 * i + c] = tag(i, 3 + c);
    for (std::size_t c = 0; c < 3; ++c)
      p.deck_key[3 * i + c] = static_cast<std::int32_t>(10 * i + c);
    for (std::size_t c = 0; c < 9; ++c) p.deck_shear[9 * i + c] = tag(i, 9 + c);
    p.deck_held[i] = static_cast<std::uint32_t>(i * 3);
  }
  return p;
}

void expect_permuted(const ParticleStore& p, const std::vector<std::uint32_t>& order) {
  for (std::size_t k = 0; k < order.size(); ++k) {
    const std::size_t i = order[k];
    ASSERT_EQ(p.x[k], tag(i, 0));
    ASSERT_EQ(p.vz[k], tag(i, 1));
    ASSERT_EQ(p.id[k], 100 + i);
    ASSERT_EQ(p.size_class[k], static_cast<std::uint16_t>(i));
    ASSERT_EQ(p.view[k].wy, tag(i, 2));
    for (std::size_t c = 0; c < 6; ++c) ASSERT_EQ(p.wall_shear[6 * k + c], tag(i, 3 + c));
    for (std::size_t c = 0; c < 3; ++c)
      ASSERT_EQ(p.deck_key[3 * k + c], static_cast<std::int32_t>(10 * i + c));
    for (std::size_t c = 0; c < 9; ++c) ASSERT_EQ(p.deck_shear[9 * k + c], tag(i, 9 + c));
    ASSERT_EQ(p.deck_held[k], static_cast<std::uint32_t>(i * 3));
  }
}

TEST(ParticleStore, PermuteInPlaceGivesWhatAGatherGives) {
  const std::size_t n = 1000;
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t k = 0; k < n; ++k) order[k] = k;
  // fixed points, cycles of two and long cycles together
  std::shuffle(order.begin() + 100, order.end(), std::mt19937(7));
  std::swap(order[10], order[11]);
  std::swap(order[20], order[25]);
  ParticleStore p = tagged_store(n);
  p.permute(order);
  expect_permuted(p, order);
  // twice in a row: the marks of the first permutation are not left over
  std::vector<std::uint32_t> second(n), both(n);
  for (std::uint32_t k = 0; k < n; ++k) second[k] = static_cast<std::uint32_t>((k * 37 + 11) % n);
  p.permute(second);
  for (std::size_t k = 0; k < n; ++k) both[k] = order[second[k]];
  expect_permuted(p, both);
}

}  // namespace
}  // namespace screendem
