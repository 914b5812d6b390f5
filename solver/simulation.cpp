#include "solver/simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "solver/contact/pair_contact.hpp"
#include "solver/contact/wall_contact.hpp"
#include "solver/integrator.hpp"
#include "solver/scene/counter_random.hpp"

namespace screendem {

Simulation::Simulation(const Scene& scene, const CheckpointState* restart, Communicator comm)
    : scene_(scene),
      comm_(comm),
      search_(CellBox{{scene.domain_lower.x(), scene.domain_lower.y(), scene.domain_lower.z()},
                      {scene.domain_upper.x(), scene.domain_upper.y(), scene.domain_upper.z()},
                      scene.periodic},
              1.0, 0.0),
      walls_(scene.walls) {
  const TimeStepReport plan = plan_time_step(scene);
  require_stable(plan);
  dt_ = plan.time_step;

  variant_ = choose_variant(scene);
  // the history the laws keep per pair: springs where one has friction, bridges where they form
  list_.kept = {variant_.friction, scene.cohesion.bridges()};
  particle_damping_ = damping_per_sqrt_mass(scene.particle_law);
  if (scene.pair_laws.several())
    for (const ContactLaw& law : scene.pair_laws.laws)
      law_damping_.push_back(damping_per_sqrt_mass(law));
  cohesion_ = CohesionConstants(scene.cohesion);

  gravity_ = scene.screen ? scene.screen->deck_gravity(scene.gravity) : scene.gravity;
  double max_radius = 0.0;
  for (const SphereKind& kind : sphere_kinds(scene)) max_radius = std::max(max_radius, kind.radius);
  if (max_radius == 0.0) max_radius = 1.0;  // no spheres at all
  const double skin = neighbour_skin(scene);
  if (scene.screen) set_up_screen(skin, max_radius);
  const CellBox box = search_.box();
  // pairs interact up to their radii plus the cohesion's reach beyond contact (0 without)
  const double reach = scene.cohesion.reach(), cutoff = 2.0 * max_radius + (reach + skin);
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a] && box.length(a) < 2.0 * cutoff)
      throw std::invalid_argument(fmt::format(
          "domain: the periodic length along {} is {:g} m, shorter than two interaction ranges "
          "(2 x (largest diameter + cohesion reach + skin) = {:g} m)",
          "xyz"[a], box.length(a), 2.0 * cutoff));
  search_ = NeighbourSearch(box, skin, max_radius, reach);
  set_up_surface_laws();
  clumps_ = scene_has_clumps(scene);
  // the columns this scene uses (ParticleStore::Columns)
  particles_.set_columns({.screen_times = scene.screen.has_value(),
                          .clumps = clumps_,
                          .materials = scene.materials.size() > 1,
                          .decks = decks() > 1});
  edges_per_particle_ = !variant_.canonical || clumps_;
  clump_reach_ = clump_reach(scene);
  if (comm_.size() > 1) {
    set_up_decomposition(cutoff);
    variant_.several_ranks = true;
  }
  particles_.set_walls(walls_.size());  // the screen's side walls among them
  if (restart) {
    restore(*restart);
    return;
  }
  create_particles(scene);
  rebuild_neighbours();
  // forces at t = 0, so that the first half step has them (this also advances the springs by one
  // v_t dt, so a restart must restore the forces instead of calling it again)
  try {
    advance(0);
  } catch (const NumericalFailure& failure) {
    const auto [entry, said] = entry_of_particle(scene, failure.particle_id);
    // only the rank that owns the particle can say what it overlaps; it tells the others
    std::string overlap = deepest_overlap(scene, failure.particle_id).value_or("");
    if (decomposition_) {
      const std::vector<std::byte> mine(
          reinterpret_cast<const std::byte*>(overlap.data()),
          reinterpret_cast<const std::byte*>(overlap.data()) + overlap.size());
      const std::vector<std::byte> all = comm_.all_gather(mine);
      overlap.assign(reinterpret_cast<const char*>(all.data()), all.size());
    }
    throw InitialOverlap(
        fmt::format("at the start, before the first step: particle {} ({}) overlaps {}; allowed: "
                    "less than half the smaller radius (place the particles apart from each "
                    "other, the walls and the deck)",
                    failure.particle_id, said, overlap),
        entry);
  }
}

