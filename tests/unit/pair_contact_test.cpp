// The particle-particle, particle-wall and particle-wire kernels the time step runs, on single
// configurations with hand-computed forces, and the exact antisymmetry that makes results
// independent of which side computes a pair.

#include "solver/contact/pair_contact.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <random>

#include "solver/contact/deck_contact.hpp"
#include "solver/contact/wall_contact.hpp"

namespace screendem {
namespace {

// Two spheres i = 0, j = 1, each listing the other.
struct Pair {
  ParticleStore p;
  NeighbourList list;
  PairConstants constants{};
  // masses 2 and 2: m* = 1, so that gamma_n is damping itself
  Pair(double kn, double kt, double mu, double damping) {
    p.resize(2);
    p.id = {10, 20};
    p.mass = {2.0, 2.0};
    list.offset = {0, 1, 2};
    list.partner = {1, 0};
    list.pair = {0, 0};
    // the pair's spring as particle 0 sees it, and the one the kernel discards
    list.shear_x = list.shear_y = list.shear_z = {0.0, 0.0};
    constants.law = ContactLaw{kn, 1.0, kt, mu, 0.0};
    constants.damping_per_sqrt_mass = damping;
    constants.dt = 1e-6;
    constants.box.length = {1, 1, 1};
    constants.box.inv_length = {0, 0, 0};
  }
  void place(int k, double x, double y, double z, double r) {
    p.x[k] = x, p.y[k] = y, p.z[k] = z, p.radius[k] = r;
  }
  ContactSum on(std::uint32_t i, bool friction) {
    p.refresh_view_geometry(0);
    p.refresh_view_geometry(1);
    ContactSum s;
    if (friction)
      pair_contacts<true, false>(i, p, list, constants, s);
    else
      pair_contacts<false, false>(i, p, list, constants, s);
    return s;
  }
  // One step of both sides, one call each (particle 1's, whose entry reads the spring negated,
  // writes it): particle 0's sums.
  ContactSum step(bool friction) {
    const ContactSum s = on(0, friction);
    on(1, friction);
    return s;
  }
};

TEST(PairContact, NormalSpringAndDashpotByHand) {
  Pair pair(1e5, 0.0, 0.0, 2.0);
  pair.place(0, 0.0, 0.0, 0.0, 0.002);
  pair.place(1, 0.0039, 0.0, 0.0, 0.002);  // overlap 1e-4 m along -x from i's side
  pair.p.view[0].vx = 0.5;                 // approaching at 0.5 m/s: v_n = (v_i - v_j).n = -0.5
  const ContactSum s = pair.on(0, false);
  // n = (x_i - x_j)/|.| = -x; F_n = (k delta - gamma v_n) n = (10 + 1) N along -x
  EXPECT_NEAR(s.fx, -(1e5 * 1e-4 + 2.0 * 0.5), 1e-12);
  EXPECT_DOUBLE_EQ(s.fy, 0.0);
  EXPECT_FALSE(s.runaway);  // 5 % of the radius
}

// gamma_n = damping per sqrt(m*) times sqrt(m*), m* from the masses the contacts see: a clump
// member's is its clump's (contact_mass), carried in the partner view.
TEST(PairContact, TheDashpotSeesTheReducedMassOfWhatMeets) {
  Pair pair(1e5, 0.0, 0.0, 2.0);
  pair.p.mass = {3.0, 1.0};
  pair.p.set_columns({.clumps = true});
  pair.p.contact_mass = {0.0, 6.0};  // particle 1: a member of a clump of 6 kg; m* = 3 6 / 9 = 2
  pair.place(0, 0.0, 0.0, 0.0, 0.002);
  pair.place(1, 0.0039, 0.0, 0.0, 0.002);
  pair.p.view[0].vx = 0.5;
  const ContactSum s = pair.on(0, false);
  EXPECT_NEAR(s.fx, -(1e5 * 1e-4 + 2.0 * std::sqrt(2.0) * 0.5), 1e-12);
  const ContactSum other = pair.on(1, false);
  EXPECT_EQ(other.fx, -s.fx);
}

TEST(PairContact, ANewContactGetsItsEdgeCorrectionByHand) {
  Pair pair(1e5, 0.0, 0.0, 2.0);
  pair.place(0, 0.0, 0.0, 0.0, 0.002);
  pair.place(1, 0.004 - 1e-7, 0.0, 0.0, 0.002);  // overlap 1e-7 m, less than |v_n| dt = 5e-7 m
  pair.p.view[0].vx = 0.5;
  const ContactSum s = pair.on(0, false);
  // covered fraction f = 0.2: correction (f - 1) k delta + (2 f - 1)(-gamma v_n) = -0.608 N along n
  const double f = 1e-7 / 5e-7, k_delta = 1e5 * 1e-7, dashpot = 2.0 * 0.5;
  EXPECT_NEAR(s.fx, -(k_delta + dashpot), 1e-9);
  EXPECT_NEAR(s.ex, -((f - 1.0) * k_delta + (2.0 * f - 1.0) * dashpot), 1e-9);
  EXPECT_NEAR(s.ex, 0.608, 1e-9);
  EXPECT_EQ(s.ey, 0.0);
  EXPECT_FALSE(s.runaway);
}

TEST(PairContact, AnOverlapAboveHalfTheSmallerRadiusRunsAway) {
  Pair pair(1e5, 0.0, 0.0, 2.0);
  pair.place(0, 0.0, 0.0, 0.0, 0.002);
  pair.place(1, 0.004 - 0.0011, 0.0, 0.0, 0.002);  // 55 % of the radius
  EXPECT_TRUE(pair.on(0, false).runaway);
  EXPECT_TRUE(pair.on(1, false).runaway);
  pair.place(1, 0.004 - 0.0009, 0.0, 0.0, 0.002);  // 45 %
  EXPECT_FALSE(pair.on(0, false).runaway);
}

TEST(PairContact, SeparatedPairContributesExactlyNothing) {
  Pair pair(1e5, 0.3e5, 0.5, 2.0);
  pair.place(0, 0.0, 0.0, 0.0, 0.002);
  pair.place(1, 0.0041, 0.0, 0.0, 0.002);
  pair.p.view[0].vy = 1.0;
  pair.list.shear_y = {1e-5, 0.0};
  const ContactSum s = pair.step(true);
  EXPECT_EQ(s.fx, 0.0);
  EXPECT_EQ(s.fy, 0.0);
  EXPECT_EQ(s.tz, 0.0);
  EXPECT_EQ(pair.list.shear_y[0], 0.0);  // the spring is released when the contact ends
}

TEST(PairContact, TangentialSpringStuckAndSliding) {
  const double kn = 1e5, kt = 2.0 / 7.0 * kn, dt = 1e-6;
  Pair pair(kn, kt, 0.5, 0.0);
  pair.place(0, 0.0, 0.0, 0.0, 0.002);
  pair.place(1, 0.0039, 0.0, 0.0, 0.002);
  pair.p.view[0].vy = 0.1;  // sliding along +y, no spin
  ContactSum s = pair.step(true);
  // stuck (the staggered spring, linear_spring_dashpot.hpp): from a history of 0 the spring now is
  // xi = v_t dt/2, F_t = -k_t xi, and the history half a step ahead xi + v_t dt/2 = v_t dt;
  // torque on i = (-a_i n) x F_t, a_i = r - delta/2
  EXPECT_NEAR(pair.list.shear_y[0], 0.1 * dt, 1e-18);
  EXPECT_NEAR(s.fy, -kt * 0.05 * dt, 1e-15);
  const double a = 0.002 - 0.5e-4;
  // n = -x, F_t = f y: (-a n) x F_t = (a x) x (f y) = a f z
  EXPECT_NEAR(s.tz, a * (-kt * 0.05 * dt), 1e-18);
  // the next step: the spring of the step before plus the mean v_t dt
  s = pair.step(true);
  EXPECT_NEAR(s.fy, -kt * 0.15 * dt, 1e-15);
  EXPECT_NEAR(pair.list.shear_y[0], 0.2 * dt, 1e-18);
  // sliding: a spring beyond mu |F_n| is cut back to it, the history half a step on from there
  pair.list.shear_y[0] = 1.0;
  s = pair.step(true);
  EXPECT_NEAR(std::fabs(s.fy), 0.5 * kn * 1e-4, 1e-12);
  EXPECT_NEAR(pair.list.shear_y[0], 0.5 * kn * 1e-4 / kt + 0.05 * dt, 1e-12);
}

TEST(PairContact, BothSidesComputeExactlyOppositeForces) {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PairBlockScratch scratch;
  for (int trial = 0; trial < 1000; ++trial) {
    Pair pair(1e5, 0.3e5, 0.4, 1.7);
    pair.place(0, 1e-3 * u(rng), 1e-3 * u(rng), 1e-3 * u(rng), 0.002 + 0.001 * u(rng));
    const double gap = pair.p.radius[0] + 0.002 - 2e-4 * (1.0 + u(rng));
    double dir[3] = {u(rng), u(rng), u(rng)};
    const double norm = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    pair.place(1, pair.p.x[0] + gap * dir[0] / norm, pair.p.y[0] + gap * dir[1] / norm,
               pair.p.z[0] + gap * dir[2] / norm, 0.002);
    for (auto a : {&PartnerView::vx, &PartnerView::vy, &PartnerView::vz, &PartnerView::wx,
                   &PartnerView::wy, &PartnerView::wz})
      pair.p.view[0].*a = u(rng), pair.p.view[1].*a = 10 * u(rng);
    const double sx = 1e-5 * u(rng), sy = 1e-5 * u(rng), sz = 1e-5 * u(rng);
    pair.list.shear_x = {sx, 0.0};
    pair.list.shear_y = {sy, 0.0};
    pair.list.shear_z = {sz, 0.0};
    // the pair computed once, from particle 0's side (its spring as 0 computes it) ...
    pair.p.refresh_view_geometry(0);
    pair.p.refresh_view_geometry(1);
    Pair once = pair;
    ContactSum both[2];
    pair_contacts_block<true, false>(0, 2, once.p, once.list, once.constants, scratch, both);
    // ... and from each side (particle 1 writes the spring, as it computes it, negated)
    const ContactSum a = pair.on(0, true), b = pair.on(1, true);
    ASSERT_EQ(a.fx, -b.fx);
    ASSERT_EQ(a.fy, -b.fy);
    ASSERT_EQ(a.fz, -b.fz);
    ASSERT_EQ(both[0].fx, a.fx);
    ASSERT_EQ(both[1].fx, b.fx);
    ASSERT_EQ(once.list.shear_x[0], pair.list.shear_x[0]);
    ASSERT_EQ(once.list.shear_z[0], pair.list.shear_z[0]);
  }
}

TEST(PairContact, RollingResistanceOpposesTheRollingVelocity) {
  Pair pair(1e5, 0.3e5, 0.5, 0.0);
  pair.constants.law.rolling_friction = 0.1;
  pair.p.inv_inertia = {1e6, 1e6};
  pair.place(0, 0.0, 0.0, 0.0, 0.002);
  pair.place(1, 0.0039, 0.0, 0.0, 0.002);
  pair.p.view[0].wz = 5.0;  // rolling about z, perpendicular to n = -x
  pair.p.refresh_view_geometry(0), pair.p.refresh_view_geometry(1);
  ContactSum s;
  pair_contacts<false, true>(0, pair.p, pair.list, pair.constants, s);
  const double r_eff = 0.001, fn = 1e5 * 1e-4;
  EXPECT_NEAR(s.tz, -0.1 * r_eff * fn, 1e-15);
  // a tiny rolling velocity is stopped, not reversed: the torque is capped at what stops it in dt
  pair.p.view[0].wz = 1e-6;
  pair.p.refresh_view_geometry(0);
  s = ContactSum{};
  pair_contacts<false, true>(0, pair.p, pair.list, pair.constants, s);
  EXPECT_NEAR(s.tz, -1e-6 / (2e6 * 1e-6), 1e-15);
}

TEST(WallContact, PlaneSpringDashpotAgainstAMovingWall) {
  ParticleStore p;
  p.set_walls(1);
  p.resize(1);
  p.x = {0.0}, p.y = {0.0}, p.z = {0.0019};
  p.radius = {0.002};
  p.view[0].contact_mass = 4.0;  // with 1.5 per sqrt(kg) below: gamma_n = 3
  p.view[0].vz = -0.2;
  PlaneWall wall;
  // velocity at t = 0: A 2 pi f = 0.0628 m/s up
  wall.motion = HarmonicMotion::linear(0.001, 10.0, {0, 0, 1});
  const std::vector<WallState> state{WallState::at(wall, 0.0)};
  ContactSum s;
  double overlap = 0.0;
  std::uint8_t touched = 0;
  const WallConstants law{ContactLaw{1e5, 0.5, 0.0, 0.0, 0.0}, 1e-6, 1.5};
  wall_contacts<false, false>(0, 1, state, p, &law, 1, &overlap, &touched, &s);
  const double vn = -0.2 - 0.001 * 2.0 * M_PI * 10.0;
  EXPECT_NEAR(s.fz, 1e5 * 1e-4 - 3.0 * vn, 1e-12);
}

// A sphere sliding over the second of two walls: its first contact takes a block of springs from
// the pool, its spring in the wall's slot; the next step finds the spring there, and when the
// sphere leaves the wall the block goes back, all zeros.
TEST(WallContact, ASpringBlockIsHeldFromTheFirstContactToTheLast) {
  ParticleStore p;
  p.set_walls(2);
  p.resize(1);
  p.x = {0.0}, p.y = {0.0}, p.z = {0.0019};  // 0.1 mm into the floor
  p.radius = {0.002};
  p.view[0].contact_mass = 4.0;
  p.view[0].vx = 0.05;
  PlaneWall side, floor;
  side.point = {-1.0, 0.0, 0.0}, side.normal = {1.0, 0.0, 0.0};  // far away
  floor.point = {0.0, 0.0, 0.0}, floor.normal = {0.0, 0.0, 1.0};
  const std::vector<WallState> state{WallState::at(side, 0.0), WallState::at(floor, 0.0)};
  const WallConstants law[2] = {{ContactLaw{1e5, 0.5, 2e4, 0.5, 0.0}, 1e-6},
                                {ContactLaw{1e5, 0.5, 2e4, 0.5, 0.0}, 1e-6}};
  double overlap = 0.0;
  std::uint8_t touched = 0;
  auto step = [&] {
    ContactSum s;
    wall_contacts<true, false>(0, 1, state, p, law, 1, &overlap, &touched, &s);
    return s;
  };
  step();
  const std::uint32_t block = p.wall_block[0];
  ASSERT_NE(block, SpringPool::no_block);
  EXPECT_EQ(p.wall_springs.blocks_in_use(), 1u);
  const double* springs = p.wall_springs.springs(block);
  EXPECT_EQ(springs[0], 0.0);  // the far wall's slot
  const double first = springs[3];
  EXPECT_NEAR(std::abs(first), 0.05 * 1e-6, 1e-12);  // v_t dt along x
  step();  // the same contact: its spring grows in the same slot
  EXPECT_EQ(p.wall_block[0], block);
  EXPECT_NEAR(p.wall_springs.springs(block)[3], 2.0 * first, 1e-3 * std::abs(first));
  p.z[0] += 1e-3;  // off the floor
  step();
  EXPECT_EQ(p.wall_block[0], SpringPool::no_block);
  EXPECT_EQ(p.wall_springs.blocks_in_use(), 0u);
  const std::uint32_t again = p.wall_springs.take();
  EXPECT_EQ(again, block);
  for (std::size_t c = 0; c < 6; ++c) EXPECT_EQ(p.wall_springs.springs(again)[c], 0.0);
}

// A sphere on a round wire along x of a deck in mid-stroke: the force is along the line from the
// wire's axis to the centre, k_n overlap minus the dashpot on the normal velocity relative to the
// deck's (the stroke's analytic velocity at t = 0: A 2 pi f along (cos 45, 0, sin 45)).
TEST(DeckContact, ARoundWireOfAMovingDeckPushesAlongTheLineOfCentres) {
  ScreenSpec screen;
  screen.aperture = 0.01, screen.wire_diameter = 0.002, screen.width = 0.12;
  screen.motion = HarmonicMotion::linear(0.001, 10.0, {std::sqrt(0.5), 0.0, std::sqrt(0.5)});
  const DeckConstants deck = DeckConstants::of(screen, 0);
  const double r = 0.004, overlap = 1e-4, dy = 0.002;
  const double distance = r + screen.wire_radius() - overlap;
  const double dz = std::sqrt(distance * distance - dy * dy);
  ParticleStore p;
  p.resize(1);
  p.x = {0.006}, p.y = {dy}, p.z = {dz};  // between the cross wires at x = 0 and 0.012
  p.radius = {r};
  p.view[0].contact_mass = 4.0;  // with 1.5 per sqrt(kg) below: gamma_n = 3
  p.view[0].vz = -0.1;
  ContactSum s;
  std::uint32_t used = 0;
  deck_contacts<false, false, false>(0, deck, DeckPose::at(screen.motion, Rocking{}, 0.0), p,
                                     WallConstants{ContactLaw{1e5, 0.5, 0.0, 0.0, 0.0}, 1e-6, 1.5},
                                     s, used);
  const double ny = dy / distance, nz = dz / distance;
  const double u = 0.001 * 2.0 * M_PI * 10.0 * std::sqrt(0.5);  // the deck's velocity along x, z
  const double vn = (-0.1 - u) * nz;
  const double fn = 1e5 * overlap - 3.0 * vn;
  EXPECT_NEAR(s.fx, 0.0, 1e-15);
  EXPECT_NEAR(s.fy, fn * ny, 1e-12);
  EXPECT_NEAR(s.fz, fn * nz, 1e-12);
}

// A sphere sliding over a round wire: its first contact takes a block of springs from the pool,
// the next step finds its spring there, and when it leaves the wire the block goes back, all zeros,
// for the next particle to take.
TEST(DeckContact, ASpringBlockIsHeldFromTheFirstContactToTheLast) {
  ScreenSpec screen;
  screen.aperture = 0.01, screen.wire_diameter = 0.002, screen.width = 0.12;
  screen.motion = HarmonicMotion::linear(0.001, 10.0, {std::sqrt(0.5), 0.0, std::sqrt(0.5)});
  const double r = 0.004;
  const std::uint32_t slots = DeckConstants::slots_for(screen, r);
  const DeckConstants deck = DeckConstants::of(screen, slots);
  const DeckPose at_rest = DeckPose::at(screen.motion, Rocking{}, 0.0);
  const WallConstants law{ContactLaw{1e5, 0.5, 2e4, 0.5, 0.0}, 1e-6};
  ParticleStore p;
  p.set_deck_slots(slots);
  p.resize(1);
  p.x = {0.006}, p.y = {0.0}, p.z = {r + screen.wire_radius() - 1e-4};  // on the wire at y = 0
  p.radius = {r};
  p.view[0].contact_mass = 4.0;
  p.view[0].vx = 0.05;
  auto step = [&] {
    ContactSum s;
    std::uint32_t used = 0;
    deck_contacts<true, false, false>(0, deck, at_rest, p, law, s, used);
    release_unused_deck_slots<true>(0, p, used);
    return s;
  };
  step();
  const std::uint32_t block = p.deck_block[0];
  ASSERT_NE(block, SpringPool::no_block);
  EXPECT_EQ(p.deck_springs.blocks_in_use(), 1u);
  ASSERT_EQ(std::popcount(p.deck_held[0]), 1);
  const int q = std::countr_zero(p.deck_held[0]);
  EXPECT_EQ(p.deck_springs.keys(block)[q], 1);  // the wire along x at y = 0: 3 * 0 + 1
  const double first = p.deck_springs.springs(block)[3 * q];
  EXPECT_NE(first, 0.0);
  step();  // the same contact: its spring grows in the same slot
  EXPECT_EQ(p.deck_block[0], block);
  EXPECT_NEAR(p.deck_springs.springs(block)[3 * q], 2.0 * first, 1e-3 * std::abs(first));
  p.z[0] += 1e-3;  // off the wire
  step();
  EXPECT_EQ(p.deck_block[0], SpringPool::no_block);
  EXPECT_EQ(p.deck_held[0], 0u);
  EXPECT_EQ(p.deck_springs.blocks_in_use(), 0u);
  const std::uint32_t again = p.deck_springs.take();
  EXPECT_EQ(again, block);
  for (std::uint32_t k = 0; k < slots; ++k) EXPECT_EQ(p.deck_springs.keys(again)[k], 0);
  for (std::uint32_t k = 0; k < 3 * slots; ++k) EXPECT_EQ(p.deck_springs.springs(again)[k], 0.0);
}

// A banana deck's joint (two 12 cm panels, ten pitches each, at 20 and 10 deg): a sphere on the
// cross wire where they meet touches it under one key whether its centre belongs to the panel
// before the joint or the one after, so that the contact keeps its friction spring across the
// switch of panels. The switch is on the bisector of the panels' normals (DeckPath::panel_of).
TEST(DeckContact, TheWireAtABananaJointIsOneContactFromEitherPanel) {
  ScreenSpec screen;
  screen.aperture = 0.01, screen.wire_diameter = 0.002, screen.width = 0.12;
  screen.length = 0.24;
  screen.inclination_deg = 20.0;
  screen.panels = {{0.12, 20.0, std::nullopt}, {0.12, 10.0, std::nullopt}};
  const DeckPath path = screen.path();
  const double r = 0.004, rw = screen.wire_radius();
  const std::uint32_t slots = DeckConstants::slots_for(screen, r);
  const DeckConstants deck = DeckConstants::of(screen, slots, path, 0);
  const PanelFrame& after = path.panels[1];
  const double half_turn = 0.5 * std::atan2(after.sin_turn, after.cos_turn);
  // along the bisector's normal from the joint, d; along the bisector, e (the switch at e*)
  const double d = r + rw - 1e-4, switch_at = -d * std::tan(half_turn);
  std::vector<std::int32_t> keys[2];
  std::size_t belongs[2] = {9, 9};
  for (int side = 0; side < 2; ++side) {
    const double e = switch_at + (side == 0 ? -1e-5 : 1e-5);
    ParticleStore p;
    p.set_deck_slots(slots);
    p.resize(1);
    p.x = {after.origin_x - d * std::sin(half_turn) + e * std::cos(half_turn)};
    p.y = {0.5 * screen.pitch_y()};  // halfway between two wires along x: out of their reach
    p.z = {after.origin_z + d * std::cos(half_turn) + e * std::sin(half_turn)};
    p.radius = {r};
    belongs[side] = panel_of(path.panels, 2, panel_below(path.panels, 2, p.x[0]), p.x[0], p.z[0]);
    ContactSum s;
    std::uint32_t used = 0;
    const DeckPose at_rest = DeckPose::at(screen.motion, Rocking{}, 0.0);
    std::int32_t panel = -1;
    double height = 0.0;
    locate_over_deck(deck, at_rest, p, 0, 1, &panel, &height);
    deck_contacts<true, false, true>(0, deck, at_rest, p,
                                     WallConstants{ContactLaw{1e5, 0.5, 2e4, 0.5, 0.0}, 1e-6}, s,
                                     used, panel, height);
    ASSERT_NE(p.deck_block[0], SpringPool::no_block);
    for (std::uint32_t q = 0; q < slots; ++q)
      if (const std::int32_t key = p.deck_springs.keys(p.deck_block[0])[q]; key != 0)
        keys[side].push_back(key);
    EXPECT_GT(s.fz, 0.0) << "side " << side;
  }
  EXPECT_EQ(belongs[0], 0u);  // before the switch, on the first panel
  EXPECT_EQ(belongs[1], 1u);
  ASSERT_EQ(keys[0].size(), 1u);
  EXPECT_EQ(keys[0], keys[1]);
}

}  // namespace
}  // namespace screendem
