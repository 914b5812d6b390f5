#include "solver/simulation.hpp"

// The clumps' part of the simulation: their bodies' half steps, the members placed from them and
// their forces summed on them, clumps in the feed, and (several ranks, checkpoints) bodies sent
// and stored as bytes.

#include <algorithm>
#include <cmath>
#include <limits>

namespace screendem {
namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();

// A body's fixed part as bytes: position, velocity, mass, orientation (w, x, y, z), body-frame
// momentum, principal moments, force, torque, edge force, edge torque, fixed rotation, members.
constexpr std::size_t fixed_doubles = 3 + 3 + 1 + 4 + 3 + 3 + 4 * 3;
constexpr std::size_t fixed_bytes = fixed_doubles * sizeof(double) + 2 * sizeof(std::uint64_t);
constexpr std::size_t member_bytes = sizeof(GlobalId) + 3 * sizeof(double);

void append_vector(std::vector<std::byte>& out, const Eigen::Vector3d& v) {
  for (int a = 0; a < 3; ++a) append_bytes(out, v[a]);
}
Eigen::Vector3d read_vector(const std::byte*& in) {
  Eigen::Vector3d v;
  for (int a = 0; a < 3; ++a) v[a] = read_bytes<double>(in);
  return v;
}

}  // namespace

void Simulation::pack_body(const ClumpBody& b, std::vector<std::byte>& out) {
  append_vector(out, b.position);
  append_vector(out, b.velocity);
  append_bytes(out, b.mass);
  const Eigen::Quaterniond& q = b.rotation.orientation;
  for (double c : {q.w(), q.x(), q.y(), q.z()}) append_bytes(out, c);
  append_vector(out, b.rotation.momentum_body);
  append_vector(out, b.rotation.inertia);
  for (const Eigen::Vector3d* v : {&b.force, &b.torque, &b.edge_force, &b.edge_torque})
    append_vector(out, *v);
  append_bytes(out, static_cast<std::uint64_t>(b.fixed_rotation));
  append_bytes(out, static_cast<std::uint64_t>(b.members.size()));
  for (std::size_t k = 0; k < b.members.size(); ++k) {
    append_bytes(out, b.members[k]);
    append_vector(out, b.offsets[k]);
  }
}

std::vector<ClumpBody> Simulation::unpack_bodies(const std::vector<std::byte>& bytes) {
  std::vector<ClumpBody> bodies;
  const std::byte* in = bytes.data();
  const std::byte* end = in + bytes.size();
  auto damaged = [] {
    return std::invalid_argument("the clumps' bodies in the checkpoint are damaged");
  };
  while (in != end) {
    if (static_cast<std::size_t>(end - in) < fixed_bytes) throw damaged();
    ClumpBody b;
    b.position = read_vector(in);
    b.velocity = read_vector(in);
    b.mass = read_bytes<double>(in);
    const double w = read_bytes<double>(in), x = read_bytes<double>(in), y = read_bytes<double>(in),
                 z = read_bytes<double>(in);
    b.rotation.orientation = Eigen::Quaterniond(w, x, y, z);
    b.rotation.momentum_body = read_vector(in);
    b.rotation.inertia = read_vector(in);
    for (Eigen::Vector3d* v : {&b.force, &b.torque, &b.edge_force, &b.edge_torque})
      *v = read_vector(in);
    b.fixed_rotation = read_bytes<std::uint64_t>(in) != 0;
    const auto count = read_bytes<std::uint64_t>(in);
    if (count == 0 || count > static_cast<std::uint64_t>(end - in) / member_bytes) throw damaged();
    for (std::uint64_t k = 0; k < count; ++k) {
      b.members.push_back(read_bytes<GlobalId>(in));
      b.offsets.push_back(read_vector(in));
    }
    bodies.push_back(std::move(b));
  }
  return bodies;
}

void Simulation::migrate_bodies() {
  const Communicator& comm = comm_;
  const Slabs& slabs = decomposition_->slabs();
  std::vector<std::vector<std::byte>> outgoing(static_cast<std::size_t>(comm.size()));
  std::vector<ClumpBody> staying;
  for (ClumpBody& b : bodies_) {
    if (b.members.empty()) continue;  // gone
    const int to = slabs.rank_of(b.position.x());
    if (to == comm.rank()) {
      staying.push_back(std::move(b));
    } else {
      pack_body(b, outgoing[static_cast<std::size_t>(to)]);
      ++clump_migrations_;
    }
  }
  for (ClumpBody& b : unpack_bodies(comm.exchange(outgoing))) staying.push_back(std::move(b));
  bodies_ = std::move(staying);
}

