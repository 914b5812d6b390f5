// The time step and its verbs (README, "The time step"), one instantiation per kernel variant.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/contact/pair_contact.hpp"
#include "solver/contact/wall_contact.hpp"
#include "solver/integrator.hpp"
#include "solver/phase_times.hpp"
#include "solver/simulation.hpp"

namespace screendem {

namespace {

template <bool Friction, bool Rolling, bool MovingWalls, bool Canonical, bool Screen, bool Hertz>
struct Variant {
  static constexpr bool friction = Friction, rolling = Rolling, moving_walls = MovingWalls,
                        canonical = Canonical, screen = Screen, hertz = Hertz;
};

// One dispatch per call: each combination of the scene's physics is its own instantiation.
template <bool... Chosen>
struct VariantDispatch {
  template <class Run>
  static void run(const bool* flags, Run&& run_variant) {
    if constexpr (sizeof...(Chosen) == 6) {
      run_variant(Variant<Chosen...>{});
    } else if (*flags) {
      VariantDispatch<Chosen..., true>::run(flags + 1, run_variant);
    } else {
      VariantDispatch<Chosen..., false>::run(flags + 1, run_variant);
    }
  }
};

}  // namespace

void Simulation::advance(std::int64_t steps) {
  const bool flags[6] = {variant_.friction,  variant_.rolling, variant_.moving_walls,
                         variant_.canonical, variant_.screen,  variant_.hertz};
  VariantDispatch<>::run(flags, [&](auto v) { advance_variant<decltype(v)>(steps); });
}

// The time step (velocity Verlet, PHYSICS.md §1) as its verbs, in the order LAMMPS's Verlet::run
// has them: integrate the first half, decide and update the neighbours (removals, rebuild or ghost
// refresh), compute the forces (each block of spheres then takes its second half-kick while its
// forces are in cache), integrate the bodies' second half, then feed and sample.
template <class V>
void Simulation::advance_variant(std::int64_t steps) {
  RemovalBox removal = removal_box();
  const CellBox& box = search_.box();
  const PairConstants pair{scene_.particle_law,
                           dt_,
                           {{box.length(0), box.length(1), box.length(2)}, search_.inv_length()},
                           scene_.pair_laws.several() ? &scene_.pair_laws : nullptr,
                           particle_damping_,
                           law_damping_.data()};
  wall_state_.resize(walls_.size());

  // steps == 0 computes the forces of the current state only (start-up); otherwise each pass is
  // one whole step and the forces of the step before are reused, never recomputed (a second
  // evaluation would advance the springs twice, and the result would depend on how the run is cut
  // into calls)
  for (std::int64_t pass = steps == 0 ? 0 : 1; pass <= steps; ++pass) {
    if (pass > 0) {
      const DriftCheck drift = integrate_first_half<V>(removal);
      update_neighbours(drift, removal);
    }
    compute_forces<V>(pair, pass > 0);
    if (pass > 0) {
      integrate_second_half();
      if constexpr (V::screen) feed_and_sample();
    }
  }
}

template <class V>
void Simulation::finish_block(std::uint32_t first, std::uint32_t last,
                              const std::vector<WallState>& wall_state, const DeckPose& deck,
                              ContactSum* sums) {
  auto& p = particles_;
  const std::uint32_t n = last - first;
  // per particle: the plane walls in order, then the deck
  auto walls = [&](auto turning) {
    wall_contacts<V::friction, V::rolling, V::hertz, decltype(turning)::value>(
        first, last, wall_state, p, wall_constants_.data(), scene_.materials.size(),
        wall_overlap_.data(), wall_touched_.data(), sums);
  };
  if (V::screen && deck.rocks)
    walls(std::true_type{});
  else
    walls(std::false_type{});
  if constexpr (V::screen) {
    // where the block is over each framed deck (banana, lower decks), all at once
    for (int j = 0; j < decks(); ++j)
      if (contacts_of_deck(j).framed)
        locate_over_deck(contacts_of_deck(j), deck, p, first, n, &over_panel_[j * pair_block],
                         &over_height_[j * pair_block]);
    // a flat deck's lookup, or one through the panels' frames, each inlined, and a rocking deck's
    // turned (chosen once per block: a deck that does not rock pays nothing for it); j: the
    // deck's level
    auto deck_section = [&](auto rocks) {
      auto contacts_with = [&](const DeckConstants& d, auto framed, std::uint32_t k, int j,
                               std::uint32_t& used) {
        const std::size_t at = j * pair_block + k;
        deck_contacts<V::friction, V::rolling, decltype(framed)::value, V::hertz,
                      decltype(rocks)::value>(
            first + k, d, deck, p,
            deck_constants_[j * scene_.materials.size() + p.material_of(first + k)], sums[k], used,
            over_panel_[at], over_height_[at]);
      };
      // one deck: its kind chosen once per block
      auto one_deck = [&](auto framed) {
        for (std::uint32_t k = 0; k < n; ++k) {
          std::uint32_t used = 0;  // the deck slots that hold a contact of this step
          contacts_with(deck_, framed, k, 0, used);
          release_unused_deck_slots<V::friction>(first + k, p, used);
        }
      };
      if (!lower_decks_.empty()) {
        // several decks: the particle's own and the one above it (which it may touch from below
        // after a bounce; the others are farther than any reach), the same slots. Every
        // particle's own deck in one loop, then the deck above for the few within reach below it
        // in another: one loop with one or two decks per particle made the early outs branches
        // that the interleaved decks mispredicted, and most of a lower deck's particles are far
        // below the deck above (each cost the double deck 4 to 6 %, bench_screen). A
        // particle never touches two decks in one step (they are two of the largest particles
        // apart), so the order changes no sum.
        const std::uint8_t* level = p.deck_level.data() + first;
        std::uint32_t* used = deck_slots_used_.data();
        std::uint32_t* lower = on_lower_deck_.data();
        std::uint32_t lower_count = 0;
        // (on a rocking deck every particle of a lower deck looks at the deck above)
        double from_z[most_decks];
        for (int j = 0; j < decks(); ++j)
          from_z[j] = j == 0       ? std::numeric_limits<double>::infinity()
                      : deck.rocks ? -std::numeric_limits<double>::infinity()
                                   : touches_no_deck_above_below_z_[j] + deck.shift_z;
        const double* z = p.z.data() + first;
        // deck j's contacts with particle k, its kind looked up
        auto with_deck = [&](int j, std::uint32_t k) {
          if (contacts_of_deck(j).framed)
            contacts_with(contacts_of_deck(j), std::true_type{}, k, j, used[k]);
          else
            contacts_with(contacts_of_deck(j), std::false_type{}, k, j, used[k]);
        };
        auto own_decks = [&](auto contacts) {
          for (std::uint32_t k = 0; k < n; ++k) {
            const int j = level[k];
            used[k] = 0;
            contacts(j, k);
            lower[lower_count] = k;  // (branch-free: kept when within reach of the deck above)
            lower_count += z[k] > from_z[j];
          }
        };
        // every deck of one kind (the kind chosen once), or not
        bool framed = false, flat = false;
        for (int j = 0; j < decks(); ++j) (contacts_of_deck(j).framed ? framed : flat) = true;
        auto of_kind = [&](auto kind) {
          own_decks([&](int j, std::uint32_t k) {
            contacts_with(contacts_of_deck(j), kind, k, j, used[k]);
          });
        };
        if (framed && flat)
          own_decks(with_deck);
        else if (framed)
          of_kind(std::true_type{});
        else
          of_kind(std::false_type{});
        // the deck above, from below
        for (std::uint32_t q = 0; q < lower_count; ++q) with_deck(level[lower[q]] - 1, lower[q]);
        for (std::uint32_t k = 0; k < n; ++k)
          release_unused_deck_slots<V::friction>(first + k, p, used[k]);
      } else if (deck_.framed) {
        one_deck(std::true_type{});
      } else {
        one_deck(std::false_type{});
      }
    };
    if (deck.rocks)
      deck_section(std::true_type{});
    else
      deck_section(std::false_type{});
  }
  double* __restrict fx = p.fx.data() + first;
  double* __restrict fy = p.fy.data() + first;
  double* __restrict fz = p.fz.data() + first;
  double* __restrict tx = p.tx.data() + first;
  double* __restrict ty = p.ty.data() + first;
  double* __restrict tz = p.tz.data() + first;
  double* __restrict ex = edge_x_.data() + edge_row(first);
  double* __restrict ey = edge_y_.data() + edge_row(first);
  double* __restrict ez = edge_z_.data() + edge_row(first);
  bool bad = false;
  for (std::uint32_t k = 0; k < n; ++k) {
    const ContactSum& sum = sums[k];
    fx[k] = sum.fx, fy[k] = sum.fy, fz[k] = sum.fz;
    tx[k] = sum.tx, ty[k] = sum.ty, tz[k] = sum.tz;
    ex[k] = sum.ex, ey[k] = sum.ey, ez[k] = sum.ez;
    bad |= sum.runaway || !std::isfinite(sum.fx + sum.fy + sum.fz + sum.tx + sum.ty + sum.tz);
  }
  if (bad) [[unlikely]]
    for (std::uint32_t k = 0; k < n; ++k) raise_if_bad(first + k, sums[k]);
}

void Simulation::raise_if_bad(std::uint32_t i, const ContactSum& sum) const {
  const bool finite = std::isfinite(sum.fx + sum.fy + sum.fz + sum.tx + sum.ty + sum.tz);
  if (sum.runaway || !finite)
    throw NumericalFailure(
        finite ? fmt::format("overlap of particle {} is above half the smaller radius",
                             particles_.id[i])
               : fmt::format("force on particle {} is not finite", particles_.id[i]),
        particles_.id[i], step_);
}

void Simulation::raise_failures() {
  const Communicator& comm = comm_;
  const bool mine = pending_failure_.has_value();
  if (!comm.any(mine ? 1u : 0u)) return;
  // every rank learns the smallest failing particle id; the failing ranks keep their message
  const double id = comm.min(mine ? static_cast<double>(pending_failure_->particle_id) : 1e300);
  if (mine) throw *pending_failure_;
  throw NumericalFailure(
      fmt::format("numerical failure of particle {} on another rank", static_cast<GlobalId>(id)),
      static_cast<GlobalId>(id), step_);
}

bool Simulation::pair_overlap_runs_away(std::uint32_t i, const PairConstants& pair) const {
  const auto& p = particles_;
  for (std::uint32_t e = list_.offset[i]; e < list_.offset[i + 1]; ++e) {
    const std::uint32_t j = list_.partner[e];
    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    minimum_image(dx, dy, dz, pair.box);
    const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
    if (overlap > 0.5 * std::min(p.radius[i], p.radius[j])) return true;
  }
  return false;
}

template <class V>
DriftCheck Simulation::integrate_first_half(RemovalBox& removal) {
  auto& p = particles_;
  const std::size_t first_owned = p.first_owned, n = p.size();
  const auto start = std::chrono::steady_clock::now();
  const double gx = gravity_.x(), gy = gravity_.y(), gz = gravity_.z();
  kick_drift(p, dt_, gx, gy, gz);
  if (!bodies_.empty()) bodies_first_half(gx, gy, gz);  // members follow their bodies
  ++step_;
  bool off_its_deck = false;  // a particle off its deck where the box cannot see it
  if constexpr (V::screen) {
    // the sinks move with the deck: overflow past x = L, underflow below the deck
    const DeckPose pose = deck_pose(time());
    removal.upper[0] = scene_.screen->length + pose.shift_x;
    removal.lower[2] = -sink_depth_ + pose.shift_z;
    if (!decks_framed()) {
      track_deck_crossings(p, time(), pose.shift_x, pose.shift_z);
    } else {
      // a banana deck, several decks or a rocking one: the box holds every deck, whose last one
      // reaches farthest and lies lowest (read_lower_decks; a later panel's height is at most its
      // z over cos 60), wherever the rocking turns it; each particle's own deck and panel decide
      // (track_deck_levels)
      const int bottom = decks() - 1;
      removal.upper[0] = path_of_deck(bottom).x_end() + pose.shift_x + rocking_reach_;
      removal.lower[2] = path_of_deck(bottom).lowest_z() - 2.0 * sink_depth_of_deck(bottom) +
                         pose.shift_z - rocking_reach_;
      off_its_deck = track_deck_levels(time(), pose);
    }
  }
  const double rebuild_distance2 = 0.25 * search_.skin() * search_.skin();
  DriftCheck drift = check_drift(p, rebuild_distance2, removal.lower, removal.upper);
  drift.outside |= off_its_deck;
  particle_steps_ += static_cast<std::int64_t>(n - first_owned);
  if (drift.not_finite)
    for (std::size_t i = first_owned; i < n; ++i)
      if (!std::isfinite(p.x[i] + p.y[i] + p.z[i])) {
        NumericalFailure failure(fmt::format("position of particle {} is not finite", p.id[i]),
                                 p.id[i], step_);
        if (!decomposition_) throw failure;
        if (!pending_failure_) pending_failure_ = failure;
      }
  times_.integration += seconds_since(start);
  return drift;
}

void Simulation::size_edges() {
  const std::size_t rows = edges_per_particle_ ? particles_.size() : pair_block;
  for (auto* e : {&edge_x_, &edge_y_, &edge_z_}) {
    reserve_with_slack(*e, rows);
    e->resize(rows);
  }
}

double Simulation::kick_block(std::uint32_t first, std::uint32_t last) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t e = edge_row(first);
  kick(particles_, first, last, edge_x_.data() + e, edge_y_.data() + e, edge_z_.data() + e, dt_,
       gravity_.x(), gravity_.y(), gravity_.z());
  return seconds_since(start);
}

