#include "simulation.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>

#include "contact/pair_contact.hpp"
#include "contact/wall_contact.hpp"
#include "integrator.hpp"
#include "scene/counter_random.hpp"

namespace screendem {
namespace {

double sphere_mass(double radius, double density) {
  return density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

template <bool Friction, bool Rolling, bool MovingWalls, bool Canonical, bool Screen>
struct Variant {
  static constexpr bool friction = Friction, rolling = Rolling, moving_walls = MovingWalls,
                        canonical = Canonical, screen = Screen;
};

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

// (radius, mass) of every kind of sphere the scene can hold: explicit, lattices and feed classes.
std::vector<std::pair<double, double>> sphere_kinds(const Scene& scene) {
  std::vector<std::pair<double, double>> kinds;
  for (const auto& s : scene.particles) {
    const double density = scene.materials[s.material].density;
    if (s.shape < 0) {
      kinds.emplace_back(s.radius, sphere_mass(s.radius, density));
      continue;
    }
    // a clump's members: their own radius, the whole clump's mass
    const ClumpTemplate t = scaled_to(scene.shapes[s.shape], 2.0 * s.radius);
    const double mass = density * mass_properties(t.members).volume;
    for (const auto& m : t.members) kinds.emplace_back(m.radius, mass);
  }
  for (const auto& l : scene.lattices)
    kinds.emplace_back(l.radius, sphere_mass(l.radius, scene.materials[l.material].density));
  if (scene.feed)
    for (const auto& c : scene.feed->classes) {
      const double density = scene.materials[scene.feed->material].density;
      if (c.shape < 0) {
        kinds.emplace_back(0.5 * c.diameter, sphere_mass(0.5 * c.diameter, density));
        continue;
      }
      const ClumpTemplate t = scaled_to(scene.shapes[c.shape], c.diameter);
      const double mass = density * mass_properties(t.members).volume;
      for (const auto& m : t.members) kinds.emplace_back(m.radius, mass);
    }
  std::sort(kinds.begin(), kinds.end());
  kinds.erase(std::unique(kinds.begin(), kinds.end()), kinds.end());
  return kinds;
}

// The largest distance of a member's centre from its clump's centre of mass over the clumps the
// scene can hold (0 without clumps): how far outside its owner's slab a member can lie.
double clump_reach(const Scene& scene) {
  double reach = 0.0;
  auto add = [&](int shape, double diameter) {
    if (shape < 0) return;
    for (const auto& m : scaled_to(scene.shapes[shape], diameter).members)
      reach = std::max(reach, m.centre.norm());
  };
  for (const auto& s : scene.particles) add(s.shape, 2.0 * s.radius);
  if (scene.feed)
    for (const auto& c : scene.feed->classes) add(c.shape, c.diameter);
  return reach;
}

bool scene_has_clumps(const Scene& scene) {
  bool clumps = false;
  for (const auto& s : scene.particles) clumps |= s.shape >= 0;
  if (scene.feed)
    for (const auto& c : scene.feed->classes) clumps |= c.shape >= 0;
  return clumps;
}

// The x that decides each particle's rank: its own, or its clump's centre of mass; throws
// std::invalid_argument when the checkpoint's particles and clumps do not agree.
std::vector<double> owner_positions(const ParticleStore& p, const std::vector<ClumpBody>& bodies,
                                    GlobalId next_id) {
  std::vector<double> body_x(next_id, not_a_number);
  for (const ClumpBody& b : bodies)
    for (GlobalId id : b.members) {
      if (id >= next_id)
        throw std::invalid_argument("a clump in the checkpoint has an unknown member");
      body_x[id] = b.position.x();
    }
  std::vector<double> owner_x(p.x.begin(), p.x.end());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.id[i] >= next_id)
      throw std::invalid_argument(fmt::format(
          "the checkpoint's particle id {} is beyond its next id {}", p.id[i], next_id));
    if ((p.body[i] != 0) != !std::isnan(body_x[p.id[i]]))
      throw std::invalid_argument(
          fmt::format("the checkpoint's particle {} and its clumps do not agree", p.id[i]));
    if (p.body[i] != 0) owner_x[i] = body_x[p.id[i]];
  }
  return owner_x;
}

}  // namespace

TimeStepReport plan_time_step(const Scene& scene) {
  TimeStepReport report;
  // the masses and radii that can meet
  const auto kinds = sphere_kinds(scene);
  const std::size_t count = particle_count(scene) + (scene.feed ? 2 : 0);

  auto add = [&](std::string pair, const ContactLaw& law, double reduced_mass) {
    report.durations.push_back({std::move(pair), reduced_mass, contact_duration(law, reduced_mass),
                                stability_limit(law, reduced_mass)});
  };
  if (count >= 2)
    for (std::size_t a = 0; a < kinds.size(); ++a)
      for (std::size_t b = a; b < kinds.size(); ++b) {
        const double ma = kinds[a].second, mb = kinds[b].second;
        add(fmt::format("particle-particle r={:g}+{:g} m", kinds[a].first, kinds[b].first),
            scene.particle_law, ma * mb / (ma + mb));
      }
  if (!scene.walls.empty() || scene.screen)
    for (const auto& [radius, mass] : kinds)
      add(fmt::format("particle-wall r={:g} m", radius), scene.wall_law, mass);

  report.shortest_contact_duration = std::numeric_limits<double>::infinity();
  report.stability_limit = std::numeric_limits<double>::infinity();
  for (const auto& d : report.durations) {
    report.shortest_contact_duration =
        std::min(report.shortest_contact_duration, d.contact_duration);
    report.stability_limit = std::min(report.stability_limit, d.stability_limit);
  }
  report.automatic = !scene.time_step.has_value();
  if (scene.time_step) {
    report.time_step = *scene.time_step;
  } else if (std::isfinite(report.shortest_contact_duration)) {
    report.time_step = report.shortest_contact_duration * scene.time_step_fraction;
    if (report.time_step > TimeStepReport::stable_share * report.stability_limit) {
      report.time_step = TimeStepReport::stable_share * report.stability_limit;
      report.capped = true;
    }
  } else if (!report.durations.empty()) {
    // masses, radii or stiffnesses so extreme that T_c is not a finite number
    const auto& d = report.durations.front();
    throw std::invalid_argument(fmt::format(
        "simulation.time_step = \"auto\": the contact duration of {} (m* = {:g} kg, k_n = {:g} "
        "N/m) is not a finite number; allowed: densities, radii and stiffnesses whose contacts "
        "last a finite time",
        d.pair, d.reduced_mass, scene.particle_law.normal_stiffness));
  } else {
    throw std::invalid_argument(
        "simulation.time_step = \"auto\" needs a contact in the scene; give a time step in "
        "seconds");
  }
  return report;
}

