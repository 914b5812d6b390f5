// The linked-cell search against a brute-force O(N^2) search on random polydisperse packings.

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "solver/contact/contact_history.hpp"
#include "solver/particles/neighbour_list.hpp"

namespace screendem {
namespace {

ParticleStore random_particles(std::size_t n, const CellBox& box, double r_min, double r_max,
                               std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  ParticleStore p;
  p.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    p.x[i] = std::uniform_real_distribution<double>(box.lower[0], box.upper[0])(rng);
    p.y[i] = std::uniform_real_distribution<double>(box.lower[1], box.upper[1])(rng);
    p.z[i] = std::uniform_real_distribution<double>(box.lower[2], box.upper[2])(rng);
    p.radius[i] = std::uniform_real_distribution<double>(r_min, r_max)(rng);
    p.mass[i] = 1.0 + 0.001 * static_cast<double>(i % 13);
    p.id[i] = 1000 + 7 * (n - i);  // ids not in storage order
  }
  return p;
}

using PairSet = std::set<std::pair<GlobalId, GlobalId>>;

PairSet brute_force(const ParticleStore& p, const CellBox& box, double skin) {
  PairSet pairs;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      double d[3] = {p.x[i] - p.x[j], p.y[i] - p.y[j], p.z[i] - p.z[j]};
      for (int a = 0; a < 3; ++a)
        if (box.periodic[a]) d[a] -= box.length(a) * std::round(d[a] / box.length(a));
      const double reach = p.radius[i] + p.radius[j] + skin;
      if (d[0] * d[0] + d[1] * d[1] + d[2] * d[2] < reach * reach) pairs.insert({p.id[i], p.id[j]});
    }
  return pairs;
}

// Each pair is numbered in the order of the entries that set it (the first side's), both of its
// entries name it (one rank: no ghosts), and where the list keeps springs it has one.
void expect_pairs_numbered(const NeighbourList& list) {
  std::uint32_t next = 0;
  for (std::uint32_t i = 0; i + 1 < list.offset.size(); ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
      if (sets_pair(i, list.partner[e], 0)) {
        ASSERT_EQ(list.pair[e], next++) << "entry " << e;
      } else {
        ASSERT_LT(list.pair[e], next) << "entry " << e;
      }
      ASSERT_EQ(list.pair[entry_with(list, list.partner[e], i)], list.pair[e]) << "entry " << e;
    }
  EXPECT_EQ(list.pair.size(), list.entries());
  EXPECT_EQ(2 * next, list.entries());
  if (!list.kept.springs) return;
  EXPECT_EQ(next, list.pairs());
  EXPECT_EQ(list.shear_x.size(), list.pairs() + 1);  // and the discarded one
}

void expect_same_as_brute_force(ParticleStore p, const CellBox& box, double skin) {
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  const PairSet expected = brute_force(p, box, skin);
  NeighbourSearch search(box, skin, r_max);
  NeighbourList list;
  search.rebuild(p, list);
  PairSet found;
  const std::vector<std::uint32_t> owner = owners_of_entries(list);
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
      if (e > list.offset[i]) {
        EXPECT_LT(p.id[list.partner[e - 1]], p.id[list.partner[e]]) << "not in id order";
      }
      found.insert({p.id[i], p.id[list.partner[e]]});
      // the view holds the mass the dashpot sees
      ASSERT_EQ(owner[e], i);
      EXPECT_EQ(p.view[list.partner[e]].contact_mass, p.mass[list.partner[e]]);
    }
  }
  EXPECT_EQ(found, expected);
  EXPECT_GT(expected.size(), 0u);
  expect_pairs_numbered(list);  // one rank: every pair has two entries
}

TEST(NeighbourSearch, PolydisperseBoxMatchesBruteForce) {
  CellBox box{{0, 0, 0}, {0.05, 0.04, 0.03}, {false, false, false}};
  expect_same_as_brute_force(random_particles(2000, box, 0.0005, 0.002, 1), box, 0.0005);
}

// The cells are numbered over the layers along z that hold particles (a screen's bed in its tall
// box): a thin band, and the same search again once the band has spread over the whole height and
// settled into another band.
TEST(NeighbourSearch, ParticlesInAFewLayersOfATallBoxMatchBruteForce) {
  const CellBox tall{{0, 0, 0}, {0.03, 0.02, 0.2}, {false, true, false}};
  const CellBox band{{0, 0, 0.08}, {0.03, 0.02, 0.088}, {false, true, false}};
  expect_same_as_brute_force(random_particles(800, band, 0.0005, 0.0015, 8), tall, 0.0004);

  NeighbourSearch search(tall, 0.0004, 0.0015);
  NeighbourList list;
  for (const CellBox& where : {tall, band, CellBox{{0, 0, 0.01}, {0.03, 0.02, 0.014}}}) {
    ParticleStore p = random_particles(800, where, 0.0005, 0.0015, 9);
    search.rebuild(p, list);
    PairSet found;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
        found.insert({p.id[i], p.id[list.partner[e]]});
    EXPECT_EQ(found, brute_force(p, tall, 0.0004));
    EXPECT_GT(found.size(), 100u);
  }
}

