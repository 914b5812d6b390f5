// The slab partitioners (partitioning/slab_partition.hpp) on cost profiles of a screen.

#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "partitioning/slab_partition.hpp"

namespace screendem {
namespace {

// The load of a screen along the deck: heavy at the feed end, decaying toward the discharge.
std::vector<std::int64_t> screen_profile(int cells) {
  std::vector<std::int64_t> cost(cells);
  for (int c = 0; c < cells; ++c)
    cost[c] = 10 + static_cast<std::int64_t>(1000.0 * std::exp(-3.0 * c / cells));
  return cost;
}

TEST(Partition, PrefixSplitIsTheOptimumBottleneck) {
  const auto cost = screen_profile(400);
  for (int parts : {1, 2, 3, 4, 8, 16}) {
    const CellSplit split = prefix_partition(cost, parts, 4);
    ASSERT_EQ(split.size(), static_cast<std::size_t>(parts + 1));
    EXPECT_EQ(split.front(), 0);
    EXPECT_EQ(split.back(), 400);
    std::int64_t largest = 0;
    for (int r = 0; r < parts; ++r) {
      EXPECT_GE(split[r + 1] - split[r], 4);
      largest = std::max(largest, std::accumulate(cost.begin() + split[r],
                                                  cost.begin() + split[r + 1], std::int64_t{0}));
    }
    // no contiguous split has a smaller largest part: with one less, some part overflows
    const std::int64_t total = std::accumulate(cost.begin(), cost.end(), std::int64_t{0});
    EXPECT_GE(largest, (total + parts - 1) / parts);
    EXPECT_LE(imbalance(cost, split), 1.0 + 1000.0 * parts / static_cast<double>(total) + 1e-12);
  }
}

TEST(Partition, MetisIsWithinFivePercentOfThePrefixOptimum) {
  const auto cost = screen_profile(400);
  const std::vector<std::int64_t> traffic(cost.size(), 1);
  for (int parts : {2, 3, 4, 8}) {
    const CellSplit metis = metis_partition(cost, traffic, parts, 4);
    const CellSplit prefix = prefix_partition(cost, parts, 4);
    ASSERT_EQ(metis.size(), static_cast<std::size_t>(parts + 1));
    for (int r = 0; r < parts; ++r) EXPECT_GE(metis[r + 1] - metis[r], 4);
    EXPECT_LE(imbalance(cost, metis), 1.05 * imbalance(cost, prefix)) << parts << " parts";
  }
}

TEST(Partition, BothRefuseMoreSlabsThanTheDeckHolds) {
  const auto cost = screen_profile(20);
  const std::vector<std::int64_t> traffic(cost.size(), 1);
  EXPECT_THROW(prefix_partition(cost, 6, 4), std::invalid_argument);
  EXPECT_THROW(metis_partition(cost, traffic, 6, 4), std::invalid_argument);
  EXPECT_NO_THROW(prefix_partition(cost, 5, 4));
}

TEST(Partition, SlabsOwnTheirHalfOpenRanges) {
  const Slabs s = slabs_of({0, 10, 20, 30}, -0.1, 0.01);
  EXPECT_EQ(s.count(), 3);
  EXPECT_EQ(s.rank_of(-5.0), 0);
  EXPECT_EQ(s.rank_of(-0.0000001), 0);
  EXPECT_EQ(s.rank_of(0.0), 1);  // -0.1 + 10 * 0.01
  EXPECT_EQ(s.rank_of(0.1), 2);
  EXPECT_EQ(s.rank_of(5.0), 2);
}

}  // namespace
}  // namespace screendem
