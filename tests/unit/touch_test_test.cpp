// The touch test's AVX2 and AVX-512 implementations give the portable loop's flags and released
// springs bit for bit (the time loop runs the widest the machine has; this compares all of them on
// one machine).

#include "solver/contact/touch_test.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "random_packing.hpp"

namespace screendem {
namespace {

// The flags and springs of one implementation, applied from each start within a group of eight
// and with tails of every length.
template <class TouchTest>
std::vector<std::uint32_t> flags_of(test_support::Packing& k, TouchTest touch_test) {
  const auto count = static_cast<std::uint32_t>(k.list.entries());
  const std::vector<std::uint32_t> owner = owners_of_entries(k.list);
  std::vector<std::uint32_t> flags(count, 7);
  for (std::uint32_t start = 0; start < 8; ++start)
    touch_test(k.p.view.data(), owner.data() + start, k.list.partner.data() + start,
               count - 2 * start, k.constants.box, flags.data() + start,
               k.list.shear_x.data() + start, k.list.shear_y.data() + start,
               k.list.shear_z.data() + start);
  return flags;
}

[[maybe_unused]] void expect_same_flags_and_springs(test_support::Packing& a,
                                                    const std::vector<std::uint32_t>& fa,
                                                    test_support::Packing& b,
                                                    const std::vector<std::uint32_t>& fb) {
  for (std::size_t e = 0; e < fa.size(); ++e) {
    ASSERT_EQ(fa[e], fb[e]) << "entry " << e;
    ASSERT_EQ(a.list.shear_x[e], b.list.shear_x[e]) << "entry " << e;
    ASSERT_EQ(a.list.shear_y[e], b.list.shear_y[e]);
    ASSERT_EQ(a.list.shear_z[e], b.list.shear_z[e]);
  }
}

TEST(TouchTest, EveryWidthGivesThePortableFlagsAndSprings) {
  test_support::Packing a = test_support::random_packing(1500, 23);
  const test_support::Packing original = a;
  const std::vector<std::uint32_t> flags = flags_of(a, touch_test_portable<true>);
  const std::uint32_t count = static_cast<std::uint32_t>(a.list.entries());
  std::size_t touching = 0, released = 0;
  for (std::uint32_t e = 0; e < count; ++e) {
    touching += flags[e] == 1;
    released += flags[e] == 0 && a.list.shear_x[e] == 0.0 && original.list.shear_x[e] != 0.0;
  }
  // both kinds present, and the flags checked against the distance itself
  EXPECT_GT(touching, count / 10);
  EXPECT_GT(released, count / 10);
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
  test_support::Packing b = original;
  expect_same_flags_and_springs(a, flags, b, flags_of(b, touch_test_lanes<4, true>));
#endif
#if defined(__AVX512F__)
  test_support::Packing c = original;
  expect_same_flags_and_springs(a, flags, c, flags_of(c, touch_test_lanes<8, true>));
#endif
}

}  // namespace
}  // namespace screendem
