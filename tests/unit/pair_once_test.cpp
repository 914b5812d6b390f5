// A pair of two particles of one block is computed once and its partner gets the mirrored result:
// every sum and every spring must be bit for bit what each side computing its own entries gives,
// for any block size (the blocks decide which pairs are mirrored).

#include <gtest/gtest.h>

#include <vector>

#include "contact/pair_contact.hpp"
#include "random_packing.hpp"

namespace screendem {
namespace {
using test_support::Packing;
using test_support::random_packing;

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