KernelVariant choose_variant(const Scene& scene) {
  KernelVariant v;
  v.friction = scene.particle_law.friction > 0.0 || scene.wall_law.friction > 0.0;
  v.rolling = scene.particle_law.rolling_friction > 0.0 || scene.wall_law.rolling_friction > 0.0;
  v.moving_walls = std::any_of(scene.walls.begin(), scene.walls.end(),
                               [](const PlaneWall& w) { return w.vibrates(); });
  v.canonical = scene.canonical_order;
  v.screen = scene.screen.has_value();
  v.moving_walls |= v.screen && scene.screen->amplitude > 0.0 && scene.screen->frequency > 0.0;
  return v;
}

std::size_t particle_count(const Scene& scene) {
  std::size_t n = scene.particles.size();
  for (const auto& l : scene.lattices)
    n += static_cast<std::size_t>(l.counts[0]) * l.counts[1] * l.counts[2];
  return n;
}

double neighbour_skin(const Scene& scene) {
  if (scene.skin) return *scene.skin;
  double min_radius = std::numeric_limits<double>::infinity();
  for (const auto& kind : sphere_kinds(scene)) min_radius = std::min(min_radius, kind.first);
  return 0.5 * (std::isfinite(min_radius) ? min_radius : 1.0);
}

void require_stable(const TimeStepReport& plan) {
  if (plan.time_step > plan.stability_limit)
    throw std::invalid_argument(fmt::format(
        "simulation.time_step = {:g} s is above the stability limit {:g} s of velocity Verlet for "
        "the stiffest contact; use at most {:g} s, or \"auto\"",
        plan.time_step, plan.stability_limit, plan.stability_limit));
}

Simulation::Simulation(const Scene& scene, const CheckpointState* restart)
    : scene_(scene),
      search_(CellBox{{scene.domain_lower.x(), scene.domain_lower.y(), scene.domain_lower.z()},
                      {scene.domain_upper.x(), scene.domain_upper.y(), scene.domain_upper.z()},
                      scene.periodic},
              1.0, 0.0),
      walls_(scene.walls) {
  const TimeStepReport plan = plan_time_step(scene);
  require_stable(plan);
  dt_ = plan.time_step;

  variant_ = choose_variant(scene);
  particle_damping_ = damping_per_sqrt_mass(scene.particle_law);
  wall_damping_per_sqrt_mass_ = damping_per_sqrt_mass(scene.wall_law);

  gravity_ = scene.screen ? scene.screen->deck_gravity(scene.gravity) : scene.gravity;
  double max_radius = 0.0;
  for (const auto& [radius, mass] : sphere_kinds(scene)) max_radius = std::max(max_radius, radius);
  if (max_radius == 0.0) max_radius = 1.0;  // no spheres at all
  const double skin = neighbour_skin(scene);
  if (scene.screen) set_up_screen(skin, max_radius);
  const CellBox box = search_.box();
  for (int a = 0; a < 3; ++a)
    if (box.periodic[a] && box.length(a) < 2.0 * (2.0 * max_radius + skin))
      throw std::invalid_argument(fmt::format(
          "domain: the periodic length along {} is {:g} m, shorter than two interaction ranges "
          "(2 x (largest diameter + skin) = {:g} m)",
          "xyz"[a], box.length(a), 2.0 * (2.0 * max_radius + skin)));
  search_ = NeighbourSearch(box, skin, max_radius);
  clumps_ = scene_has_clumps(scene);
  clump_reach_ = clump_reach(scene);
  if (Communicator::world_size() > 1) {
    set_up_decomposition(2.0 * max_radius + skin);
    variant_.several_ranks = true;
  }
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
      const std::vector<std::byte> all = decomposition_->communicator().all_gather(mine);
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

std::optional<std::string> Simulation::deepest_overlap(const Scene& scene, GlobalId id) const {
  const auto& p = particles_;
  std::size_t i = p.first_owned;  // not a ghost copy of it, which has no list row
  while (i < p.size() && p.id[i] != id) ++i;
  if (i == p.size()) return std::nullopt;
  const CellBox& box = search_.box();
  const PeriodicBox periodic{{box.length(0), box.length(1), box.length(2)}, search_.inv_length()};
  double deepest = -std::numeric_limits<double>::infinity(), smaller = p.radius[i];
  std::string what = "the deck";
  for (std::uint32_t e = list_.offset[i]; e < list_.offset[i + 1]; ++e) {  // a full list
    const std::uint32_t j = list_.partner[e];
    double dx = p.x[i] - p.x[j], dy = p.y[i] - p.y[j], dz = p.z[i] - p.z[j];
    minimum_image(dx, dy, dz, periodic);
    const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy + dz * dz);
    if (overlap > deepest) {
      deepest = overlap;
      smaller = std::min(p.radius[i], p.radius[j]);
      what = fmt::format("particle {} ({})", p.id[j], entry_of_particle(scene, p.id[j]).second);
    }
  }
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    const Eigen::Vector3d to = Eigen::Vector3d(p.x[i], p.y[i], p.z[i]) - walls_[w].point;
    const double overlap = p.radius[i] - to.dot(walls_[w].normal);
    if (overlap > deepest) {
      deepest = overlap;
      smaller = p.radius[i];
      what = fmt::format("[[walls]] entry {}{}", w,
                         overlap > p.radius[i] ? " (its centre is behind it)" : "");
    }
  }
  if (what == "the deck" || !(deepest > 0.5 * smaller)) return "the deck's wires or feed plate";
  return fmt::format("{} by {:.3g} m, {:.0f} % of the smaller radius", what, deepest,
                     100.0 * deepest / smaller);
}

