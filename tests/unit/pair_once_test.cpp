// A pair of two particles of one block is computed once and its partner gets the mirrored result:
// every sum and every spring must be bit for bit what each side computing its own entries gives,
// for any block size (the blocks decide which pairs are mirrored).

#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "random_packing.hpp"
#include "solver/contact/pair_contact.hpp"

namespace screendem {
namespace {

using test_support::Packing;
using test_support::random_packing;

// gamma_n of the pair (i, j) as the kernel computes it, from the masses in the views
double damping_of(const Packing& k, std::uint32_t i, std::uint32_t j, const PairConstants& c) {
  return pair_damping(k.p.view[i].contact_mass, k.p.view[j].contact_mass, c);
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
    ASSERT_EQ(a[i].runaway, b[i].runaway) << "particle " << i;
    touching += a[i].fx != 0.0;
  }
  for (std::size_t q = 0; q < every.list.pairs(); ++q) {
    ASSERT_EQ(every.list.shear_x[q], once.list.shear_x[q]) << "pair " << q;
    ASSERT_EQ(every.list.shear_y[q], once.list.shear_y[q]);
    ASSERT_EQ(every.list.shear_z[q], once.list.shear_z[q]);
  }
  EXPECT_GT(touching, a.size() / 2);  // the packing is dense: the test sees contacts
}

// The kernel keeps edge corrections and runaways out of its sums' loop (they are rare) and adds
// only the non-zero edge terms: the sums must still be those of a plain loop over every entry of
// the particle in list order, from +0.
TEST(PairOnce, EdgeSumsAndRunawaysAreThoseOfAPlainLoopOverEveryEntry) {
  Packing k = random_packing(1500, 11);
  const Packing before = k;
  const std::vector<ContactSum> sums = sums_in_blocks<true, false, true>(k, 1024);
  std::size_t with_edge = 0, runaways = 0;
  for (std::uint32_t i = 0; i < before.p.size(); ++i) {
    double ex = 0.0, ey = 0.0, ez = 0.0;
    bool runaway = false;
    for (std::uint32_t e = before.list.offset[i]; e < before.list.offset[i + 1]; ++e) {
      auto [sx, sy, sz] = spring_of(before.list, i, e);
      const PairResult<double> r =
          pair_force<true, false>(before.p.view[i], before.p.view[before.list.partner[e]],
                                  damping_of(before, i, before.list.partner[e], before.constants),
                                  sx, sy, sz, before.constants);
      ex += r.ex, ey += r.ey, ez += r.ez;
      runaway |= r.excess > 0.0;
    }
    ASSERT_EQ(std::bit_cast<std::uint64_t>(ex), std::bit_cast<std::uint64_t>(sums[i].ex)) << i;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(ey), std::bit_cast<std::uint64_t>(sums[i].ey)) << i;
    ASSERT_EQ(std::bit_cast<std::uint64_t>(ez), std::bit_cast<std::uint64_t>(sums[i].ez)) << i;
    ASSERT_EQ(runaway, sums[i].runaway) << "particle " << i;
    with_edge += ex != 0.0;
    runaways += runaway;
  }
  // the packing has both (random velocities: some contacts begin within the step; random
  // positions: some overlap deeply), so the test sees them
  EXPECT_GT(with_edge, 2u);
  EXPECT_GT(runaways, 2u);
}

// Particles of two materials meeting by three laws: the kernel computes each law's entries as one
// run (entry_forces_by_law); every force, torque and spring must be that of the entry's own law,
// computed entry by entry (forces summed in list order from +0), and the mirrored pairs those of
// both sides.
TEST(PairOnce, SeveralLawsGiveEachEntryItsPairsLaw) {
  Packing k = random_packing(1500, 12, {.materials = true});
  for (std::size_t i = 0; i < k.p.size(); ++i) k.p.material[i] = (k.p.id[i] / 3) % 2;
  PairLaws laws;
  laws.materials = 2;
  laws.laws = {k.constants.law, ContactLaw{3e3, 0.2, 1e3, 0.9, 0.1},
               ContactLaw{2e4, 0.8, 4e3, 0.2, 0.0}};
  laws.law_of = {0, 1, 1, 2};
  k.constants.laws = &laws;
  std::vector<double> law_damping;  // as Simulation sets it up
  for (const ContactLaw& law : laws.laws) law_damping.push_back(damping_per_sqrt_mass(law));
  k.constants.law_damping = law_damping.data();
  const Packing before = k;
  Packing every = k;
  const std::vector<ContactSum> sums = sums_in_blocks<true, true, true>(k, 1024);
  const std::vector<ContactSum> both_sides = sums_in_blocks<true, true, false>(every, 1);
  std::size_t by_law[3] = {};
  for (std::uint32_t i = 0; i < before.p.size(); ++i) {
    double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
    for (std::uint32_t e = before.list.offset[i]; e < before.list.offset[i + 1]; ++e) {
      const std::uint32_t j = before.list.partner[e];
      PairConstants c = before.constants;
      const std::uint8_t law = laws.index(before.p.material[i], before.p.material[j]);
      c.law = laws.laws[law];
      c.damping_per_sqrt_mass = damping_per_sqrt_mass(c.law);
      auto [sx, sy, sz] = spring_of(before.list, i, e);
      const PairResult<double> r = pair_force<true, true>(
          before.p.view[i], before.p.view[j], damping_of(before, i, j, c), sx, sy, sz, c);
      if (r.fx == 0.0 && r.fy == 0.0 && r.fz == 0.0) continue;  // not touching
      ++by_law[law];
      fx += r.fx, fy += r.fy, fz += r.fz, tx += r.tx, ty += r.ty, tz += r.tz;
      const std::array<double, 3> kernel = spring_of(k.list, i, e);
      ASSERT_EQ(sx, kernel[0]) << "entry " << e;
      ASSERT_EQ(sy, kernel[1]);
      ASSERT_EQ(sz, kernel[2]);
    }
    for (const auto& [mine, kernel] :
         {std::pair{fx, sums[i].fx}, std::pair{fy, sums[i].fy}, std::pair{fz, sums[i].fz},
          std::pair{tx, sums[i].tx}, std::pair{ty, sums[i].ty}, std::pair{tz, sums[i].tz}})
      ASSERT_EQ(mine, kernel) << "particle " << i;
    ASSERT_EQ(sums[i].fx, both_sides[i].fx) << "particle " << i;
    ASSERT_EQ(sums[i].tz, both_sides[i].tz) << "particle " << i;
  }
  for (std::size_t law = 0; law < 3; ++law) EXPECT_GT(by_law[law], 200u) << "law " << law;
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
