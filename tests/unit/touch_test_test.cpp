// The touch test's AVX2 and AVX-512 implementations give the portable loop's flags bit for bit (the
// time loop runs the widest the machine has; this compares all of them on one machine), and the
// pair kernel releases the springs of the pairs that do not touch, and only those.

#include "solver/contact/touch_test.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "random_packing.hpp"

namespace screendem {
namespace {

// The flags of one implementation, applied from each start within a group of eight and with tails
// of every length.
template <class TouchTest>
std::vector<std::uint32_t> flags_of(const test_support::Packing& k, TouchTest touch_test) {
  const auto count = static_cast<std::uint32_t>(k.list.entries());
  const std::vector<std::uint32_t> owner = owners_of_entries(k.list);
  std::vector<std::uint32_t> flags(count, 7);
  for (std::uint32_t start = 0; start < 8; ++start)
    touch_test(k.p.view.data(), owner.data() + start, k.list.partner.data() + start,
               count - 2 * start, k.constants.box, flags.data() + start);
  return flags;
}

TEST(TouchTest, EveryWidthGivesThePortableFlags) {
  const test_support::Packing a = test_support::random_packing(1500, 23);
  const std::vector<std::uint32_t> flags = flags_of(a, touch_test_portable);
  const auto count = static_cast<std::uint32_t>(a.list.entries());
  std::size_t touching = 0;
  for (std::uint32_t e = 0; e < count; ++e) touching += flags[e] == 1;
  // both kinds present, and the flags checked against the distance itself
  EXPECT_GT(touching, count / 10);
  EXPECT_LT(touching, count - count / 10);
  const ParticleStore& p = a.p;
  const std::vector<std::uint32_t> owner = owners_of_entries(a.list);
  for (std::uint32_t e = 8; e + 8 < count; ++e) {
    const std::uint32_t i = owner[e], j = a.list.partner[e];
    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    minimum_image(dx, dy, dz, a.constants.box);
    const bool touches = std::sqrt(dx * dx + dy * dy + dz * dz) < p.radius[i] + p.radius[j];
    ASSERT_EQ(flags[e], touches ? 1u : 0u) << "entry " << e;
  }
#if defined(__AVX2__)
  EXPECT_EQ(flags_of(a, touch_test_lanes<4>), flags);
#endif
#if defined(__AVX512F__)
  EXPECT_EQ(flags_of(a, touch_test_lanes<8>), flags);
#endif
}

TEST(TouchTest, TheKernelReleasesTheSpringsOfThePairsApartOnly) {
  test_support::Packing a = test_support::random_packing(1500, 23);
  const test_support::Packing original = a;
  const auto count = static_cast<std::uint32_t>(a.list.entries());
  const std::vector<std::uint32_t> owner = owners_of_entries(a.list);
  std::vector<std::uint32_t> flags(count);
  touch_test_portable(a.p.view.data(), owner.data(), a.list.partner.data(), count, a.constants.box,
                      flags.data());
  PairBlockScratch scratch;
  scratch.reserve(count);
  release_springs(flags.data(), owner.data(), a.list.partner.data(), 0, a.list.pair.data(), count,
                  a.list, scratch);
  std::size_t released = 0;
  for (std::uint32_t e = 0; e < count; ++e) {
    const std::uint32_t i = owner[e];
    const std::array<double, 3> before = spring_of(original.list, i, e);
    const std::array<double, 3> after = spring_of(a.list, i, e);
    ASSERT_NE(before[0], 0.0);
    if (flags[e] == 1) {
      ASSERT_EQ(after, before) << "entry " << e;
    } else {
      ASSERT_EQ(after, (std::array<double, 3>{0.0, 0.0, 0.0})) << "entry " << e;
      ASSERT_FALSE(std::signbit(after[0]) || std::signbit(after[1]) || std::signbit(after[2]));
      ++released;
    }
  }
  EXPECT_GT(released, count / 10);
}

}  // namespace
}  // namespace screendem
