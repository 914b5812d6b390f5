// The simulation's state to and from a CheckpointState (DESIGN.md §4): a restart continues bit for
// bit, on any rank count.

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "solver/simulation.hpp"

namespace screendem {

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

// The x that decides each particle's rank: its own, or its clump's centre of mass; throws
// std::invalid_argument when the checkpoint's particles and clumps do not agree.
std::vector<double> rank_positions(const ParticleStore& p, const std::vector<ClumpBody>& bodies,
                                   GlobalId next_id) {
  std::vector<double> body_x(next_id, not_a_number);
  for (const ClumpBody& b : bodies)
    for (GlobalId id : b.members) {
      if (id >= next_id)
        throw std::invalid_argument("a clump in the checkpoint has an unknown member");
      body_x[id] = b.position.x();
    }
  std::vector<double> rank_x(p.x.begin(), p.x.end());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.id[i] >= next_id)
      throw std::invalid_argument(fmt::format(
          "the checkpoint's particle id {} is beyond its next id {}", p.id[i], next_id));
    if ((p.body_of(i) != 0) != !std::isnan(body_x[p.id[i]]))
      throw std::invalid_argument(
          fmt::format("the checkpoint's particle {} and its clumps do not agree", p.id[i]));
    if (p.body_of(i) != 0) rank_x[i] = body_x[p.id[i]];
  }
  return rank_x;
}

}  // namespace

void Simulation::restore(const CheckpointState& s) {
  if (s.time_step != dt_)
    throw std::invalid_argument(fmt::format(
        "the checkpoint's time step {:g} s differs from this scene's {:g} s", s.time_step, dt_));
  step_ = s.step;
  next_id_ = s.next_id;
  last_rebalance_ = step_;
  if (feeder_) feeder_->restore(s.feeder_attempts, s.feeder_inserted);
  // every particle, then this rank's slab, cut by the checkpoint's own particles
  ParticleStore all;
  all.set_layout_of(particles_);
  if (s.particles.size() != s.particle_count * all.packed_size())
    throw std::invalid_argument(fmt::format(
        "the checkpoint holds {} bytes for {} particles, this scene stores {} per particle",
        s.particles.size(), s.particle_count, all.packed_size()));
  const std::byte* in = s.particles.data();
  for (std::uint64_t k = 0; k < s.particle_count; ++k) in = all.unpack(in);
  std::vector<ClumpBody> bodies = unpack_bodies(s.bodies);
  const std::vector<double> rank_x = rank_positions(all, bodies, next_id_);
  if (decomposition_) {
    std::vector<std::int64_t> cost(static_cast<std::size_t>(split_.back()), 1);
    for (std::size_t i = 0; i < all.size(); ++i)
      cost[std::min(cost.size() - 1, static_cast<std::size_t>(std::max(
                                         0.0, (all.x[i] - first_cell_x_) / cell_width_)))] += 16;
    split_ = partition(cost, decomposition_->ranks());
    decomposition_->set_slabs(slabs_of(split_, first_cell_x_, cell_width_));
    std::vector<std::uint8_t> mine(all.size());
    for (std::size_t i = 0; i < all.size(); ++i)
      mine[i] = decomposition_->slabs().rank_of(rank_x[i]) == decomposition_->rank();
    all.compact(mine);
    std::erase_if(bodies, [&](const ClumpBody& b) {
      return decomposition_->slabs().rank_of(b.position.x()) != decomposition_->rank();
    });
  }
  particles_ = std::move(all);
  // the views' masses (a checkpoint written before the view held them has 0 there; the rest of
  // each view is as it was saved)
  for (std::size_t i = 0; i < particles_.size(); ++i)
    particles_.view[i].contact_mass = particles_.mass_in_contacts(i);
  bodies_ = std::move(bodies);
  history_ = s.history;
  // the totals live on rank 0 (the sums over ranks at the end add the others' increments)
  const bool first = rank() == 0;
  if (first && s.balance.size() == MassBalance::fields)
    balance_ = MassBalance::from(s.balance.data());
  constexpr std::size_t per_sample = 1 + BalanceSample::fields;
  for (std::size_t k = 0; k + per_sample <= s.balance_samples.size(); k += per_sample) {
    double t;
    std::memcpy(&t, &s.balance_samples[k], sizeof(double));
    balance_samples_.push_back(first ? BalanceSample::from(t, &s.balance_samples[k + 1])
                                     : BalanceSample{t, 0, 0, {}});
  }
  if (first && record_ && !s.record.empty()) {  // every deck's, top to bottom
    const std::byte* next = s.record.data();
    for (int k = 0; k < decks(); ++k) next = record_of_deck(k).merge_from(next, 1);
  }
  if (s.counters.size() == 3) {
    rebuilds_ = s.counters[0];
    repartitions_ = s.counters[1];
    if (first) particle_steps_ = restored_particle_steps_ = s.counters[2];
  }
  // the list from the restored positions, without wrapping them or moving the reference positions
  // of the skin test: the run goes on exactly as it would have
  search_.sort(particles_);
  if (decomposition_) decomposition_->gather_ghosts(particles_);
  if (clumps_) attach_members();
  build_list();
}

CheckpointState Simulation::checkpoint() const {
  CheckpointState s;
  s.step = step_;
  s.time_step = dt_;
  s.next_id = next_id_;
  if (feeder_) {
    s.feeder_attempts = feeder_->attempts();
    for (std::size_t c = 0; c < feeder_->classes(); ++c)
      s.feeder_inserted.push_back(feeder_->inserted(static_cast<int>(c)));
  }
  // particles and springs of every rank, on rank 0
  std::vector<std::byte> particles, springs, bodies;
  for (std::size_t i = particles_.first_owned; i < particles_.size(); ++i)
    particles_.pack(i, particles);
  for (const ClumpBody& b : bodies_)
    if (!b.members.empty()) pack_body(b, bodies);
  ContactHistory local;
  if (keeps_history()) export_history(particles_, list_, local, spring_holders());
  for (std::size_t k = 0; k < local.size(); ++k) local.pack_row(k, springs);
  const std::uint64_t owned_here = owned();
  if (decomposition_) {
    const Communicator& comm = comm_;
    particles = comm.gather(particles);
    springs = comm.gather(springs);
    bodies = comm.gather(bodies);
    s.particle_count = static_cast<std::uint64_t>(comm.sum(static_cast<std::int64_t>(owned_here)));
  } else {
    s.particle_count = owned_here;
  }
  s.particles = std::move(particles);
  s.bodies = std::move(bodies);
  for (const std::byte* in = springs.data(); in < springs.data() + springs.size();)
    in = s.history.unpack_row(in);
  s.history.sort();
  const auto balance = global_balance().values();
  s.balance.assign(balance.begin(), balance.end());
  // per sample: the bits of t, then its counts
  for (const BalanceSample& x : global_balance_samples()) {
    std::int64_t t;
    std::memcpy(&t, &x.t, sizeof(double));
    s.balance_samples.push_back(t);
    x.append_counts(s.balance_samples);
  }
  for (const ScreeningRecord& record : global_records()) {
    const std::vector<std::byte> bytes = record.to_bytes();
    s.record.insert(s.record.end(), bytes.begin(), bytes.end());
  }
  s.counters = {rebuilds_, repartitions_, global_particle_steps()};
  return s;
}

}  // namespace screendem