TEST(NeighbourSearch, PeriodicAxesMatchBruteForceWithMinimumImage) {
  CellBox box{{-0.01, 0, 0}, {0.03, 0.02, 0.03}, {true, true, false}};
  expect_same_as_brute_force(random_particles(1500, box, 0.0005, 0.0015, 2), box, 0.0004);
}

TEST(NeighbourSearch, PeriodicAxesOfTwoAndThreeCellsListEachPairOnce) {
  // cutoff 2 * 0.0015 + 0.0004 = 0.0034 m: 2 cells along x, 3 along y, where a cell's neighbour
  // across the periodic face is also its neighbour inside the box
  CellBox box{{0, 0, 0}, {0.0085, 0.0105, 0.03}, {true, true, false}};
  expect_same_as_brute_force(random_particles(400, box, 0.0005, 0.0015, 5), box, 0.0004);
}

TEST(NeighbourSearch, ThousandSpheresInOneCell) {
  // one large sphere makes the cells big; a thousand small ones crowd a single cell
  CellBox box{{0, 0, 0}, {0.1, 0.1, 0.1}, {false, false, false}};
  ParticleStore p = random_particles(1000, CellBox{{0.001, 0.001, 0.001}, {0.02, 0.02, 0.02}, {}},
                                     0.0002, 0.0008, 3);
  const std::size_t n = p.size();
  ParticleStore all = p;
  all.resize(n + 1);
  all.x[n] = 0.08, all.y[n] = 0.08, all.z[n] = 0.08, all.radius[n] = 0.015, all.mass[n] = 1.0;
  all.id[n] = 5;
  expect_same_as_brute_force(all, box, 0.0003);
}

// A spring value that encodes its pair and is antisymmetric, as a real spring is: f(j, i) = -f(i,
// j).
double encoded_spring(GlobalId i, GlobalId j) {
  return (static_cast<double>(i) - static_cast<double>(j)) *
         (1.0 + 1e-3 * static_cast<double>((i + j) % 97));
}

// A storage order that scatters the particles: k -> 37 k mod n, a permutation while 37 does not
// divide n.
std::vector<std::uint32_t> shuffled_order(std::size_t n) {
  std::vector<std::uint32_t> order(n);
  for (std::uint32_t k = 0; k < n; ++k) order[k] = (k * 37) % static_cast<std::uint32_t>(n);
  return order;
}

// Every entry, both sides, holds its pair's encoded spring.
void expect_springs_encoded(const ParticleStore& p, const NeighbourList& list) {
  std::size_t checked = 0;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e, ++checked)
      ASSERT_EQ(spring_of(list, i, e)[0], encoded_spring(p.id[i], p.id[list.partner[e]]));
  EXPECT_GT(checked, 100u);
}

void expect_history_survives_reorder(bool only_one_side) {
  CellBox box{{0, 0, 0}, {0.02, 0.02, 0.02}, {false, false, false}};
  ParticleStore p = random_particles(400, box, 0.0008, 0.0012, 4);
  NeighbourSearch search(box, 0.0005, 0.0012);
  NeighbourList list;
  search.rebuild(p, list);
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
      if (sets_pair(i, list.partner[e], 0))
        set_spring(list, i, e, {encoded_spring(p.id[i], p.id[list.partner[e]]), 0.0, 0.0});
  // with canonical_order = false the side that computes the pair exports both orientations
  ContactHistory history;
  export_history(p, list, history,
                 only_one_side ? SpringHolders::later_partner : SpringHolders::every_entry);
  // shuffle the storage order, rebuild, import: every entry, both sides, gets its spring back
  p.permute(shuffled_order(p.size()));
  search.rebuild(p, list);
  import_history(p, history, list);
  expect_springs_encoded(p, list);
}

TEST(NeighbourSearch, HistorySurvivesARebuildThatReordersParticles) {
  expect_history_survives_reorder(false);
}

TEST(NeighbourSearch, HistoryHeldByOneSideReachesBothAfterARebuild) {
  expect_history_survives_reorder(true);
}