std::pair<std::string, std::string> entry_of_particle(const Scene& scene, GlobalId id) {
  GlobalId first = 0;
  for (std::size_t k = 0; k < scene.particles.size(); ++k) {
    const auto& s = scene.particles[k];
    const GlobalId count =
        s.shape < 0 ? 1 : static_cast<GlobalId>(scene.shapes[s.shape].members.size());
    if (id < first + count)
      return {fmt::format("particles.{}", k),
              fmt::format("[[particles]] entry {}{}", k, s.shape < 0 ? "" : " (a clump member)")};
    first += count;
  }
  for (std::size_t k = 0; k < scene.lattices.size(); ++k) {
    const auto& l = scene.lattices[k];
    const auto count = static_cast<GlobalId>(l.counts[0]) * l.counts[1] * l.counts[2];
    if (id < first + count) {
      const GlobalId n = id - first;
      return {fmt::format("lattices.{}", k),
              fmt::format("sphere ({}, {}, {}) of [[lattices]] entry {}", n % l.counts[0],
                          n / l.counts[0] % l.counts[1], n / (l.counts[0] * l.counts[1]), k)};
    }
    first += count;
  }
  return {"", "fed"};
}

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
  all.walls = particles_.walls = walls_.size();
  all.deck_slots = particles_.deck_slots;
  if (s.particles.size() != s.particle_count * all.packed_size())
    throw std::invalid_argument(fmt::format(
        "the checkpoint holds {} bytes for {} particles, this scene stores {} per particle",
        s.particles.size(), s.particle_count, all.packed_size()));
  const std::byte* in = s.particles.data();
  for (std::uint64_t k = 0; k < s.particle_count; ++k) in = all.unpack(in);
  std::vector<ClumpBody> bodies = unpack_bodies(s.bodies);
  const std::vector<double> owner_x = owner_positions(all, bodies, next_id_);
  if (decomposition_) {
    std::vector<std::int64_t> cost(static_cast<std::size_t>(split_.back()), 1);
    for (std::size_t i = 0; i < all.size(); ++i)
      cost[std::min(cost.size() - 1, static_cast<std::size_t>(std::max(
                                         0.0, (all.x[i] - first_cell_x_) / cell_width_)))] += 16;
    split_ = scene_.parallel.metis
                 ? metis_partition(cost, halo_traffic(cost), decomposition_->ranks(), min_cells_)
                 : prefix_partition(cost, decomposition_->ranks(), min_cells_);
    decomposition_->set_slabs(slabs_of(split_, first_cell_x_, cell_width_));
    std::vector<std::uint8_t> mine(all.size());
    for (std::size_t i = 0; i < all.size(); ++i)
      mine[i] = decomposition_->slabs().owner_of(owner_x[i]) == decomposition_->rank();
    all.compact(mine);
    std::erase_if(bodies, [&](const ClumpBody& b) {
      return decomposition_->slabs().owner_of(b.position.x()) != decomposition_->rank();
    });
  }
  particles_ = std::move(all);
  bodies_ = std::move(bodies);
  history_ = s.history;
  // the totals live on rank 0 (the sums over ranks at the end add the others' increments)
  const bool first = rank() == 0;
  if (first && s.balance.size() == 8)
    balance_ = {s.balance[0], s.balance[1], s.balance[2], s.balance[3],
                s.balance[4], s.balance[5], s.balance[6], s.balance[7]};
  for (std::size_t k = 0; k + 11 <= s.balance_samples.size(); k += 11) {
    BalanceSample b{};
    std::memcpy(&b.t, &s.balance_samples[k], sizeof(double));
    if (first) {
      const std::int64_t* x = &s.balance_samples[k + 1];
      b.on_deck = x[0], b.on_deck_mass = x[1];
      b.balance = {x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]};
    }
    balance_samples_.push_back(b);
  }
  if (first && record_ && !s.record.empty()) record_->merge_from(s.record, 1);
  if (s.counters.size() == 3) {
    rebuilds_ = s.counters[0];
    repartitions_ = s.counters[1];
    if (first) particle_steps_ = s.counters[2];
  }
  // the list from the restored positions, without wrapping them or moving the reference positions
  // of the skin test: the run goes on exactly as it would have
  search_.sort(particles_);
  if (decomposition_) decomposition_->gather_ghosts(particles_);
  if (clumps_) attach_members();
  search_.build(particles_, list_, particle_damping_);
  if (variant_.friction) import_history(particles_, history_, list_);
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
  if (variant_.friction) export_history(particles_, list_, local, spring_holders());
  for (std::size_t k = 0; k < local.size(); ++k) {
    append_bytes(springs, local.owner[k]);
    append_bytes(springs, local.partner[k]);
    append_bytes(springs, local.shear_x[k]);
    append_bytes(springs, local.shear_y[k]);
    append_bytes(springs, local.shear_z[k]);
  }
  const std::uint64_t owned_here = owned();
  if (decomposition_) {
    const auto& comm = decomposition_->communicator();
    particles = comm.gather(particles);
    springs = comm.gather(springs);
    bodies = comm.gather(bodies);
    s.particle_count = static_cast<std::uint64_t>(comm.sum(static_cast<std::int64_t>(owned_here)));
  } else {
    s.particle_count = owned_here;
  }
  s.particles = std::move(particles);
  s.bodies = std::move(bodies);
  for (const std::byte* in = springs.data(); in < springs.data() + springs.size();) {
    s.history.owner.push_back(read_bytes<GlobalId>(in));
    s.history.partner.push_back(read_bytes<GlobalId>(in));
    s.history.shear_x.push_back(read_bytes<double>(in));
    s.history.shear_y.push_back(read_bytes<double>(in));
    s.history.shear_z.push_back(read_bytes<double>(in));
  }
  s.history.sort();
  const MassBalance b = global_balance();
  s.balance = {b.fed,      b.underflow,      b.overflow,      b.escaped,
               b.fed_mass, b.underflow_mass, b.overflow_mass, b.escaped_mass};
  for (const BalanceSample& x : global_balance_samples()) {
    std::int64_t t;
    std::memcpy(&t, &x.t, sizeof(double));
    for (std::int64_t v :
         {t, x.on_deck, x.on_deck_mass, x.balance.fed, x.balance.underflow, x.balance.overflow,
          x.balance.escaped, x.balance.fed_mass, x.balance.underflow_mass, x.balance.overflow_mass,
          x.balance.escaped_mass})
      s.balance_samples.push_back(v);
  }
  if (const auto record = global_record()) s.record = record->to_bytes();
  s.counters = {rebuilds_, repartitions_, global_particle_steps()};
  return s;
}