std::int64_t Simulation::global_clump_migrations() const {
  return decomposition_ ? comm_.sum(clump_migrations_) : 0;
}

void Simulation::attach_members() {
  std::erase_if(bodies_, [](const ClumpBody& b) { return b.members.empty(); });
  std::sort(bodies_.begin(), bodies_.end(), [](const ClumpBody& a, const ClumpBody& b) {
    return a.members.front() < b.members.front();
  });
  index_members();
  for (std::size_t k = 0; k < bodies_.size(); ++k)
    for (GlobalId id : bodies_[k].members)
      particles_.body[index_of_id_[id]] = static_cast<std::int32_t>(k + 1);
}

std::int64_t Simulation::on_deck_count() const {
  // a clump is one particle, whatever its members
  std::int64_t count = static_cast<std::int64_t>(owned());
  for (const ClumpBody& b : bodies_)
    if (!b.members.empty()) count -= static_cast<std::int64_t>(b.members.size()) - 1;
  return count;
}

std::vector<std::uint64_t> Simulation::member_clumps() const {
  if (bodies_.empty()) return {};
  std::vector<std::uint64_t> clump(particles_.size(), 0);
  for (std::size_t i = particles_.first_owned; i < particles_.size(); ++i)
    if (const std::int32_t b = particles_.body[i]; b != 0)
      clump[i] = bodies_[b - 1].members.front() + 1;
  return clump;
}

std::vector<Eigen::Vector4d> Simulation::member_orientations() const {
  if (bodies_.empty()) return {};
  std::vector<Eigen::Vector4d> q(particles_.size(), Eigen::Vector4d(1, 0, 0, 0));
  for (std::size_t i = particles_.first_owned; i < particles_.size(); ++i)
    if (const std::int32_t b = particles_.body[i]; b != 0) {
      const Eigen::Quaterniond& o = bodies_[b - 1].rotation.orientation;
      q[i] = {o.w(), o.x(), o.y(), o.z()};
    }
  return q;
}

void Simulation::wrap_bodies() {
  // a clump whose centre left a periodic box moves back whole, its members by the same length
  index_members();  // the indices of the store as it is now
  auto& p = particles_;
  HotVector<double>* coordinate[3] = {&p.x, &p.y, &p.z};
  for (ClumpBody& b : bodies_)
    for (int a = 0; a < 3; ++a) {
      if (!scene_.periodic[a] || b.members.empty()) continue;
      const double lower = scene_.domain_lower[a], length = scene_.domain_upper[a] - lower;
      const double shift = -length * std::floor((b.position[a] - lower) / length);
      if (shift == 0.0) continue;
      b.position[a] += shift;
      for (GlobalId id : b.members) (*coordinate[a])[index_of_id_[id]] += shift;
    }
}

void Simulation::index_members() {
  index_of_id_.assign(next_id_, 0u);
  for (std::size_t i = particles_.first_owned; i < particles_.size(); ++i)
    index_of_id_[particles_.id[i]] = static_cast<std::uint32_t>(i);
}

void Simulation::place_members(const ClumpBody& b, const Eigen::Vector3d& velocity,
                               const Eigen::Vector3d& angular_velocity, bool predicted) {
  auto& p = particles_;
  const Eigen::Matrix3d r = b.rotation.orientation.toRotationMatrix();
  const Eigen::Vector3d w = b.fixed_rotation ? Eigen::Vector3d::Zero() : angular_velocity;
  for (std::size_t k = 0; k < b.members.size(); ++k) {
    const std::uint32_t i = index_of_id_[b.members[k]];
    const Eigen::Vector3d arm = r * b.offsets[k];
    const Eigen::Vector3d v = velocity + w.cross(arm);
    if (predicted) {
      const Eigen::Vector3d x = b.position + arm;
      p.x[i] = x.x(), p.y[i] = x.y(), p.z[i] = x.z();
      p.set_predicted_velocity(i, v.x(), v.y(), v.z(), w.x(), w.y(), w.z());
      p.refresh_view_geometry(i);
    } else {
      p.vx[i] = v.x(), p.vy[i] = v.y(), p.vz[i] = v.z();
      p.wx[i] = w.x(), p.wy[i] = w.y(), p.wz[i] = w.z();
    }
  }
}

void Simulation::bodies_first_half(double gx, double gy, double gz) {
  const double dt = dt_, half = 0.5 * dt_;
  const Eigen::Vector3d g(gx, gy, gz);
  for (ClumpBody& b : bodies_) {
    if (b.members.empty()) continue;  // gone
    const Eigen::Vector3d a = b.force / b.mass + g;
    b.velocity += half * a;
    b.position += dt * b.velocity;
    if (!b.fixed_rotation) {
      b.rotation.kick(half * b.torque);
      b.rotation.drift(dt);
    }
    // the velocities predicted at the end of the step (as for spheres: v + a dt / 2)
    const Eigen::Vector3d momentum =
        b.rotation.momentum_body + half * (b.rotation.orientation.conjugate() * b.torque);
    place_members(b, b.velocity + half * a,
                  b.rotation.orientation * momentum.cwiseQuotient(b.rotation.inertia), true);
  }
}