// One rank's export without a sort: each particle notes where its rows are, and the note follows
// it through removals and reorders to the import.
TEST(NeighbourSearch, HistoryExportedByIndexFollowsRemovalsAndReorders) {
  CellBox box{{0, 0, 0}, {0.02, 0.02, 0.02}, {false, false, false}};
  ParticleStore p = random_particles(400, box, 0.0008, 0.0012, 4);
  NeighbourSearch search(box, 0.0005, 0.0012);
  NeighbourList list;
  search.rebuild(p, list);
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
      if (sets_pair(i, list.partner[e], 0))
        set_spring(list, i, e, {encoded_spring(p.id[i], p.id[list.partner[e]]), 0.0, 0.0});
  ContactHistoryByIndex history;
  ContactHistory sorted;
  export_history_by_index(p, list, history);
  export_history(p, list, sorted, SpringHolders::every_entry);
  // each pair once (the sorted export holds both orientations)
  ASSERT_EQ(2 * history.size(), sorted.size());
  // one first row per particle and the end, the partner by its index at the export, and no
  // bridges (the list keeps none)
  EXPECT_EQ(history.first_row.size(), p.size() + 1);
  EXPECT_TRUE(history.bridged.empty());
  EXPECT_EQ(history.partner_at_export.size(), history.size());
  EXPECT_EQ(history.shear_x.size(), history.size());
  // every seventh particle removed, the rest shuffled, then the cell sort of the rebuild
  std::vector<std::uint8_t> keep(p.size());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = i % 7 != 3;
  p.compact(keep);
  p.permute(shuffled_order(p.size()));
  search.rebuild(p, list);
  import_history(p, history, list);
  expect_springs_encoded(p, list);
}

TEST(NeighbourSearch, KeepsOnlyTheHistoryTheLawsAskFor) {
  CellBox box{{0, 0, 0}, {0.02, 0.02, 0.02}, {false, false, false}};
  ParticleStore p = random_particles(400, box, 0.0008, 0.0012, 5);
  NeighbourSearch search(box, 0.0005, 0.0012);
  NeighbourList list;
  search.rebuild(p, list);  // by default a list keeps springs and no bridges
  EXPECT_EQ(list.pair.size(), list.entries());
  EXPECT_EQ(list.shear_x.size(), list.entries() / 2 + 1);  // each pair's and the discarded one
  EXPECT_TRUE(list.bridged.empty());

  // frictionless liquid bridges: no springs at all, and the bridges survive a reordering rebuild
  list.kept = {false, true};
  search.rebuild(p, list);
  ASSERT_GT(list.entries(), 100u);
  EXPECT_TRUE(list.shear_x.empty() && list.shear_y.empty() && list.shear_z.empty());
  EXPECT_EQ(list.pair.size(), list.entries());  // numbered all the same: the kernel finds by them
  ASSERT_EQ(list.bridged.size(), list.entries());
  const std::vector<std::uint32_t> owner = owners_of_entries(list);
  for (std::uint32_t e = 0; e < list.entries(); ++e)
    list.bridged[e] = (p.id[owner[e]] + p.id[list.partner[e]]) % 3 == 0;
  ContactHistory history;
  export_history(p, list, history, SpringHolders::every_entry);
  ASSERT_GT(history.size(), 0u);
  for (std::size_t h = 0; h < history.size(); ++h) ASSERT_EQ(history.shear_x[h], 0.0);
  p.permute(shuffled_order(p.size()));
  search.rebuild(p, list);
  for (std::uint32_t e = 0; e < list.entries(); ++e) ASSERT_EQ(list.bridged[e], 0);
  import_history(p, history, list);
  auto expect_bridges = [&p, &list] {
    const std::vector<std::uint32_t> owner_now = owners_of_entries(list);
    for (std::uint32_t e = 0; e < list.entries(); ++e)
      ASSERT_EQ(list.bridged[e], (p.id[owner_now[e]] + p.id[list.partner[e]]) % 3 == 0 ? 1 : 0);
  };
  expect_bridges();
  // by export index: the bridges alone, no spring columns
  ContactHistoryByIndex by_index;
  export_history_by_index(p, list, by_index);
  EXPECT_TRUE(by_index.shear_x.empty() && by_index.shear_y.empty() && by_index.shear_z.empty());
  EXPECT_EQ(by_index.bridged.size(), by_index.size());
  p.permute(shuffled_order(p.size()));
  search.rebuild(p, list);
  import_history(p, by_index, list);
  expect_bridges();
}

