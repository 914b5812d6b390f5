// Pass 2 of the pair kernel in four and eight lanes gives the portable loop's results bit for bit
// (the time loop runs the widest the machine has; this compares all of them on one machine).

#include "solver/contact/entry_forces.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "random_packing.hpp"

namespace screendem {
namespace {

struct Results {
  std::vector<std::vector<double>> v = std::vector<std::vector<double>>(16);
  explicit Results(std::size_t n) {
    for (auto& a : v) a.assign(n, 7.0);
  }
  EntryForceArrays arrays(const NeighbourList& list) {
    return {list.pair.data(), list.shear_x.data(), list.shear_y.data(), list.shear_z.data(),
            v[0].data(),      v[1].data(),         v[2].data(),         v[3].data(),
            v[4].data(),      v[5].data(),         v[6].data(),         v[7].data(),
            v[8].data(),      v[9].data(),         v[10].data(),        v[11].data(),
            v[12].data(),     v[13].data(),        v[14].data(),        v[15].data()};
  }
};

enum class Width { portable, four, eight };

template <bool Friction, bool Rolling>
Results entry_results(const test_support::Packing& k, const std::vector<std::uint32_t>& entry,
                      Width width) {
  Results r(entry.size());
  const EntryForceArrays a = r.arrays(k.list);
  const auto n = static_cast<std::uint32_t>(entry.size());
  const PartnerView* view = k.p.view.data();
  const std::vector<std::uint32_t> owners = owners_of_entries(k.list);
  const std::uint32_t *owner = owners.data(), *partner = k.list.partner.data();
  if (width == Width::portable)
    entry_forces_portable<Friction, Rolling, true>(view, owner, partner, entry.data(), 0, n,
                                                   k.constants, a);
#if defined(__AVX2__)
  if (width == Width::four)
    entry_forces_lanes<4, Friction, Rolling, true>(view, owner, partner, entry.data(), n,
                                                   k.constants, a);
#endif
#if defined(__AVX512F__)
  if (width == Width::eight)
    entry_forces_lanes<8, Friction, Rolling, true>(view, owner, partner, entry.data(), n,
                                                   k.constants, a);
#endif
  return r;
}

template <bool Friction, bool Rolling>
void expect_widths_agree() {
  const test_support::Packing k = test_support::random_packing(1500, 31);
  // every entry, touching or not (the results of those that do not touch are zero), in a
  // shuffled order, and a count that leaves a tail for each narrower loop (8 k + 4 + 3)
  const auto entries = static_cast<std::uint32_t>(k.list.entries());
  std::vector<std::uint32_t> entry(entries);
  for (std::uint32_t e = 0; e < entries; ++e) entry[e] = (e * 7919u) % entries;
  entry.resize(entry.size() / 8 * 8 - 1);
  const Results reference = entry_results<Friction, Rolling>(k, entry, Width::portable);
  std::size_t touching = 0;
  for (double f : reference.v[0]) touching += f != 0.0;
  EXPECT_GT(touching, entry.size() / 10);
  std::vector<Width> widths;
#if defined(__AVX2__)
  widths.push_back(Width::four);
#endif
#if defined(__AVX512F__)
  widths.push_back(Width::eight);
#endif
  for (Width w : widths) {
    const Results r = entry_results<Friction, Rolling>(k, entry, w);
    for (std::size_t a = 0; a < 16; ++a) {
      if (!Friction && a >= 13) continue;  // no springs without friction
      for (std::size_t i = 0; i < entry.size(); ++i)
        ASSERT_EQ(std::bit_cast<std::uint64_t>(reference.v[a][i]),
                  std::bit_cast<std::uint64_t>(r.v[a][i]))
            << "array " << a << ", entry " << i << ", width " << static_cast<int>(w);
    }
  }
}

TEST(EntryForces, EveryWidthGivesThePortableBitsWithFriction) {
  expect_widths_agree<true, false>();
}

TEST(EntryForces, EveryWidthGivesThePortableBitsWithRollingResistance) {
  expect_widths_agree<true, true>();
}

TEST(EntryForces, EveryWidthGivesThePortableBitsWithoutFriction) {
  expect_widths_agree<false, false>();
}

}  // namespace
}  // namespace screendem