void Simulation::bodies_collect_forces() {
  const auto& p = particles_;
  for (ClumpBody& b : bodies_) {
    if (b.members.empty()) continue;
    const Eigen::Matrix3d r = b.rotation.orientation.toRotationMatrix();
    b.force = b.torque = b.edge_force = b.edge_torque = Eigen::Vector3d::Zero();
    for (std::size_t k = 0; k < b.members.size(); ++k) {  // in member id order
      const std::uint32_t i = index_of_id_[b.members[k]];
      const Eigen::Vector3d arm = r * b.offsets[k];
      const Eigen::Vector3d f(p.fx[i], p.fy[i], p.fz[i]), e(edge_x_[i], edge_y_[i], edge_z_[i]);
      b.force += f;
      b.torque += arm.cross(f) + Eigen::Vector3d(p.tx[i], p.ty[i], p.tz[i]);
      b.edge_force += e;
      b.edge_torque += arm.cross(e);
    }
  }
}

void Simulation::bodies_second_half(double gx, double gy, double gz) {
  const double half = 0.5 * dt_;
  const Eigen::Vector3d g(gx, gy, gz);
  for (ClumpBody& b : bodies_) {
    if (b.members.empty()) continue;
    b.velocity += half * ((b.force + b.edge_force) / b.mass + g);
    if (!b.fixed_rotation) b.rotation.kick(half * (b.torque + b.edge_torque));
    place_members(b, b.velocity, b.rotation.angular_velocity_lab(), false);
  }
}

bool Simulation::add_clump(ClumpBody b, const ClumpTemplate& shape, int material, int size_class,
                           double entry_time) {
  const auto count = static_cast<std::int64_t>(shape.members.size());
  if (!owns(b.position.x())) {
    next_id_ += static_cast<GlobalId>(count);  // another rank's: the ids are taken all the same
    return false;
  }
  // the members share the clump's mass in whole units, so that every sum of masses stays exact
  const std::int64_t units = mass_units(b.mass);
  const Eigen::Vector3d w =
      b.fixed_rotation ? Eigen::Vector3d::Zero() : b.rotation.angular_velocity_lab();
  for (std::int64_t k = 0; k < count; ++k) {
    // the template is centred and in its principal frame: its centres are the offsets
    const MemberSphere& member = shape.members[static_cast<std::size_t>(k)];
    const Eigen::Vector3d arm = b.rotation.orientation * member.centre;
    NewParticle n;
    n.id = next_id_++;
    n.position = b.position + arm;
    n.velocity = b.velocity + w.cross(arm);
    n.angular_velocity = w;
    n.radius = member.radius;
    n.mass = mass_kg(units / count + (k < units % count ? 1 : 0));
    n.contact_mass = b.mass;  // inv_inertia = 0 (and no inverse mass): moved by its body
    n.material = material;
    n.size_class = size_class;
    n.entry_time = entry_time;
    n.body = static_cast<std::int32_t>(bodies_.size() + 1);
    const std::size_t i = append_particle(n);
    if (index_of_id_.size() <= n.id) index_of_id_.resize(n.id + 1);
    index_of_id_[n.id] = static_cast<std::uint32_t>(i);
    b.members.push_back(n.id);
    b.offsets.push_back(member.centre);
  }
  bodies_.push_back(std::move(b));
  return true;
}

void Simulation::append_clump(const FeedPlacement& f, const ClumpTemplate& shape, double t,
                              double shift_x) {
  ClumpBody b;
  b.position = {f.x, f.y, f.z};
  b.velocity = {f.vx, f.vy, f.vz};
  b.mass = f.mass;
  b.rotation.inertia =
      scene_.materials[scene_.feed->material].density * feeder_->class_moments(f.size_class);
  b.rotation.orientation = f.orientation;
  const auto members = shape.members.size();
  if (!add_clump(std::move(b), shape, scene_.feed->material, f.size_class,
                 f.x - shift_x >= 0.0 ? t : not_a_number))
    return;
  for (std::size_t k = 0; k < members; ++k)
    list_.offset.push_back(list_.offset.back());  // no partners until the next rebuild
  ++balance_.fed;
  balance_.fed_mass += mass_units(f.mass);
  record_->fed(t, f.size_class, f.mass);
}

}  // namespace screendem