template <class V>
void Simulation::compute_forces(const PairConstants& pair, bool then_kick) {
  auto& p = particles_;
  const auto start = std::chrono::steady_clock::now();
  const double t = time();
  double kicks = 0.0;  // the blocks' second half-kicks: integration, not contacts
  size_edges();
  for (std::size_t w = 0; w < walls_.size(); ++w)
    wall_state_[w] = WallState::at(walls_[w], V::moving_walls ? t : 0.0);
  DeckPose deck;
  if constexpr (V::screen) deck = deck_pose(V::moving_walls ? t : 0.0);
  const auto n = static_cast<std::uint32_t>(p.size());
  constexpr std::uint32_t block = pair_block;
  if constexpr (V::canonical) {
    // per block of particles: the pairs in partner-id order, then walls and deck (finish_block)
    std::chrono::steady_clock::duration walls{};
    try {
      for (auto first = static_cast<std::uint32_t>(p.first_owned); first < n; first += block) {
        const std::uint32_t last = std::min(n, first + block);
        pair_contacts_block<V::friction, V::rolling, true, V::hertz>(
            first, last, p, list_, pair, pair_scratch_, block_sums_.data());
        if (variant_.cohesion)
          cohesion_block(first, last, p, list_, cohesion_, pair.box, pair_scratch_,
                         cohesion_scratch_, block_sums_.data());
        const auto walls_start = std::chrono::steady_clock::now();
        finish_block<V>(first, last, wall_state_, deck, block_sums_.data());
        walls += std::chrono::steady_clock::now() - walls_start;
        if (then_kick) kicks += kick_block(first, last);
      }
    } catch (const NumericalFailure& failure) {
      if (!decomposition_) throw;
      if (!pending_failure_) pending_failure_ = failure;
    }
    times_.wall_contacts += std::chrono::duration<double>(walls).count();
    if (decomposition_) {
      const auto halo_start = std::chrono::steady_clock::now();
      raise_failures();
      times_.halo += seconds_since(halo_start);
    }
  } else {
    // each pair once, scattered to both particles; then walls and deck
    for (auto* a : {&p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz, &edge_x_, &edge_y_, &edge_z_})
      std::fill(a->begin(), a->end(), 0.0);
    const ForceArrays f{p.fx.data(), p.fy.data(),    p.fz.data(),    p.tx.data(),   p.ty.data(),
                        p.tz.data(), edge_x_.data(), edge_y_.data(), edge_z_.data()};
    bool runaway = false;
    for (std::uint32_t first = 0; first < n; first += block) {
      const std::uint32_t last = std::min(n, first + block);
      runaway |= pair_contacts_scatter<V::friction, V::rolling, V::hertz>(first, last, p, list_,
                                                                          pair, pair_scratch_, f);
      if (variant_.cohesion) {
        // while the block's touch flags are at hand; added to what the pairs scattered
        std::fill(block_sums_.begin(), block_sums_.begin() + (last - first), ContactSum{});
        cohesion_block(first, last, p, list_, cohesion_, pair.box, pair_scratch_, cohesion_scratch_,
                       block_sums_.data());
        for (std::uint32_t i = first; i < last; ++i)
          p.fx[i] += block_sums_[i - first].fx, p.fy[i] += block_sums_[i - first].fy,
              p.fz[i] += block_sums_[i - first].fz;
      }
    }
    const auto walls_start = std::chrono::steady_clock::now();
    for (std::uint32_t first = 0; first < n; first += block) {
      const std::uint32_t last = std::min(n, first + block);
      for (std::uint32_t i = first; i < last; ++i)
        block_sums_[i - first] = {p.fx[i],    p.fy[i],
                                  p.fz[i],    p.tx[i],
                                  p.ty[i],    p.tz[i],
                                  edge_x_[i], edge_y_[i],
                                  edge_z_[i], runaway && pair_overlap_runs_away(i, pair)};
      finish_block<V>(first, last, wall_state_, deck, block_sums_.data());
      if (then_kick) kicks += kick_block(first, last);
    }
    times_.wall_contacts += seconds_since(walls_start) - kicks;
  }
  times_.contacts += seconds_since(start) - kicks;
  times_.integration += kicks;
  if (!bodies_.empty()) bodies_collect_forces();
}

void Simulation::integrate_second_half() {
  if (bodies_.empty()) return;
  const auto start = std::chrono::steady_clock::now();
  bodies_second_half(gravity_.x(), gravity_.y(), gravity_.z());
  times_.integration += seconds_since(start);
}

void Simulation::feed_and_sample() {
  const auto start = std::chrono::steady_clock::now();
  if (feeder_ && feeder_->due(time())) feed_particles();
  if (step_ % scene_.analysis.interval == 0) sample_screen();
  times_.screen += seconds_since(start);
}

}  // namespace screendem