void Simulation::set_up_screen(double skin, double max_radius) {
  const ScreenSpec& s = *scene_.screen;
  auto deck_wall = [&](Eigen::Vector3d point, Eigen::Vector3d normal) {
    PlaneWall w;
    w.point = point;
    w.normal = normal;
    w.amplitude = s.amplitude;
    w.frequency = s.frequency;
    w.direction = s.stroke_direction();
    walls_.push_back(w);
  };
  deck_wall({-s.feed_length, 0, 0}, {1, 0, 0});  // the back wall of the feed end
  if (!s.periodic_width) {
    deck_wall({0, 0, 0}, {0, 1, 0});
    deck_wall({0, s.width, 0}, {0, -1, 0});
  }
  deck_ = DeckConstants::of(s, variant_.friction ? DeckConstants::slots_for(s, max_radius) : 0);
  particles_.deck_slots = deck_.slots;
  sink_depth_ = s.wire_diameter + max_radius;
  ScreenLayout layout;
  if (scene_.feed)
    for (const auto& c : scene_.feed->classes) layout.diameters.push_back(c.diameter);
  layout.length = s.length;
  layout.bins = scene_.analysis.bins > 0
                    ? scene_.analysis.bins
                    : std::max(1, static_cast<int>(std::lround(s.length / s.pitch())));
  layout.block_duration = scene_.analysis.block_duration;
  record_.emplace(layout);
  if (scene_.feed)
    feeder_.emplace(*scene_.feed, s, scene_.materials[scene_.feed->material].density, scene_.seed,
                    skin, scene_.shapes);
}

void Simulation::set_up_decomposition(double cutoff) {
  if (scene_.periodic[0])
    throw std::invalid_argument(
        "a periodic x cannot be cut into slabs along x yet: run this scene on one rank");
  if (!scene_.canonical_order)
    throw std::invalid_argument(
        "simulation.canonical_order = false gives results that depend on the rank count: it runs "
        "on one rank only");
  // A clump belongs to the rank of its centre of mass, so its members reach up to clump_reach_
  // beyond the slab: ghosts are sent from that much further in, and a slab is wide enough (a
  // cutoff and two reaches) that only the neighbours' particles can meet ours. Cells a quarter
  // of that wide: a slab is at least four of them.
  min_cells_ = 4;
  cell_width_ = (cutoff + 2.0 * clump_reach_) / min_cells_;
  first_cell_x_ = scene_.domain_lower.x();
  const auto cells = static_cast<std::size_t>(
      std::max(1.0, std::ceil((scene_.domain_upper.x() - first_cell_x_) / cell_width_)));
  // the initial cost: the particles the scene starts with, and for a screen the deck, where the
  // feed will be (re-partitioning follows the measured cost)
  std::vector<std::int64_t> cost(cells, 0);
  auto cell_of = [&](double x) {
    return std::min(cells - 1,
                    static_cast<std::size_t>(std::max(0.0, (x - first_cell_x_) / cell_width_)));
  };
  for (const auto& s : scene_.particles) cost[cell_of(s.position.x())] += 16;
  for (const auto& l : scene_.lattices)
    for (int ix = 0; ix < l.counts[0]; ++ix)
      cost[cell_of(l.origin.x() + ix * l.spacing)] += 16 * l.counts[1] * l.counts[2];
  for (std::size_t k = 0; k < cells; ++k) {
    const double x = first_cell_x_ + (static_cast<double>(k) + 0.5) * cell_width_;
    cost[k] += scene_.screen ? (x >= -scene_.screen->feed_length && x <= scene_.screen->length) : 1;
  }
  const int ranks = Communicator::world_size();
  split_ = scene_.parallel.metis ? metis_partition(cost, halo_traffic(cost), ranks, min_cells_)
                                 : prefix_partition(cost, ranks, min_cells_);
  decomposition_.emplace(slabs_of(split_, first_cell_x_, cell_width_), cutoff + clump_reach_);
}

std::vector<std::int64_t> Simulation::cell_costs() const {
  const auto cells = static_cast<std::size_t>(split_.back());
  std::vector<std::int64_t> cost(cells, 0);
  const auto& p = particles_;
  for (std::size_t i = p.first_owned; i < p.size(); ++i) {
    const auto k = std::min(
        cells - 1, static_cast<std::size_t>(std::max(0.0, (p.x[i] - first_cell_x_) / cell_width_)));
    const std::int64_t entries =
        i + 1 < list_.offset.size() ? list_.offset[i + 1] - list_.offset[i] : 0;
    cost[k] += 4 + entries;  // a particle's own work, and its partners
  }
  decomposition_->communicator().sum(cost);
  return cost;
}

std::vector<std::int64_t> Simulation::halo_traffic(const std::vector<std::int64_t>& cost) const {
  // a face between cells c and c + 1 makes ghosts of what lies within one cutoff (min_cells_
  // cells) on either side: the cost there stands for the traffic
  const int cells = static_cast<int>(cost.size());
  std::vector<std::int64_t> traffic(cost.size(), 0);
  for (int c = 0; c < cells; ++c)
    for (int k = std::max(0, c - min_cells_ + 1); k <= std::min(cells - 1, c + min_cells_); ++k)
      traffic[c] += cost[k];
  return traffic;
}

