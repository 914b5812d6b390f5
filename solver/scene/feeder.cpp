#include "solver/scene/feeder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "solver/scene/counter_random.hpp"
#include "solver/scene/size_distribution.hpp"

namespace screendem {
namespace {

// the feed's streams of the counter generator, apart from the lattice's (0..5); a size bin's
// diameters from bin_stream + its index
constexpr std::uint64_t feed_stream = 16;
constexpr std::uint64_t bin_stream = 1u << 20;
constexpr int attempts_per_particle = 8;

}  // namespace

Feeder::Feeder(const FeedSpec& feed, const ScreenSpec& screen, double density, std::uint64_t seed,
               double skin, const std::vector<ClumpTemplate>& shapes)
    : feed_(feed), screen_(screen), seed_(seed), skin_(skin), density_(density) {
  for (const auto& c : feed.classes) {
    if (c.is_bin()) {  // spheres of a distribution's bin
      ClassState k;
      k.rate = feed.mass_flow_rate * c.mass_fraction, k.bin = true, k.smallest = c.smallest,
      k.largest = c.largest;
      classes_.push_back(std::move(k));
      next_of_bin(static_cast<int>(classes_.size()) - 1);
      largest_radius_ = std::max(largest_radius_, 0.5 * c.largest);
      continue;
    }
    double r = 0.5 * c.diameter;
    double mass = sphere_mass(r, density);
    ClumpTemplate shape;
    Eigen::Vector3d moments = Eigen::Vector3d::Zero();
    if (c.shape >= 0) {
      shape = scaled_to(shapes[c.shape], c.diameter);
      const MassProperties properties = mass_properties(shape.members);
      mass = density * properties.volume;
      moments = properties.principal_moments;
      r = 0.0;  // the reach of its members about the centre
      for (const auto& m : shape.members) r = std::max(r, m.centre.norm() + m.radius);
    }
    classes_.push_back(
        {r, mass, feed.mass_flow_rate * c.mass_fraction, 0, std::move(shape), moments});
    largest_radius_ = std::max(largest_radius_, r);
  }
}

double Feeder::bin_radius(int c, std::int64_t n) const {
  const ClassState& k = classes_[c];
  const double u = counter_uniform(seed_, static_cast<std::uint64_t>(n), bin_stream + c);
  return 0.5 * bin_particle_diameter(k.smallest, k.largest, u);
}

void Feeder::next_of_bin(int c) {
  ClassState& k = classes_[c];
  k.radius = bin_radius(c, k.inserted);
  k.mass = sphere_mass(k.radius, density_);
}

void Feeder::restore(std::uint64_t attempts, const std::vector<std::int64_t>& inserted) {
  attempts_ = attempts;
  for (std::size_t c = 0; c < classes_.size() && c < inserted.size(); ++c) {
    ClassState& k = classes_[c];
    k.inserted = inserted[c];
    if (!k.bin) continue;
    // the same sum, in the same order, as the run before the checkpoint added up
    k.fed_mass = 0.0;
    for (std::int64_t n = 0; n < k.inserted; ++n)
      k.fed_mass += sphere_mass(bin_radius(static_cast<int>(c), n), density_);
    next_of_bin(static_cast<int>(c));
  }
}

std::int64_t Feeder::due_count(const ClassState& c, double t) const {
  // the small relative slack makes a count that is whole up to round-off come out whole
  if (!c.bin) return static_cast<std::int64_t>(std::floor(c.rate * t / c.mass * (1.0 + 1e-12)));
  // a bin: its next particle is due when its mass fits; those after it are counted only by
  // backlog()
  return c.inserted + (c.fed_mass + c.mass <= due_mass(c, t) ? 1 : 0);
}

std::int64_t Feeder::backlog(double t) const {
  std::int64_t n = 0;
  for (std::size_t c = 0; c < classes_.size(); ++c) {
    const ClassState& k = classes_[c];
    if (!k.bin) {
      n += due_count(k, t) - k.inserted;
      continue;
    }
    double fed = k.fed_mass;
    for (std::int64_t next = k.inserted;; ++next, ++n) {
      fed += sphere_mass(bin_radius(static_cast<int>(c), next), density_);
      if (fed > due_mass(k, t)) break;
    }
  }
  return n;
}

bool Feeder::due(double t) const {
  for (const auto& c : classes_)
    if (c.inserted < due_count(c, t)) return true;
  return false;
}

double Feeder::nearby_from_z() const {
  return feed_.drop_height - 2.0 * largest_radius_ - skin_;
}

void Feeder::place(double t, const Eigen::Vector3d& shift, const Eigen::Vector3d& deck_velocity,
                   const std::vector<std::array<double, 4>>& nearby,
                   std::vector<FeedPlacement>& placed) {
  const std::size_t placed_before = placed.size();
  const double width = screen_.width, upstream = -screen_.feed_length;
  auto clear = [&](double x, double y, double z, double r) {
    auto gap_ok = [&](double ox, double oy, double oz, double orad) {
      double dy = y - oy;
      if (screen_.periodic_width) dy -= width * std::nearbyint(dy / width);
      const double dx = x - ox, dz = z - oz, reach = r + orad + skin_;
      return dx * dx + dy * dy + dz * dz > reach * reach;
    };
    for (const auto& o : nearby)
      if (!gap_ok(o[0], o[1], o[2], o[3])) return false;
    for (std::size_t k = placed_before; k < placed.size(); ++k)
      if (!gap_ok(placed[k].x, placed[k].y, placed[k].z, placed[k].radius)) return false;
    return true;
  };
  // the class furthest behind goes next (in particles owed; a bin: in its next particle's mass);
  // when it finds no room the inlet waits for the next step, so a crowded inlet delays every class
  // alike and the feed keeps its composition
  for (;;) {
    int next = -1;
    double most_behind = 0.0;
    for (std::size_t c = 0; c < classes_.size(); ++c) {
      const ClassState& k = classes_[c];
      if (due_count(k, t) == k.inserted) continue;
      const double behind = k.bin ? (due_mass(k, t) - k.fed_mass) / k.mass
                                  : static_cast<double>(due_count(k, t) - k.inserted);
      if (behind > most_behind) most_behind = behind, next = static_cast<int>(c);
    }
    if (next < 0) return;
    ClassState& k = classes_[next];
    const double r = k.radius;
    bool placed_one = false;
    for (int attempt = 0; attempt < attempts_per_particle && !placed_one; ++attempt) {
      const std::uint64_t n = attempts_++;
      auto u = [&](std::uint64_t s) { return counter_uniform(seed_, n, feed_stream + s); };
      const double x = upstream + r + u(0) * (feed_.inlet_length - 2.0 * r);
      const double y = screen_.periodic_width ? u(1) * width : r + u(1) * (width - 2.0 * r);
      const double z = feed_.drop_height + 2.0 * largest_radius_ * u(5);
      const double lx = x + shift.x(), ly = y + shift.y(), lz = z + shift.z();
      if (!clear(lx, ly, lz, r)) continue;
      const double jitter = feed_.random_velocity;
      // a uniform random orientation (Shoemake) from three more numbers of the same counter
      const double a = u(6), b = 2 * std::numbers::pi * u(7), g = 2 * std::numbers::pi * u(8);
      const Eigen::Quaterniond orientation(
          std::sqrt(a) * std::cos(g), std::sqrt(1 - a) * std::sin(b),
          std::sqrt(1 - a) * std::cos(b), std::sqrt(a) * std::sin(g));
      placed.push_back({lx, ly, lz, r, k.mass,
                        deck_velocity.x() + feed_.inlet_velocity.x() + jitter * (2 * u(2) - 1),
                        deck_velocity.y() + feed_.inlet_velocity.y() + jitter * (2 * u(3) - 1),
                        deck_velocity.z() + feed_.inlet_velocity.z() + jitter * (2 * u(4) - 1),
                        next,
                        k.shape.members.empty() ? Eigen::Quaterniond::Identity() : orientation});
      ++k.inserted;
      if (k.bin) k.fed_mass += k.mass, next_of_bin(next);
      placed_one = true;
    }
    if (!placed_one) return;
  }
}

}  // namespace screendem
