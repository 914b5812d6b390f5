// The neighbour list's upkeep in the time step: particles that left removed (each an event of
// where it went), the list rebuilt with its springs, or the ghosts refreshed.

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "solver/phase_times.hpp"
#include "solver/simulation.hpp"

namespace screendem {

namespace {

// The history in form H, switched to it (empty) if it held the other form.
template <class H, class Variant>
H& held_as(Variant& history) {
  if (!std::holds_alternative<H>(history)) history.template emplace<H>();
  return std::get<H>(history);
}

}  // namespace

void Simulation::record_removals(const std::vector<std::uint8_t>& keep, std::size_t first) {
  // in id order, so that sums over removals do not depend on the storage order
  removed_.clear();
  std::vector<std::uint8_t> clump_counted(bodies_.size(), 0);
  for (std::size_t k = 0; k < keep.size(); ++k) {
    if (keep[k]) continue;
    const std::size_t i = first + k;
    const std::int32_t body = particles_.body_of(i);
    if (body == 0) {
      removed_.push_back(removal_of(static_cast<std::uint32_t>(i)));
    } else if (!clump_counted[body - 1]) {
      // a clump leaves as one, with its whole mass: through the deck if any member did, else
      // over the discharge if any member did, else escaped
      clump_counted[body - 1] = 1;
      const ClumpBody& b = bodies_[body - 1];
      RemovalEvent e = removal_of(index_of_id_[b.members.front()]);
      for (GlobalId id : b.members) {
        const RemovalEvent m = removal_of(index_of_id_[id]);
        if (m.kind < e.kind) e = m;  // underflow < overflow < escaped
      }
      e.id = b.members.front();
      e.mass = b.mass;
      removed_.push_back(e);
    }
  }
  for (std::size_t b = 0; b < bodies_.size(); ++b)
    if (clump_counted[b]) bodies_[b].members.clear();  // gone; its index stays for the others
  std::sort(removed_.begin(), removed_.end(),
            [](const RemovalEvent& a, const RemovalEvent& b) { return a.id < b.id; });
  for (const RemovalEvent& e : removed_) {
    ++balance_.count(e.kind);
    balance_.mass(e.kind) += mass_units(e.mass);
    if (record_) record_of_deck(e.deck).removed(e);
  }
}

void Simulation::rebuild_neighbours(const std::vector<std::uint8_t>* keep) {
  // the springs leave the old list by pair of ids and come back into the new one; on one rank
  // every particle stays, so each can note where its springs are (no sort, no search)
  if (keeps_history()) {
    if (!decomposition_ && spring_holders() == SpringHolders::every_entry)
      export_history_by_index(particles_, list_, held_as<ContactHistoryByIndex>(history_));
    else
      export_history(particles_, list_, held_as<ContactHistory>(history_), spring_holders());
  }
  if (decomposition_) rebalance();       // needs the old list (its costs)
  particles_.drop_ghosts();              // keep is indexed over the owned particles
  if (keep && clumps_) index_members();  // the removals below look members up, without ghosts
  if (keep) {
    record_removals(*keep, 0);
    particles_.compact(*keep);  // a removed particle's springs find no entry and are dropped
  }
  if (clumps_) wrap_bodies();
  if (decomposition_) {
    // into the periodic box first, so that a particle that left it through a periodic face goes
    // to the rank whose slab it is in now (search_.prepare wraps again: a no-op then)
    search_.wrap_periodic(particles_);
    // a clump's members go where its centre of mass is
    rank_x_.resize(particles_.size());
    for (std::size_t i = 0; i < particles_.size(); ++i) {
      const std::int32_t body = particles_.body_of(i);
      rank_x_[i] = body != 0 ? bodies_[body - 1].position.x() : particles_.x[i];
    }
    decomposition_->migrate(particles_, std::get<ContactHistory>(history_), rank_x_);
    if (clumps_) migrate_bodies();
  }
  search_.prepare(particles_);
  if (decomposition_) decomposition_->gather_ghosts(particles_);
  if (clumps_) attach_members();  // before the list, which leaves out the pairs inside a clump
  build_list();
  ++rebuilds_;
}

void Simulation::remove_in_place(const std::vector<std::uint8_t>& keep) {
  auto& p = particles_;
  const std::size_t ghosts = p.first_owned;
  record_removals(keep, ghosts);
  // a flag per particle, the ghosts' from the ranks that own them
  keep_all_.assign(ghosts, 1);
  keep_all_.insert(keep_all_.end(), keep.begin(), keep.end());
  if (decomposition_) {
    const auto halo_start = std::chrono::steady_clock::now();
    decomposition_->refresh_ghosts(p);  // this step's views, while the ghosts are as they were
    decomposition_->find_departed_ghosts(keep_all_);
    times_.halo += seconds_since(halo_start);
  }
  remove_from_list(list_, keep_all_, static_cast<std::uint32_t>(ghosts), new_index_);
  if (decomposition_) decomposition_->renumber_after_removal(keep_all_, new_index_);
  p.compact(keep_all_);
  p.first_owned = static_cast<std::size_t>(
      std::count(keep_all_.begin(), keep_all_.begin() + static_cast<long>(ghosts), 1));
}

void Simulation::build_list() {
  search_.build(particles_, list_);
  if (keeps_history())
    std::visit([this](const auto& h) { import_history(particles_, h, list_); }, history_);
}

RemovalEvent Simulation::removal_of(std::uint32_t i) const {
  const auto& p = particles_;
  RemovalEvent e;
  e.t = time();
  e.id = p.id[i];
  e.size_class = p.size_class[i];
  e.mass = p.mass[i];
  // NaN when it never crossed x = 0 (or the scene has no screen)
  e.residence =
      p.columns().screen_times ? e.t - p.entry_time[i] : std::numeric_limits<double>::quiet_NaN();
  e.x = p.x[i];
  // a screen: underflow, overflow or escaped from the deck it is on, x along that deck
  if (scene_.screen) classify_on_its_deck(i, deck_pose(e.t), e);
  return e;
}

Simulation::RemovalBox Simulation::removal_box() const {
  const CellBox& box = search_.box();
  const double inf = std::numeric_limits<double>::infinity();
  RemovalBox r;
  for (int a = 0; a < 3; ++a) {
    r.lower[a] = box.periodic[a] ? -inf : box.lower[a];
    r.upper[a] = box.periodic[a] ? inf : box.upper[a];
  }
  return r;
}

void Simulation::update_neighbours(DriftCheck drift, const RemovalBox& removal) {
  auto& p = particles_;
  const auto start = std::chrono::steady_clock::now();
  if (decomposition_) {
    // rebuild and remove on every rank at the same steps: where one rank needs it
    const auto halo_start = std::chrono::steady_clock::now();
    const std::uint32_t any = comm_.any((drift.moved_far ? 1u : 0u) | (drift.outside ? 2u : 0u));
    drift.moved_far = any & 1u, drift.outside = any & 2u;
    times_.halo += seconds_since(halo_start);
  }
  // A rebuild wraps the periodic coordinates: with a periodic axis its steps are part of the
  // state. Without one, a step where particles only left removes them from the store, the list
  // and the neighbours' ghosts in place (no clumps: removes_in_place); the list still holds for
  // the others, whose reference positions stay where they were.
  if (drift.outside || drift.moved_far) stop_if_too_fast();
  if (drift.outside) {
    const std::size_t first_owned = p.first_owned, n = p.size();
    keep_.resize(n - first_owned);
    for (std::size_t i = first_owned; i < n; ++i)
      keep_[i - first_owned] = inside_box(p.x[i], p.y[i], p.z[i], removal.lower, removal.upper);
    if (scene_.screen && decks_framed()) {
      // off the deck it is on where the box cannot see it: below a later panel of a banana deck,
      // past a lower deck's end, the fines under the last deck, off a rocking deck
      const DeckPose pose = deck_pose(time());
      for (std::size_t i = first_owned; i < n; ++i)
        if (leaves_its_deck(i, pose)) keep_[i - first_owned] = 0;
    }
    // a clump with one member out goes out whole (its event is the first member out)
    for (const ClumpBody& b : bodies_) {
      bool out = false;
      for (GlobalId id : b.members) out |= !keep_[index_of_id_[id] - first_owned];
      if (out)
        for (GlobalId id : b.members) keep_[index_of_id_[id] - first_owned] = 0;
    }
    if (removes_in_place() && !drift.moved_far)
      remove_in_place(keep_);
    else
      rebuild_neighbours(&keep_);
  } else if (drift.moved_far) {
    rebuild_neighbours();
  } else if (decomposition_) {
    const auto halo_start = std::chrono::steady_clock::now();
    decomposition_->refresh_ghosts(p);
    times_.halo += seconds_since(halo_start);
  }
  times_.neighbour += seconds_since(start);
}

void Simulation::stop_if_too_fast() {
  const auto& p = particles_;
  for (std::size_t i = p.first_owned; i < p.size(); ++i) {
    // the drift moved it by the half-step velocity times dt (squares: an overflow is too fast)
    const double speed2 = p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i] + p.vz[i] * p.vz[i];
    if (!(speed2 * dt_ * dt_ > p.radius[i] * p.radius[i])) continue;
    const double moved = dt_ * std::hypot(p.vx[i], p.vy[i], p.vz[i]);
    NumericalFailure failure(
        fmt::format("particle {} moved {:.3g} m in one step (at {:.3g} m/s), more than its radius "
                    "{:.3g} m: it can pass through a wall, a wire or another particle unseen; "
                    "lower its speed or the time step",
                    p.id[i], moved, moved / dt_, p.radius[i]),
        p.id[i], step_);
    if (!decomposition_) throw failure;
    if (!pending_failure_) pending_failure_ = failure;
    return;
  }
}

}  // namespace screendem