void Simulation::rebalance() {
  if (step_ - last_rebalance_ < scene_.parallel.rebalance_interval) return;
  last_rebalance_ = step_;
  const std::vector<std::int64_t> cost = cell_costs();
  if (imbalance(cost, split_) <= scene_.parallel.imbalance_tolerance) return;
  const int ranks = decomposition_->ranks();
  CellSplit split = scene_.parallel.metis
                        ? metis_partition(cost, halo_traffic(cost), ranks, min_cells_)
                        : prefix_partition(cost, ranks, min_cells_);
  if (imbalance(cost, split) >= imbalance(cost, split_)) return;  // no better
  split_ = split;
  decomposition_->set_slabs(slabs_of(split_, first_cell_x_, cell_width_));
  ++repartitions_;
}

void Simulation::raise_failures() {
  const auto& comm = decomposition_->communicator();
  const bool mine = pending_failure_.has_value();
  if (!comm.any(mine ? 1u : 0u)) return;
  // every rank learns the smallest failing particle id; the failing ranks keep their message
  const double id = comm.min(mine ? static_cast<double>(pending_failure_->particle_id) : 1e300);
  if (mine) throw *pending_failure_;
  throw NumericalFailure(
      fmt::format("numerical failure of particle {} on another rank", static_cast<GlobalId>(id)),
      static_cast<GlobalId>(id), step_);
}

std::size_t Simulation::append_particle(const NewParticle& n) {
  auto& p = particles_;
  const std::size_t i = p.size();
  p.resize(i + 1);  // zero forces, free springs
  p.x[i] = p.ref_x[i] = n.position.x(), p.y[i] = p.ref_y[i] = n.position.y(),
  p.z[i] = p.ref_z[i] = n.position.z();
  p.vx[i] = p.pvx[i] = n.velocity.x(), p.vy[i] = p.pvy[i] = n.velocity.y(),
  p.vz[i] = p.pvz[i] = n.velocity.z();
  p.wx[i] = p.pwx[i] = n.angular_velocity.x(), p.wy[i] = p.pwy[i] = n.angular_velocity.y(),
  p.wz[i] = p.pwz[i] = n.angular_velocity.z();
  p.radius[i] = n.radius;
  p.mass[i] = n.mass;
  p.contact_mass[i] = n.contact_mass;
  p.inv_mass[i] = n.inv_mass;
  p.inv_inertia[i] = n.inv_inertia;
  p.wall_damping[i] =
      wall_damping_per_sqrt_mass_ * std::sqrt(n.contact_mass > 0.0 ? n.contact_mass : n.mass);
  p.material[i] = static_cast<std::uint16_t>(n.material);
  p.size_class[i] = static_cast<std::uint16_t>(n.size_class);
  p.entry_time[i] = n.entry_time;
  p.cross_x[i] = not_a_number;
  p.body[i] = n.body;
  p.id[i] = n.id;
  p.refresh_view(i);
  return i;
}

NewParticle Simulation::free_sphere(GlobalId id, const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                                    double radius, double mass) const {
  NewParticle n;
  n.id = id;
  n.position = x;
  n.velocity = v;
  n.radius = radius;
  n.mass = mass;
  n.inv_mass = 1.0 / mass;
  n.inv_inertia = 1.0 / (0.4 * mass * radius * radius);
  return n;
}

bool Simulation::owns(double x) const {
  return !decomposition_ || decomposition_->slabs().owner_of(x) == decomposition_->rank();
}

void Simulation::create_particles(const Scene& scene) {
  particles_.walls = walls_.size();
  // explicit particles have no size class of the feed: they get the class count
  const int no_class = scene.feed ? static_cast<int>(scene.feed->classes.size()) : 0;
  auto add_sphere = [&](const Eigen::Vector3d& x, const Eigen::Vector3d& v,
                        const Eigen::Vector3d& w, double radius, int material,
                        bool fixed_rotation) {
    const GlobalId id = next_id_++;  // ids count every particle, wherever it lives
    if (!owns(x.x())) return;
    NewParticle n =
        free_sphere(id, x, v, radius, sphere_mass(radius, scene.materials[material].density));
    n.angular_velocity = w;
    if (fixed_rotation) n.inv_inertia = 0.0;
    n.material = material;
    n.size_class = no_class;
    append_particle(n);
  };
  for (const auto& s : scene.particles) {
    if (s.shape < 0) {
      add_sphere(s.position, s.velocity, s.angular_velocity, s.radius, s.material,
                 s.fixed_rotation);
      continue;
    }
    // a clump: a body, and its members as spheres that follow it
    const double density = scene.materials[s.material].density;
    const ClumpTemplate t = scaled_to(scene.shapes[s.shape], 2.0 * s.radius);
    const MassProperties m = mass_properties(t.members);
    ClumpBody b;
    b.position = s.position;
    b.velocity = s.velocity;
    b.mass = density * m.volume;
    b.fixed_rotation = s.fixed_rotation;
    b.rotation.inertia = density * m.principal_moments;
    b.rotation.orientation =
        Eigen::Quaterniond(s.orientation[0], s.orientation[1], s.orientation[2], s.orientation[3])
            .normalized();
    b.rotation.momentum_body =
        b.rotation.inertia.cwiseProduct(b.rotation.orientation.conjugate() * s.angular_velocity);
    add_clump(std::move(b), t, s.material, no_class, not_a_number);
  }
  std::uint64_t lattice_index = 0;
  for (const auto& l : scene.lattices)
    for (int iz = 0; iz < l.counts[2]; ++iz)
      for (int iy = 0; iy < l.counts[1]; ++iy)
        for (int ix = 0; ix < l.counts[0]; ++ix, ++lattice_index) {
          auto uniform = [&](std::uint64_t stream) {
            return 2.0 * counter_uniform(scene.seed, lattice_index, stream) - 1.0;
          };
          const Eigen::Vector3d x = l.origin + l.spacing * Eigen::Vector3d(ix, iy, iz) +
                                    l.jitter * Eigen::Vector3d(uniform(0), uniform(1), uniform(2));
          const Eigen::Vector3d v =
              l.velocity + l.random_speed * Eigen::Vector3d(uniform(3), uniform(4), uniform(5));
          add_sphere(x, v, Eigen::Vector3d::Zero(), l.radius, l.material, false);
        }
}

