// A pair of two particles of one block is computed once and its partner gets the mirrored result:
// every sum and every spring must be bit for bit what each side computing its own entries gives,
// for any block size (the blocks decide which pairs are mirrored).

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "contact/pair_contact.hpp"

namespace screendem {
namespace {

struct Packing {
  ParticleStore p;
  NeighbourList list;
  PairConstants constants{};
};

// Polydisperse spheres in a periodic box, dense enough that most have several contacts, with
// random velocities and random springs (the same spring, negated, on both sides of a pair).
Packing random_packing(std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Packing k;
  const double side = 0.012;
  CellBox box{{0, 0, 0}, {side, side, side}, {true, true, false}};
  k.p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    k.p.x[i] = side * u(rng), k.p.y[i] = side * u(rng), k.p.z[i] = side * u(rng);
    k.p.radius[i] = 0.0008 + 0.0004 * u(rng);
    k.p.mass[i] = 1e-5 * (1.0 + u(rng));
    k.p.inv_inertia[i] = 1e9 * (1.0 + u(rng));
    k.p.id[i] = 5000 + 3 * (n - i);
    for (auto* v : {&k.p.pvx, &k.p.pvy, &k.p.pvz}) (*v)[i] = u(rng) - 0.5;
    for (auto* w : {&k.p.pwx, &k.p.pwy, &k.p.pwz}) (*w)[i] = 100.0 * (u(rng) - 0.5);
  }
  NeighbourSearch search(box, 0.0003, 0.0012);
  search.rebuild(k.p, k.list, 0.3);
  for (std::uint32_t i = 0; i < k.p.size(); ++i)
    for (std::uint32_t e = k.list.offset[i]; e < k.list.offset[i + 1]; ++e) {
      const std::uint32_t j = k.list.partner[e], m = k.list.mirror[e];
      if (j < i) continue;
      k.list.shear_x[e] = 1e-5 * (u(rng) - 0.5), k.list.shear_x[m] = -k.list.shear_x[e];
      k.list.shear_y[e] = 1e-5 * (u(rng) - 0.5), k.list.shear_y[m] = -k.list.shear_y[e];
      k.list.shear_z[e] = 1e-5 * (u(rng) - 0.5), k.list.shear_z[m] = -k.list.shear_z[e];
    }
  k.constants.law = ContactLaw{1e4, 0.5, 2.0 / 7.0 * 1e4, 0.5, 0.05};
  k.constants.dt = 1e-6;
  k.constants.length = {side, side, side};
  k.constants.inv_length = search.inv_length();
  return k;
}

template <bool Friction, bool Rolling, bool Once>
std::vector<ContactSum> sums_in_blocks(Packing& k, std::uint32_t block) {
  const auto n = static_cast<std::uint32_t>(k.p.size());
  std::vector<ContactSum> sums(n);
  PairBlockScratch scratch;
  for (std::uint32_t first = 0; first < n; first += block)
    pair_contacts_block<Friction, Rolling, Once>(first, std::min(n, first + block), k.p, k.list,
                                                 k.constants, scratch, sums.data() + first);
  return sums;
}

template <bool Friction, bool Rolling>
void expect_once_equals_both_sides(std::uint32_t block) {
  Packing every = random_packing(1500, 11), once = every;
  const std::vector<ContactSum> a = sums_in_blocks<Friction, Rolling, false>(every, 1);
  const std::vector<ContactSum> b = sums_in_blocks<Friction, Rolling, true>(once, block);
  std::size_t touching = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    // EXPECT_EQ on doubles compares exactly: the same bits (up to the sign of a zero)
    ASSERT_EQ(a[i].fx, b[i].fx) << "particle " << i;
    ASSERT_EQ(a[i].fy, b[i].fy);
    ASSERT_EQ(a[i].fz, b[i].fz);
    ASSERT_EQ(a[i].tx, b[i].tx);
    ASSERT_EQ(a[i].ty, b[i].ty);
    ASSERT_EQ(a[i].tz, b[i].tz);
    ASSERT_EQ(a[i].ex, b[i].ex);
    ASSERT_EQ(a[i].ey, b[i].ey);
    ASSERT_EQ(a[i].ez, b[i].ez);
    touching += a[i].fx != 0.0;
  }
  for (std::size_t e = 0; e < every.list.entries(); ++e) {
    ASSERT_EQ(every.list.shear_x[e], once.list.shear_x[e]) << "entry " << e;
    ASSERT_EQ(every.list.shear_y[e], once.list.shear_y[e]);
    ASSERT_EQ(every.list.shear_z[e], once.list.shear_z[e]);
  }
  EXPECT_GT(touching, a.size() / 2);  // the packing is dense: the test sees contacts
}

TEST(PairOnce, MirroredPairsGiveTheSameBitsAsBothSidesWithFriction) {
  for (std::uint32_t block : {1u, 7u, 64u, 1024u, 4096u})
    expect_once_equals_both_sides<true, false>(block);
}

TEST(PairOnce, MirroredPairsGiveTheSameBitsAsBothSidesWithRollingResistance) {
  for (std::uint32_t block : {64u, 4096u}) expect_once_equals_both_sides<true, true>(block);
}

TEST(PairOnce, MirroredPairsGiveTheSameBitsAsBothSidesWithoutFriction) {
  expect_once_equals_both_sides<false, false>(1024u);
}

}  // namespace
}  // namespace screendem
