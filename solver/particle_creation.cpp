// Particles coming into the scene: the explicit particles and lattices at the start, the feed's
// insertions while it runs; and, for initial overlaps, which config entry a particle came from.

#include <fmt/format.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "solver/scene/counter_random.hpp"
#include "solver/scene_facts.hpp"
#include "solver/simulation.hpp"

namespace screendem {

namespace {
constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
}  // namespace

std::size_t Simulation::append_particle(const NewParticle& n) {
  auto& p = particles_;
  const std::size_t i = p.size();
  p.resize(i + 1);  // zero forces, free springs
  p.x[i] = p.ref_x[i] = n.position.x(), p.y[i] = p.ref_y[i] = n.position.y(),
  p.z[i] = p.ref_z[i] = n.position.z();
  p.vx[i] = n.velocity.x(), p.vy[i] = n.velocity.y(), p.vz[i] = n.velocity.z();
  p.wx[i] = n.angular_velocity.x(), p.wy[i] = n.angular_velocity.y(),
  p.wz[i] = n.angular_velocity.z();
  p.set_predicted_velocity(i, p.vx[i], p.vy[i], p.vz[i], p.wx[i], p.wy[i], p.wz[i]);
  p.radius[i] = n.radius;
  p.mass[i] = n.mass;
  p.inv_inertia[i] = n.inv_inertia;
  p.size_class[i] = static_cast<std::uint16_t>(n.size_class);
  const ParticleStore::Columns& held = p.columns();
  if (held.clumps) p.contact_mass[i] = n.contact_mass, p.body[i] = n.body;
  if (held.materials) p.material[i] = static_cast<std::uint16_t>(n.material);
  if (held.screen_times) p.entry_time[i] = n.entry_time, p.cross_x[i] = not_a_number;
  if (held.decks) p.deck_level[i] = 0;
  p.id[i] = n.id;
  p.refresh_view_geometry(i);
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
  n.inv_inertia = 1.0 / (0.4 * mass * radius * radius);
  return n;
}

bool Simulation::owns(double x) const {
  return !decomposition_ || decomposition_->slabs().rank_of(x) == decomposition_->rank();
}

void Simulation::create_particles(const Scene& scene) {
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

void Simulation::feed_particles() {
  const double t = time();
  // the inlet moves with the deck; a rocking deck's inlet as the deck's point under its middle
  const DeckPose pose = deck_pose(t);
  const double inlet_x = feeder_->inlet_middle_x(), inlet_z = feeder_->inlet_middle_z();
  const Eigen::Vector3d shift = pose.displacement_of(inlet_x, inlet_z),
                        u = pose.velocity_of(inlet_x, inlet_z);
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
    const std::vector<std::byte> all = comm_.all_gather(mine);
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

}  // namespace screendem