// keep_of(i): whether particle i (storage index after the rebuild) stays
template <class KeepOf>
void expect_removal_in_place_as_a_rebuild(KeepOf keep_of) {
  CellBox box{{0, 0, 0}, {0.02, 0.02, 0.02}, {false, false, false}};
  ParticleStore p = random_particles(600, box, 0.0008, 0.0012, 6);
  NeighbourSearch search(box, 0.0005, 0.0012);
  NeighbourList list;
  list.kept = {true, true};
  search.rebuild(p, list);
  const std::vector<std::uint32_t> owner_before = owners_of_entries(list);
  for (std::uint32_t e = 0; e < list.entries(); ++e) {
    const std::uint32_t i = owner_before[e];
    const GlobalId a = p.id[i], b = p.id[list.partner[e]];
    list.bridged[e] = (a + b) % 3 == 0;
    if (!sets_pair(i, list.partner[e], 0)) continue;
    if ((a + b) % 5 == 0)
      set_spring(list, i, e, {-0.0, -0.0, -0.0});  // a spring all zero but for its sign
    else
      set_spring(list, i, e, {encoded_spring(a, b), 1.0, -encoded_spring(a, b)});
  }
  std::vector<std::uint8_t> keep(p.size());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = keep_of(i);
  std::vector<std::uint32_t> scratch;
  remove_from_list(list, keep, 0, scratch);
  p.compact(keep);

  ASSERT_EQ(list.offset.size(), p.size() + 1);
  PairSet found;
  const std::vector<std::uint32_t> owner = owners_of_entries(list);
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
      const std::uint32_t j = list.partner[e];
      const GlobalId a = p.id[i], b = p.id[j];
      found.insert({a, b});
      if (e > list.offset[i]) {
        ASSERT_LT(p.id[list.partner[e - 1]], b) << "not in id order";
      }
      EXPECT_EQ(p.view[j].contact_mass, p.mass[j]);  // moved with its particle
      EXPECT_EQ(list.bridged[e], (a + b) % 3 == 0 ? 1 : 0);
      const std::array<double, 3> s = spring_of(list, i, e);
      if ((a + b) % 5 == 0 && (a + b) % 3 != 0) {
        // what a rebuild carries over: a zero spring without a bridge comes back +0
        EXPECT_FALSE(std::signbit(s[0]) || std::signbit(s[1]) || std::signbit(s[2]));
        EXPECT_FALSE(std::signbit(list.shear_x[list.pair[e]]));  // as stored, too
      } else if ((a + b) % 5 != 0) {
        EXPECT_EQ(s[0], encoded_spring(a, b));
        EXPECT_EQ(s[2], -encoded_spring(a, b));
      }
    }
  expect_pairs_numbered(list);
  EXPECT_EQ(found, brute_force(p, box, 0.0005));
  EXPECT_GT(found.size(), 200u);
}

TEST(NeighbourSearch, ParticlesRemovedInPlaceLeaveTheListARebuildWouldGive) {
  expect_removal_in_place_as_a_rebuild([](std::size_t i) { return i % 5 != 2; });
}

// Without springs the pairs are numbered all the same (the pair kernel finds the partner's side of
// a pair by its number).
TEST(NeighbourSearch, ParticlesRemovedInPlaceFromAListWithoutHistoryKeepItsPairsNumbered) {
  CellBox box{{0, 0, 0}, {0.02, 0.02, 0.02}, {false, false, false}};
  ParticleStore p = random_particles(600, box, 0.0008, 0.0012, 7);
  NeighbourSearch search(box, 0.0005, 0.0012);
  NeighbourList list;
  list.kept = {false, false};
  search.rebuild(p, list);
  expect_pairs_numbered(list);
  std::vector<std::uint8_t> keep(p.size());
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = i % 3 != 1;
  std::vector<std::uint32_t> scratch;
  const std::size_t entries_before = list.entries();
  remove_from_list(list, keep, 0, scratch);
  p.compact(keep);
  EXPECT_LT(list.entries(), entries_before);
  EXPECT_TRUE(list.shear_x.empty());
  expect_pairs_numbered(list);
}

TEST(NeighbourSearch, ParticlesRemovedLateInStorageLeaveTheEarlierRowsAsARebuild) {
  // the rows before the first that goes keep their places; their entries with a partner that
  // goes do not
  expect_removal_in_place_as_a_rebuild([](std::size_t i) { return i < 450 || i % 7 != 3; });
  expect_removal_in_place_as_a_rebuild([](std::size_t i) { return i != 599; });
  expect_removal_in_place_as_a_rebuild([](std::size_t) { return true; });
}

}  // namespace
}  // namespace screendem