void Simulation::rebuild_neighbours(const std::vector<std::uint8_t>* keep) {
  // the springs leave the old list by pair of ids and come back into the new one
  if (variant_.friction) export_history(particles_, list_, history_, spring_holders());
  if (decomposition_) rebalance();       // needs the old list (its costs)
  particles_.drop_ghosts();              // keep is indexed over the owned particles
  if (keep && clumps_) index_members();  // the removals below look members up, without ghosts
  if (keep) {
    // in id order, so that sums over removals do not depend on the storage order
    removed_.clear();
    std::vector<std::uint8_t> clump_counted(bodies_.size(), 0);
    for (std::size_t i = 0; i < keep->size(); ++i) {
      if ((*keep)[i]) continue;
      const std::int32_t body = particles_.body[i];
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
      if (record_) record_->removed(e);
    }
    particles_.compact(*keep);  // a removed particle's springs find no entry and are dropped
  }
  if (clumps_) wrap_bodies();
  if (decomposition_) {
    // a clump's members go where its centre of mass is
    owner_x_.resize(particles_.size());
    for (std::size_t i = 0; i < particles_.size(); ++i)
      owner_x_[i] =
          particles_.body[i] != 0 ? bodies_[particles_.body[i] - 1].position.x() : particles_.x[i];
    decomposition_->migrate(particles_, history_, owner_x_);
    if (clumps_) migrate_bodies();
  }
  search_.prepare(particles_);
  if (decomposition_) decomposition_->gather_ghosts(particles_);
  if (clumps_) attach_members();  // before the list, which leaves out the pairs inside a clump
  search_.build(particles_, list_, particle_damping_);
  if (variant_.friction) import_history(particles_, history_, list_);
  ++rebuilds_;
}

RemovalEvent Simulation::removal_of(std::uint32_t i) const {
  const auto& p = particles_;
  RemovalEvent e;
  e.t = time();
  e.id = p.id[i];
  e.size_class = p.size_class[i];
  e.mass = p.mass[i];
  e.residence = e.t - p.entry_time[i];  // NaN when it never crossed x = 0
  e.x = p.x[i];
  if (scene_.screen) {
    const Eigen::Vector3d shift = scene_.screen->displacement(e.t);
    e.x = p.x[i] - shift.x();
    if (p.z[i] - shift.z() < -sink_depth_) {
      e.kind = ExitKind::underflow;
      if (std::isfinite(p.cross_x[i])) e.x = p.cross_x[i];
    } else if (e.x > scene_.screen->length) {
      e.kind = ExitKind::overflow;
    }
  }
  return e;
}

void Simulation::feed_particles() {
  const double t = time();
  const ScreenSpec& s = *scene_.screen;
  const Eigen::Vector3d shift = s.displacement(t), u = s.velocity(t);
  auto& p = particles_;
  near_inlet_.clear();
  const double from_z = feeder_->nearby_from_z() + shift.z();
  for (std::size_t i = p.first_owned; i < p.size(); ++i)
    if (p.z[i] > from_z) near_inlet_.push_back({p.x[i], p.y[i], p.z[i], p.radius[i]});
  if (decomposition_) {
    // every rank places the same particles against all ranks' particles near the inlet, and keeps
    // those in its slab
    std::vector<std::byte> mine;
    for (const auto& q : near_inlet_) append_bytes(mine, q);
    const std::vector<std::byte> all = decomposition_->communicator().all_gather(mine);
    near_inlet_.resize(all.size() / sizeof(near_inlet_[0]));
    if (!all.empty()) std::memcpy(near_inlet_.data(), all.data(), all.size());
  }
  placed_.clear();
  feeder_->place(t, shift, u, near_inlet_, placed_);
  for (const FeedPlacement& f : placed_) {
    if (const ClumpTemplate* shape = feeder_->class_shape(f.size_class)) {
      append_clump(f, *shape, t, shift.x());
      continue;
    }
    const GlobalId id = next_id_++;
    if (!owns(f.x)) continue;
    NewParticle n = free_sphere(id, {f.x, f.y, f.z}, {f.vx, f.vy, f.vz}, f.radius, f.mass);
    n.material = scene_.feed->material;
    n.size_class = f.size_class;
    n.entry_time = f.x - shift.x() >= 0.0 ? t : not_a_number;
    append_particle(n);
    // no partners until the next rebuild: the feeder left more than a skin around it
    list_.offset.push_back(list_.offset.back());
    ++balance_.fed;
    balance_.fed_mass += mass_units(f.mass);
    record_->fed(t, f.size_class, f.mass);
  }
}

void Simulation::sample_screen() {
  const auto& p = particles_;
  const double t = time();
  std::int64_t on_deck_mass = 0;
  for (std::size_t i = p.first_owned; i < p.size(); ++i) on_deck_mass += mass_units(p.mass[i]);
  balance_samples_.push_back({t, on_deck_count(), on_deck_mass, balance_});
  const std::size_t f = p.first_owned;
  record_->sample(t, p.x.data() + f, p.vx.data() + f, p.mass.data() + f, p.size_class.data() + f,
                  owned(), scene_.screen->displacement(t).x());
}

