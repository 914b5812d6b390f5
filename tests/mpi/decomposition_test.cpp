// The parallel layer in process, run by ctest under `mpiexec -n 1..4` (mpi.decomposition_nP): the
// communicator's verbs over the world, over a split of it and on a single rank, and the
// decomposition's migrate and gather_ghosts on particles whose slab is known.

#include "partitioning/decomposition.hpp"

#include <gtest/gtest.h>
#include <mpi.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <set>
#include <vector>

#include "partitioning/mpi_communicator.hpp"
#include "solver/contact/contact_history.hpp"
#include "solver/particles/particle_store.hpp"

namespace screendem {
namespace {

std::vector<std::byte> bytes_of(std::initializer_list<int> values) {
  std::vector<std::byte> out;
  for (int v : values) append_bytes(out, v);
  return out;
}

std::vector<int> ints_of(const std::vector<std::byte>& bytes) {
  std::vector<int> out;
  for (const std::byte* in = bytes.data(); in < bytes.data() + bytes.size();)
    out.push_back(read_bytes<int>(in));
  return out;
}

TEST(Communicator, TheVerbsOverTheWorld) {
  const Communicator world = Communicator::world();
  const int me = world.rank(), ranks = world.size();
  EXPECT_EQ(ranks, Communicator::world_size());
  EXPECT_EQ(world.sum(std::int64_t{me}), ranks * (ranks - 1) / 2);
  EXPECT_EQ(world.any(1u << me), (1u << ranks) - 1u);
  EXPECT_EQ(world.max(std::int64_t{me}), ranks - 1);
  EXPECT_EQ(world.min(static_cast<double>(me)), 0.0);
  std::vector<std::int64_t> v{1, me};
  world.sum(v);
  EXPECT_EQ(v, (std::vector<std::int64_t>{ranks, ranks * (ranks - 1) / 2}));

  // rank r contributes r copies of r: concatenated in rank order
  std::vector<std::byte> mine;
  for (int k = 0; k < me; ++k) append_bytes(mine, me);
  std::vector<int> expected;
  for (int r = 0; r < ranks; ++r)
    for (int k = 0; k < r; ++k) expected.push_back(r);
  EXPECT_EQ(ints_of(world.all_gather(mine)), expected);
  EXPECT_EQ(ints_of(world.gather(mine)), me == 0 ? expected : std::vector<int>{});

  // every rank sends 100 me + r to rank r
  std::vector<std::vector<std::byte>> outgoing(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) outgoing[r] = bytes_of({100 * me + r});
  std::vector<int> received;
  for (int r = 0; r < ranks; ++r) received.push_back(100 * r + me);
  EXPECT_EQ(ints_of(world.exchange(outgoing)), received);

  std::vector<std::byte> from_root = me == 0 ? bytes_of({7, 8, 9}) : std::vector<std::byte>{};
  world.broadcast(from_root);
  EXPECT_EQ(ints_of(from_root), (std::vector<int>{7, 8, 9}));

  std::vector<std::byte> from_lower, from_upper;
  world.swap_with_neighbours(bytes_of({-me}), bytes_of({me}), from_lower, from_upper);
  EXPECT_EQ(ints_of(from_lower), me > 0 ? std::vector<int>{me - 1} : std::vector<int>{});
  EXPECT_EQ(ints_of(from_upper), me + 1 < ranks ? std::vector<int>{-(me + 1)} : std::vector<int>{});
  // around (a periodic x): the ends are each other's neighbours; on two ranks the other rank is
  // both, its to_upper arriving from below and its to_lower from above
  world.swap_with_neighbours(bytes_of({-me}), bytes_of({me}), from_lower, from_upper, true);
  const int below = (me + ranks - 1) % ranks, above = (me + 1) % ranks;
  EXPECT_EQ(ints_of(from_lower), std::vector<int>{below});
  EXPECT_EQ(ints_of(from_upper), std::vector<int>{-above});
}

// Two independent runs in one mpirun: the even and the odd ranks, each its own communicator.
TEST(Communicator, OverASplitOfTheWorld) {
  const int me = Communicator::world_rank(), ranks = Communicator::world_size();
  MPI_Comm half;
  MPI_Comm_split(MPI_COMM_WORLD, me % 2, me, &half);
  const Communicator c = communicator_over(half);
  const int size = me % 2 == 0 ? (ranks + 1) / 2 : ranks / 2;
  EXPECT_EQ(c.size(), size);
  EXPECT_EQ(c.rank(), me / 2);
  EXPECT_EQ(c.sum(std::int64_t{1}), size);
  EXPECT_EQ(ints_of(c.all_gather(bytes_of({me}))).size(), static_cast<std::size_t>(size));
  MPI_Comm_free(&half);
}

TEST(Communicator, OneRankWithoutMpiIsTheIdentity) {
  const Communicator one = Communicator::single();
  EXPECT_EQ(one.size(), 1);
  EXPECT_EQ(one.rank(), 0);
  EXPECT_EQ(one.sum(std::int64_t{5}), 5);
  EXPECT_EQ(one.any(6u), 6u);
  EXPECT_EQ(ints_of(one.all_gather(bytes_of({1, 2}))), (std::vector<int>{1, 2}));
  EXPECT_EQ(ints_of(one.gather(bytes_of({3}))), (std::vector<int>{3}));
  EXPECT_EQ(ints_of(one.exchange({bytes_of({4})})), (std::vector<int>{4}));
  std::vector<std::byte> from_lower = bytes_of({1}), from_upper = bytes_of({2});
  one.swap_with_neighbours(bytes_of({9}), bytes_of({9}), from_lower, from_upper);
  EXPECT_TRUE(from_lower.empty() && from_upper.empty());
}

// 40 particles at x = 0.1 k, k = 0..39, on 0 <= x < 4, start on rank k % P; slab r is
// [4r/P, 4(r+1)/P) (the ends open). Each holds one spring row, with a partner id of 1000 + k.
constexpr int particles = 40;
double x_of(GlobalId id) {
  return 0.1 * static_cast<double>(id);
}

Slabs even_slabs(int ranks) {
  Slabs s;
  s.lower_x.push_back(-std::numeric_limits<double>::infinity());
  for (int r = 1; r < ranks; ++r) s.lower_x.push_back(4.0 * r / ranks);
  s.lower_x.push_back(std::numeric_limits<double>::infinity());
  return s;
}

void start_on_rank_k_mod_p(ParticleStore& p, ContactHistory& history, int me, int ranks) {
  for (int k = me; k < particles; k += ranks) {
    const std::size_t i = p.size();
    p.resize(i + 1);
    p.id[i] = static_cast<GlobalId>(k);
    p.x[i] = x_of(p.id[i]);
    p.radius[i] = 0.01;
    p.mass[i] = 1.0;
    p.refresh_view_geometry(i);
    history.owner.push_back(p.id[i]);
    history.partner.push_back(1000 + p.id[i]);
    history.shear_x.push_back(static_cast<double>(k));
    history.shear_y.push_back(0.0);
    history.shear_z.push_back(0.0);
    history.bridged.push_back(static_cast<std::uint8_t>(k % 2));
  }
  history.sort();
}

TEST(Decomposition, MigrateSendsEachParticleWithItsSpringsToItsSlab) {
  const Communicator world = Communicator::world();
  const int me = world.rank(), ranks = world.size();
  Decomposition d(even_slabs(ranks), 0.25, world);
  ParticleStore p;
  ContactHistory history;
  start_on_rank_k_mod_p(p, history, me, ranks);
  d.migrate(p, history, std::vector<double>(p.x.begin(), p.x.end()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_EQ(d.slabs().rank_of(p.x[i]), me) << "particle " << p.id[i];
    EXPECT_EQ(p.x[i], x_of(p.id[i]));  // its values came along unchanged
  }
  EXPECT_EQ(world.sum(static_cast<std::int64_t>(p.size())), particles);
  // each particle here has its spring row (the rows of those that left stay behind unused until
  // the next export of the list's springs replaces the history)
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto row = std::lower_bound(history.owner.begin(), history.owner.end(), p.id[i]);
    ASSERT_TRUE(row != history.owner.end() && *row == p.id[i]) << "particle " << p.id[i];
    const auto k = static_cast<std::size_t>(row - history.owner.begin());
    EXPECT_EQ(history.partner[k], 1000 + p.id[i]);
    EXPECT_EQ(history.shear_x[k], static_cast<double>(p.id[i]));
    EXPECT_EQ(history.bridged[k], p.id[i] % 2);  // and its bridge
  }
}

TEST(Decomposition, GhostsAreTheNeighboursParticlesWithinTheWidthOfTheFaces) {
  const Communicator world = Communicator::world();
  const int me = world.rank(), ranks = world.size();
  const double width = 0.25;
  Decomposition d(even_slabs(ranks), width, world);
  ParticleStore p;
  ContactHistory history;
  start_on_rank_k_mod_p(p, history, me, ranks);
  d.migrate(p, history, std::vector<double>(p.x.begin(), p.x.end()));
  const std::size_t owned = p.size();
  d.gather_ghosts(p);
  EXPECT_EQ(p.first_owned, d.ghosts());
  EXPECT_EQ(p.size() - p.first_owned, owned);
  std::set<GlobalId> ghosts, expected;
  for (std::size_t i = 0; i < p.first_owned; ++i) {
    ghosts.insert(p.id[i]);
    EXPECT_EQ(p.view[i].x, x_of(p.id[i]));
  }
  const double lower = me > 0 ? 4.0 * me / ranks : -1e9;
  const double upper = me + 1 < ranks ? 4.0 * (me + 1) / ranks : 1e9;
  for (int k = 0; k < particles; ++k) {
    const double x = x_of(static_cast<GlobalId>(k));
    const int owner_rank = d.slabs().rank_of(x);
    if ((owner_rank == me - 1 && x >= lower - width) || (owner_rank == me + 1 && x < upper + width))
      expected.insert(static_cast<GlobalId>(k));
  }
  EXPECT_EQ(ghosts, expected);
}

}  // namespace
}  // namespace screendem

int main(int argc, char** argv) {
  screendem::MpiSession mpi(argc, argv);
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
