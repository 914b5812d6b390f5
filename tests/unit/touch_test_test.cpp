// The touch test's AVX2 implementation gives the portable loop's flags and released springs bit
// for bit (the time loop runs the one the machine has; this compares both on one machine).

#include <gtest/gtest.h>

#include <vector>

#include "contact/touch_test.hpp"
#include "random_packing.hpp"

namespace screendem {
namespace {

#if defined(__AVX2__)
TEST(TouchTest, Avx2GivesThePortableFlagsAndSprings) {
  test_support::Packing a = test_support::random_packing(1500, 23);
  test_support::Packing b = a;
  const std::uint32_t count = static_cast<std::uint32_t>(a.list.entries());
  std::vector<std::uint32_t> flags_a(count, 7), flags_b(count, 7);
  // every length of tail (count - k < 4) and every start within a group of four
  for (std::uint32_t start : {0u, 1u, 2u, 3u}) {
    const std::uint32_t n = count - start - start;
    touch_test_portable<true>(a.p.view.data(), a.list.owner.data() + start,
                              a.list.partner.data() + start, n, a.constants.box,
                              flags_a.data() + start, a.list.shear_x.data() + start,
                              a.list.shear_y.data() + start, a.list.shear_z.data() + start);
    touch_test_avx2<true>(b.p.view.data(), b.list.owner.data() + start,
                          b.list.partner.data() + start, n, b.constants.box,
                          flags_b.data() + start, b.list.shear_x.data() + start,
                          b.list.shear_y.data() + start, b.list.shear_z.data() + start);
  }
  std::size_t touching = 0, released = 0;
  for (std::uint32_t e = 0; e < count; ++e) {
    ASSERT_EQ(flags_a[e], flags_b[e]) << "entry " << e;
    ASSERT_EQ(a.list.shear_x[e], b.list.shear_x[e]) << "entry " << e;
    ASSERT_EQ(a.list.shear_y[e], b.list.shear_y[e]);
    ASSERT_EQ(a.list.shear_z[e], b.list.shear_z[e]);
    touching += flags_a[e] == 1;
    released += flags_a[e] == 0 && a.list.shear_x[e] == 0.0;
  }
  // both kinds present, and the flags checked against the distance itself
  EXPECT_GT(touching, count / 10);
  EXPECT_GT(released, count / 10);
  const ParticleStore& p = a.p;
  for (std::uint32_t e = 0; e < count; ++e) {
    const std::uint32_t i = a.list.owner[e], j = a.list.partner[e];
    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    minimum_image(dx, dy, dz, a.constants.box);
    const bool touches = std::sqrt(dx * dx + dy * dy + dz * dz) < p.radius[i] + p.radius[j];
    ASSERT_EQ(flags_b[e], touches ? 1u : 0u) << "entry " << e;
  }
}
#endif

}  // namespace
}  // namespace screendem