void Simulation::set_up_surface_laws() {
  const int materials = static_cast<int>(scene_.materials.size());
  // each surface's dashpot per material, from its law (WallConstants)
  auto constants = [&](const ContactLaw& law) {
    return WallConstants{law, dt_, damping_per_sqrt_mass(law)};
  };
  // per surface, one per material: [[walls]] first, then the deck's own walls (set_up_screen)
  wall_constants_.clear();
  for (std::size_t w = 0; w < walls_.size(); ++w)
    for (int m = 0; m < materials; ++m)
      wall_constants_.push_back(
          constants(w < scene_.walls.size() ? scene_.law_of_wall(w, m) : scene_.law_of_deck(0, m)));
  deck_constants_.clear();
  for (std::size_t k = 0; k < scene_.decks(); ++k)
    for (int m = 0; m < materials; ++m)
      deck_constants_.push_back(constants(scene_.law_of_deck(k, m)));
}

void Simulation::set_up_screen(double skin, double max_radius) {
  const ScreenSpec& s = *scene_.screen;
  deck_motion_ = s.motion;
  deck_rocking_ = s.rocking;
  deck_path_ = s.path();
  auto deck_wall = [&](Eigen::Vector3d point, Eigen::Vector3d normal) {
    PlaneWall w;
    w.point = point;
    w.normal = normal;
    w.motion = deck_motion_;
    w.rocking = deck_rocking_;
    walls_.push_back(w);
  };
  deck_wall({-s.feed_length, 0, 0}, {1, 0, 0});  // the back wall of the feed end
  if (!s.periodic_width) {
    deck_wall({0, 0, 0}, {0, 1, 0});
    deck_wall({0, s.width, 0}, {0, -1, 0});
  }
  // spring slots for the deck that needs most (a particle touches one deck at a time)
  std::uint32_t slots = 0;
  if (variant_.friction) {
    slots = DeckConstants::slots_for(s, max_radius);
    for (const ScreenSpec& lower : scene_.lower_decks)
      slots = std::max(slots, DeckConstants::slots_for(lower, max_radius));
  }
  deck_ = DeckConstants::of(s, slots);
  particles_.set_deck_slots(deck_.slots);
  sink_depth_ = s.largest_depth() + max_radius;
  ScreenLayout layout;
  if (scene_.feed)
    for (const auto& c : scene_.feed->classes) layout.diameters.push_back(c.diameter);
  layout.length = s.length;
  layout.bins = scene_.analysis.bins > 0
                    ? scene_.analysis.bins
                    : std::max(1, static_cast<int>(std::lround(s.length / s.pitch_x())));
  layout.block_duration = scene_.analysis.block_duration;
  record_.emplace(layout);
  set_up_lower_decks(max_radius, layout);
  set_up_deck_columns();
  // the farthest the rocking moves a point of any deck (below the top one by its sinks too)
  double below = sink_depth_, x_end = 0.0;
  for (int k = 0; k < decks(); ++k) {
    below = std::max(below, sink_depth_of_deck(k) - path_of_deck(k).lowest_z());
    x_end = std::max(x_end, path_of_deck(k).x_end());
  }
  rocking_reach_ = deck_rocking_.reach(s.farthest_from_pivot(2.0 * below, x_end));
  if (scene_.feed)
    feeder_.emplace(*scene_.feed, s, scene_.materials[scene_.feed->material].density, scene_.seed,
                    skin, scene_.shapes);
}

