// The particle store's reordering in place, against a plain gather of every array.

#include "solver/particles/particle_store.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

namespace screendem {
namespace {

// A value that says which particle (and which of its per-particle values) it came from.
double tag(std::size_t particle, std::size_t value) {
  return static_cast<double>(particle) + 1e-3 * static_cast<double>(value + 1);
}

// Every third particle touches the deck: it holds a block of three deck springs, all in use.
bool on_deck(std::size_t i) {
  return i % 3 == 1;
}

// Every other particle touches a wall: it holds a block of two wall springs.
bool on_a_wall(std::size_t i) {
  return i % 2 == 0;
}

ParticleStore tagged_store(std::size_t n) {
  ParticleStore p;
  p.set_walls(2);
  p.set_deck_slots(3);
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = tag(i, 0);
    p.vz[i] = tag(i, 1);
    p.id[i] = 100 + i;
    p.size_class[i] = static_cast<std::uint16_t>(i);
    p.view[i].wy = tag(i, 2);
    if (on_a_wall(i)) {
      const std::uint32_t block = p.wall_block[i] = p.wall_springs.take();
      for (std::size_t c = 0; c < 6; ++c) p.wall_springs.springs(block)[c] = tag(i, 3 + c);
    }
    if (!on_deck(i)) continue;
    const std::uint32_t block = p.deck_block[i] = p.deck_springs.take();
    for (std::size_t c = 0; c < 3; ++c)
      p.deck_springs.keys(block)[c] = static_cast<std::int32_t>(10 * i + c + 1);
    for (std::size_t c = 0; c < 9; ++c) p.deck_springs.springs(block)[c] = tag(i, 9 + c);
    p.deck_held[i] = 7;
  }
  return p;
}

// Particle k of p is what particle i of tagged_store was.
void expect_particle(const ParticleStore& p, std::size_t k, std::size_t i) {
  ASSERT_EQ(p.x[k], tag(i, 0));
  ASSERT_EQ(p.vz[k], tag(i, 1));
  ASSERT_EQ(p.id[k], 100 + i);
  ASSERT_EQ(p.size_class[k], static_cast<std::uint16_t>(i));
  ASSERT_EQ(p.view[k].wy, tag(i, 2));
  const std::uint32_t wall_block = p.wall_block[k];
  ASSERT_EQ(wall_block != SpringPool::no_block, on_a_wall(i)) << i;
  if (on_a_wall(i)) {
    for (std::size_t c = 0; c < 6; ++c)
      ASSERT_EQ(p.wall_springs.springs(wall_block)[c], tag(i, 3 + c));
  }
  const std::uint32_t block = p.deck_block[k];
  ASSERT_EQ(block != SpringPool::no_block, on_deck(i)) << i;
  ASSERT_EQ(p.deck_held[k], on_deck(i) ? 7u : 0u);
  if (!on_deck(i)) return;
  for (std::size_t c = 0; c < 3; ++c)
    ASSERT_EQ(p.deck_springs.keys(block)[c], static_cast<std::int32_t>(10 * i + c + 1));
  for (std::size_t c = 0; c < 9; ++c) ASSERT_EQ(p.deck_springs.springs(block)[c], tag(i, 9 + c));
}

void expect_permuted(const ParticleStore& p, const std::vector<std::uint32_t>& order) {
  for (std::size_t k = 0; k < order.size(); ++k) expect_particle(p, k, order[k]);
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

// The wall and deck springs travel whole with a particle to another rank (a block where it has
// one, and only there), and a removed particle's blocks go back to their pools for the next to
// take.
TEST(ParticleStore, SpringsFollowTheirParticleAndGoBackToThePool) {
  const std::size_t n = 30;
  ParticleStore p = tagged_store(n);
  std::vector<std::byte> bytes;
  for (std::size_t i = 0; i < n; ++i) p.pack(i, bytes);
  ASSERT_EQ(bytes.size(), n * p.packed_size());
  ParticleStore other;
  other.set_walls(2);
  other.set_deck_slots(3);
  for (const std::byte* in = bytes.data(); in < bytes.data() + bytes.size();) in = other.unpack(in);
  ASSERT_EQ(other.size(), n);
  for (std::size_t i = 0; i < n; ++i) expect_particle(other, i, i);
  EXPECT_EQ(other.deck_springs.blocks_in_use(), n / 3);
  EXPECT_EQ(other.wall_springs.blocks_in_use(), n / 2);

  // the first ten go: their blocks are free again, all zeros, and taken before any new one
  std::vector<std::uint8_t> keep(n, 1);
  std::fill(keep.begin(), keep.begin() + 10, 0);
  other.compact(keep);
  for (std::size_t k = 0; k < n - 10; ++k) expect_particle(other, k, k + 10);
  EXPECT_EQ(other.deck_springs.blocks_in_use(), n / 3 - 3);
  EXPECT_EQ(other.wall_springs.blocks_in_use(), n / 2 - 5);
  for (int b = 0; b < 5; ++b) {
    const std::uint32_t block = other.wall_springs.take();
    for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(other.wall_springs.springs(block)[c], 0.0);
  }
  EXPECT_EQ(other.wall_springs.blocks_in_use(), n / 2);
  const std::size_t allocated = other.deck_springs.allocated_bytes();
  for (int b = 0; b < 3; ++b) {
    const std::uint32_t block = other.deck_springs.take();
    for (std::size_t c = 0; c < 3; ++c) EXPECT_EQ(other.deck_springs.keys(block)[c], 0);
    for (std::size_t c = 0; c < 9; ++c) EXPECT_EQ(other.deck_springs.springs(block)[c], 0.0);
  }
  EXPECT_EQ(other.deck_springs.allocated_bytes(), allocated);
  EXPECT_EQ(other.deck_springs.blocks_in_use(), n / 3);
}

// A store of a scene without a screen, clumps, several materials or several decks holds no entry
// time nor crossing, no body nor contact mass, no material and no deck level; it packs in their
// place what they would hold, NaN (not on a deck) and 0 (a free sphere of the first material on
// the top deck): a particle's bytes are those a scene with all of them writes for such a sphere,
// read back as such.
TEST(ParticleStore, ColumnsASceneDoesNotUseAreNotHeldButPackedAsTheirDefaults) {
  ParticleStore bare;
  bare.resize(3);
  bare.x = {1.0, 2.0, 3.0};
  bare.mass = {0.5, 0.25, 0.125};
  bare.id = {7, 8, 9};
  EXPECT_TRUE(bare.entry_time.empty() && bare.cross_x.empty() && bare.contact_mass.empty());
  EXPECT_TRUE(bare.body.empty() && bare.material.empty() && bare.deck_level.empty());
  EXPECT_EQ(bare.mass_in_contacts(1), 0.25);
  EXPECT_EQ(bare.body_of(1), 0);
  EXPECT_EQ(bare.material_of(1), 0);
  EXPECT_EQ(bare.deck_level_of(1), 0);
  ParticleStore full;
  full.set_columns({.screen_times = true, .clumps = true, .materials = true, .decks = true});
  EXPECT_EQ(bare.packed_size(), full.packed_size());
  std::vector<std::byte> bytes;
  for (std::size_t i = 0; i < 3; ++i) bare.pack(i, bytes);
  ASSERT_EQ(bytes.size(), 3 * bare.packed_size());
  for (const std::byte* in = bytes.data(); in < bytes.data() + bytes.size();) in = full.unpack(in);
  ASSERT_EQ(full.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(full.x[i], bare.x[i]);
    EXPECT_EQ(full.id[i], bare.id[i]);
    EXPECT_TRUE(std::isnan(full.entry_time[i]) && std::isnan(full.cross_x[i]));
    EXPECT_EQ(full.contact_mass[i], 0.0);
    EXPECT_EQ(full.mass_in_contacts(i), bare.mass[i]);
    EXPECT_EQ(full.body[i], 0);
    EXPECT_EQ(full.material[i], 0);
    EXPECT_EQ(full.deck_level[i], 0);
  }
  // and back: a screen scene's times, a clump member's body and mass, a second material and a
  // lower deck are dropped, the rest kept
  full.entry_time[1] = 0.5, full.cross_x[1] = 0.25, full.contact_mass[1] = 4.0;
  full.body[1] = 2, full.material[1] = 1, full.deck_level[1] = 1;
  EXPECT_EQ(full.mass_in_contacts(1), 4.0);
  EXPECT_EQ(full.body_of(1), 2);
  EXPECT_EQ(full.material_of(1), 1);
  EXPECT_EQ(full.deck_level_of(1), 1);
  bytes.clear();
  full.pack(1, bytes);
  ParticleStore back;
  back.unpack(bytes.data());
  EXPECT_EQ(back.x[0], 2.0);
  EXPECT_EQ(back.id[0], 8u);
  EXPECT_TRUE(back.entry_time.empty() && back.contact_mass.empty());
  EXPECT_TRUE(back.body.empty() && back.material.empty() && back.deck_level.empty());
}

}  // namespace
}  // namespace screendem