namespace {

// One dispatch per call: each combination of the scene's physics is its own instantiation.
template <bool... Chosen>
struct VariantDispatch {
  template <class Run>
  static void run(const bool* flags, Run&& run_variant) {
    if constexpr (sizeof...(Chosen) == 5) {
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
  const bool flags[5] = {variant_.friction, variant_.rolling, variant_.moving_walls,
                         variant_.canonical, variant_.screen};
  VariantDispatch<>::run(flags, [&](auto v) { advance_variant<decltype(v)>(steps); });
}

template <class V>
void Simulation::finish_block(std::uint32_t first, std::uint32_t last,
                              const std::vector<WallState>& wall_state, const DeckState& deck,
                              const WallConstants& wall, ContactSum* sums) {
  auto& p = particles_;
  const std::uint32_t n = last - first;
  // each wall: the overlaps of the whole block in one loop that vectorises, then the few that
  // touch one by one (per particle in wall order, then the deck)
  double* __restrict overlap = wall_overlap_.data();
  const double* __restrict x = p.x.data() + first;
  const double* __restrict y = p.y.data() + first;
  const double* __restrict z = p.z.data() + first;
  const double* __restrict radius = p.radius.data() + first;
  for (std::size_t w = 0; w < wall_state.size(); ++w) {
    const WallState& s = wall_state[w];
#pragma omp simd
    for (std::uint32_t k = 0; k < n; ++k)
      overlap[k] = radius[k] - ((x[k] - s.px) * s.nx + (y[k] - s.py) * s.ny + (z[k] - s.pz) * s.nz);
    for (std::uint32_t k = 0; k < n; ++k) {
      double* shear = V::friction ? &p.wall_shear[3 * ((first + k) * p.walls + w)] : nullptr;
      if (overlap[k] > 0.0) {
        surface_contact<V::friction, V::rolling>(first + k, s.nx, s.ny, s.nz, overlap[k], s.ux,
                                                 s.uy, s.uz, shear, p, wall, sums[k]);
      } else if constexpr (V::friction) {
        shear[0] = shear[1] = shear[2] = 0.0;
      }
    }
  }
  if constexpr (V::screen)
    for (std::uint32_t k = 0; k < n; ++k)
      deck_contacts<V::friction, V::rolling>(first + k, deck_, deck, p, wall, sums[k]);
  double* __restrict fx = p.fx.data() + first, * __restrict fy = p.fy.data() + first, * __restrict fz = p.fz.data() + first, * __restrict tx = p.tx.data() + first, * __restrict ty = p.ty.data() + first, * __restrict tz = p.tz.data() + first, * __restrict ex = p.ex.data() + first, * __restrict ey = p.ey.data() + first, * __restrict ez = p.ez.data() + first;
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
void Simulation::advance_variant(std::int64_t steps) {
  auto& p = particles_;
  const double dt = dt_;
  const double gx = gravity_.x(), gy = gravity_.y(), gz = gravity_.z();
  const CellBox& box = search_.box();
  const double inf = std::numeric_limits<double>::infinity();
  double lower[3], upper[3];
  for (int a = 0; a < 3; ++a) {
    lower[a] = box.periodic[a] ? -inf : box.lower[a];
    upper[a] = box.periodic[a] ? inf : box.upper[a];
  }
  const double rebuild_distance2 = 0.25 * search_.skin() * search_.skin();
  const PairConstants pair{scene_.particle_law,
                           dt,
                           {{box.length(0), box.length(1), box.length(2)}, search_.inv_length()}};
  const WallConstants wall{scene_.wall_law, dt};
  const std::size_t wall_count = walls_.size();
  std::vector<WallState>& wall_state = wall_state_;
  wall_state.resize(wall_count);

  // steps == 0 computes the forces of the current state only (start-up); otherwise each pass is
  // one whole step and the forces of the step before are reused, never recomputed (a second
  // evaluation would advance the springs twice, and the result would depend on how the run is cut
  // into calls)
  for (std::int64_t s = steps == 0 ? 0 : 1; s <= steps; ++s) {
    if (s > 0) {
      const std::size_t first_owned = p.first_owned, n = p.size();
      auto start = std::chrono::steady_clock::now();
      kick_drift(p, dt, gx, gy, gz);
      if (!bodies_.empty()) bodies_first_half(gx, gy, gz);  // members follow their bodies
      ++step_;
      if constexpr (V::screen) {
        // the sinks move with the deck: overflow past x = L, underflow below the deck
        const Eigen::Vector3d shift = scene_.screen->displacement(time());
        upper[0] = scene_.screen->length + shift.x();
        lower[2] = -sink_depth_ + shift.z();
        track_deck_crossings(p, time(), shift.x(), shift.z());
      }
      DriftCheck check = check_drift(p, rebuild_distance2, lower, upper);
      particle_steps_ += static_cast<std::int64_t>(n - first_owned);
      if (check.not_finite)
        for (std::size_t i = first_owned; i < n; ++i)
          if (!std::isfinite(p.x[i] + p.y[i] + p.z[i])) {
            NumericalFailure failure(fmt::format("position of particle {} is not finite", p.id[i]),
                                     p.id[i], step_);
            if (!decomposition_) throw failure;
            if (!pending_failure_) pending_failure_ = failure;
          }
      times_.integration += seconds_since(start);
      start = std::chrono::steady_clock::now();
      if (decomposition_) {
        // rebuild and remove on every rank at the same steps: where one rank needs it
        const auto halo_start = std::chrono::steady_clock::now();
        const std::uint32_t any = decomposition_->communicator().any((check.moved_far ? 1u : 0u) |
                                                                     (check.outside ? 2u : 0u));
        check.moved_far = any & 1u, check.outside = any & 2u;
        times_.halo += seconds_since(halo_start);
      }
      if (check.outside || check.moved_far) stop_if_too_fast();
      if (check.outside) {
        keep_.resize(n - first_owned);
        for (std::size_t i = first_owned; i < n; ++i)
          keep_[i - first_owned] = inside_box(p.x[i], p.y[i], p.z[i], lower, upper);
        // a clump with one member out goes out whole (its event is the first member out)
        for (const ClumpBody& b : bodies_) {
          bool out = false;
          for (GlobalId id : b.members) out |= !keep_[index_of_id_[id] - first_owned];
          if (out)
            for (GlobalId id : b.members) keep_[index_of_id_[id] - first_owned] = 0;
        }
        rebuild_neighbours(&keep_);
      } else if (check.moved_far) {
        rebuild_neighbours();
      } else if (decomposition_) {
        const auto halo_start = std::chrono::steady_clock::now();
        decomposition_->refresh_ghosts(p);
        times_.halo += seconds_since(halo_start);
      }
      times_.neighbour += seconds_since(start);
    }

    auto start = std::chrono::steady_clock::now();
    const double t = time();
    for (std::size_t w = 0; w < wall_count; ++w)
      wall_state[w] = WallState::at(walls_[w], V::moving_walls ? t : 0.0);
    DeckState deck;
    if constexpr (V::screen) deck = DeckState::at(*scene_.screen, V::moving_walls ? t : 0.0);
    const auto n = static_cast<std::uint32_t>(p.size());
    constexpr std::uint32_t block = pair_block;
    if constexpr (V::canonical) {
      std::chrono::steady_clock::duration walls{};
      try {
        for (auto first = static_cast<std::uint32_t>(p.first_owned); first < n; first += block) {
          const std::uint32_t last = std::min(n, first + block);
          pair_contacts_block<V::friction, V::rolling>(first, last, p, list_, pair, pair_scratch_,
                                                       block_sums_.data());
          const auto walls_start = std::chrono::steady_clock::now();
          finish_block<V>(first, last, wall_state, deck, wall, block_sums_.data());
          walls += std::chrono::steady_clock::now() - walls_start;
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
      for (auto* a : {&p.fx, &p.fy, &p.fz, &p.tx, &p.ty, &p.tz, &p.ex, &p.ey, &p.ez})
        std::fill(a->begin(), a->end(), 0.0);
      const ForceArrays f{p.fx.data(), p.fy.data(), p.fz.data(), p.tx.data(), p.ty.data(),
                          p.tz.data(), p.ex.data(), p.ey.data(), p.ez.data()};
      bool runaway = false;
      for (std::uint32_t first = 0; first < n; first += block)
        runaway |= pair_contacts_scatter<V::friction, V::rolling>(first, std::min(n, first + block),
                                                                  p, list_, pair, pair_scratch_, f);
      const auto walls_start = std::chrono::steady_clock::now();
      for (std::uint32_t first = 0; first < n; first += block) {
        const std::uint32_t last = std::min(n, first + block);
        for (std::uint32_t i = first; i < last; ++i)
          block_sums_[i - first] = {
              p.fx[i], p.fy[i], p.fz[i], p.tx[i], p.ty[i],
              p.tz[i], p.ex[i], p.ey[i], p.ez[i], runaway && pair_overlap_runs_away(i, pair)};
        finish_block<V>(first, last, wall_state, deck, wall, block_sums_.data());
      }
      times_.wall_contacts += seconds_since(walls_start);
    }
    times_.contacts += seconds_since(start);
    if (!bodies_.empty()) bodies_collect_forces();

    if (s > 0) {
      start = std::chrono::steady_clock::now();
      kick(p, dt, gx, gy, gz);
      if (!bodies_.empty()) bodies_second_half(gx, gy, gz);
      times_.integration += seconds_since(start);
      if constexpr (V::screen) {
        start = std::chrono::steady_clock::now();
        if (feeder_ && feeder_->due(time())) feed_particles();
        if (step_ % scene_.analysis.interval == 0) sample_screen();
        times_.screen += seconds_since(start);
      }
    }
  }
}

}  // namespace screendem

namespace screendem {

ParticleStore Simulation::gather_particles() const {
  ParticleStore all;
  all.walls = particles_.walls;
  all.deck_slots = particles_.deck_slots;
  if (!decomposition_) {
    all = particles_;
    return all;
  }
  std::vector<std::byte> bytes;
  for (std::size_t i = particles_.first_owned; i < particles_.size(); ++i)
    particles_.pack(i, bytes);
  const std::vector<std::byte> gathered = decomposition_->communicator().gather(bytes);
  for (const std::byte* in = gathered.data(); in < gathered.data() + gathered.size();)
    in = all.unpack(in);
  return all;
}

MassBalance Simulation::global_balance() const {
  if (!decomposition_) return balance_;
  std::vector<std::int64_t> v{balance_.fed,           balance_.underflow,   balance_.overflow,
                              balance_.escaped,       balance_.fed_mass,    balance_.underflow_mass,
                              balance_.overflow_mass, balance_.escaped_mass};
  decomposition_->communicator().sum(v);
  return {v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]};
}

std::vector<BalanceSample> Simulation::global_balance_samples() const {
  if (!decomposition_) return balance_samples_;
  // every rank sampled at the same steps: add them up field by field
  std::vector<std::int64_t> v;
  for (const auto& s : balance_samples_)
    for (std::int64_t x :
         {s.on_deck, s.on_deck_mass, s.balance.fed, s.balance.underflow, s.balance.overflow,
          s.balance.escaped, s.balance.fed_mass, s.balance.underflow_mass, s.balance.overflow_mass,
          s.balance.escaped_mass})
      v.push_back(x);
  decomposition_->communicator().sum(v);
  std::vector<BalanceSample> all(balance_samples_.size());
  for (std::size_t k = 0; k < all.size(); ++k) {
    const std::int64_t* x = &v[10 * k];
    all[k] = {balance_samples_[k].t, x[0], x[1], {x[2], x[3], x[4], x[5], x[6], x[7], x[8], x[9]}};
  }
  return all;
}

std::optional<ScreeningRecord> Simulation::global_record() const {
  if (!record_) return std::nullopt;
  if (!decomposition_) return record_;
  const auto& comm = decomposition_->communicator();
  const std::vector<std::byte> all = comm.gather(record_->to_bytes());
  ScreeningRecord merged(record_->layout());
  if (comm.rank() == 0) merged.merge_from(all, comm.size());
  return merged;
}

bool Simulation::broadcast_flag(bool flag) const {
  if (!decomposition_) return flag;
  std::vector<std::byte> bytes{flag ? std::byte{1} : std::byte{0}};
  decomposition_->communicator().broadcast(bytes);
  return bytes[0] != std::byte{0};
}

bool Simulation::any_rank(bool flag) const {
  return decomposition_ ? decomposition_->communicator().any(flag ? 1u : 0u) != 0 : flag;
}

std::int64_t Simulation::global_particle_steps() const {
  return decomposition_ ? decomposition_->communicator().sum(particle_steps_) : particle_steps_;
}

std::array<double, 3> Simulation::loop_seconds_per_rank() const {
  // the work of the loop, without the time spent in the exchanges (where a rank waits for the
  // slower one)
  const double loop =
      times_.neighbour + times_.contacts + times_.integration + times_.screen - times_.halo;
  if (!decomposition_) return {loop, loop, loop};
  const auto& comm = decomposition_->communicator();
  std::vector<std::int64_t> micro{static_cast<std::int64_t>(loop * 1e6)};
  comm.sum(micro);
  return {comm.min(loop), static_cast<double>(micro[0]) * 1e-6 / comm.size(), comm.max(loop)};
}

}  // namespace screendem