void Simulation::sample_screen() {
  const auto& p = particles_;
  const double t = time();
  std::int64_t on_deck_mass = 0;
  for (std::size_t i = p.first_owned; i < p.size(); ++i) on_deck_mass += mass_units(p.mass[i]);
  balance_samples_.push_back({t, on_deck_count(), on_deck_mass, balance_});
  const std::size_t f = p.first_owned;
  // a banana deck, several decks or a rocking one: where along the panels, how fast along them
  if (decks_framed()) return sample_decks(t);
  record_->sample(t, p.x.data() + f, p.vx.data() + f, p.mass.data() + f, p.size_class.data() + f,
                  owned(), deck_motion_.displacement(t).x());
}

ParticleStore Simulation::gather_particles() const {
  ParticleStore all;
  all.set_layout_of(particles_);
  if (!decomposition_) {
    all = particles_;
    return all;
  }
  std::vector<std::byte> bytes;
  for (std::size_t i = particles_.first_owned; i < particles_.size(); ++i)
    particles_.pack(i, bytes);
  const std::vector<std::byte> gathered = comm_.gather(bytes);
  for (const std::byte* in = gathered.data(); in < gathered.data() + gathered.size();)
    in = all.unpack(in);
  return all;
}

MassBalance Simulation::global_balance() const {
  if (!decomposition_) return balance_;
  const auto mine = balance_.values();
  std::vector<std::int64_t> v(mine.begin(), mine.end());
  comm_.sum(v);
  return MassBalance::from(v.data());
}

std::vector<BalanceSample> Simulation::global_balance_samples() const {
  if (!decomposition_) return balance_samples_;
  // every rank sampled at the same steps: add them up field by field
  std::vector<std::int64_t> v;
  for (const auto& s : balance_samples_) s.append_counts(v);
  comm_.sum(v);
  std::vector<BalanceSample> all(balance_samples_.size());
  for (std::size_t k = 0; k < all.size(); ++k)
    all[k] = BalanceSample::from(balance_samples_[k].t, &v[BalanceSample::fields * k]);
  return all;
}

std::vector<ScreeningRecord> Simulation::global_records() const {
  std::vector<ScreeningRecord> all;
  if (!record_) return all;
  for (std::size_t k = 0; k <= lower_decks_.size(); ++k) {
    const ScreeningRecord& mine = record_of_deck(static_cast<int>(k));
    if (!decomposition_) {
      all.push_back(mine);
      // (several decks: a step's passes come before its removals; in (t, id) order as the
      // merge of several ranks has them)
      if (!lower_decks_.empty()) all.back().sort_events();
      continue;
    }
    const std::vector<std::byte> bytes = comm_.gather(mine.to_bytes());
    all.emplace_back(mine.layout());
    if (comm_.rank() == 0) all.back().merge_from(bytes, comm_.size());
  }
  return all;
}

bool Simulation::broadcast_flag(bool flag) const {
  if (!decomposition_) return flag;
  std::vector<std::byte> bytes{flag ? std::byte{1} : std::byte{0}};
  comm_.broadcast(bytes);
  return bytes[0] != std::byte{0};
}

bool Simulation::any_rank(bool flag) const {
  return decomposition_ ? comm_.any(flag ? 1u : 0u) != 0 : flag;
}

std::int64_t Simulation::global_particle_steps() const {
  return decomposition_ ? comm_.sum(particle_steps_) : particle_steps_;
}

std::int64_t Simulation::global_particle_steps_since_start() const {
  const std::int64_t own = particle_steps_ - restored_particle_steps_;
  return decomposition_ ? comm_.sum(own) : own;
}

std::array<double, 3> Simulation::loop_seconds_per_rank() const {
  // the work of the loop, without the time spent in the exchanges (where a rank waits for the
  // slower one)
  const double loop =
      times_.neighbour + times_.contacts + times_.integration + times_.screen - times_.halo;
  if (!decomposition_) return {loop, loop, loop};
  const Communicator& comm = comm_;
  std::vector<std::int64_t> micro{static_cast<std::int64_t>(loop * 1e6)};
  comm.sum(micro);
  return {comm.min(loop), static_cast<double>(micro[0]) * 1e-6 / comm.size(), comm.max(loop)};
}

}  // namespace screendem
