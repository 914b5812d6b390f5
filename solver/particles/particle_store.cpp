#include "particles/particle_store.hpp"

#include <type_traits>

namespace screendem {
namespace {

template <class Fn>
void for_each_array(ParticleStore& s, Fn&& fn) {
  for (auto* a :
       {&s.x,    &s.y,        &s.z,           &s.vx,          &s.vy,    &s.vz,    &s.wx,
        &s.wy,   &s.wz,       &s.pvx,         &s.pvy,         &s.pvz,   &s.pwx,   &s.pwy,
        &s.pwz,  &s.fx,       &s.fy,          &s.fz,          &s.tx,    &s.ty,    &s.tz,
        &s.ex,   &s.ey,       &s.ez,          &s.ref_x,       &s.ref_y, &s.ref_z, &s.radius,
        &s.mass, &s.inv_mass, &s.inv_inertia, &s.wall_damping})
    fn(*a);
  fn(s.id);
  fn(s.material);
  fn(s.view);
}

}  // namespace

void ParticleStore::resize(std::size_t n) {
  for_each_array(*this, [n](auto& a) { a.resize(n); });
  wall_shear.resize(3 * walls * n);
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  for_each_array(*this, [&order](auto& a) {
    // A scratch per element type, reused across rebuilds: no allocation once the store has its
    // size.
    thread_local std::remove_reference_t<decltype(a)> old;
    old.assign(a.begin(), a.end());
    for (std::size_t k = 0; k < order.size(); ++k) a[k] = old[order[k]];
  });
  thread_local std::vector<double> old_shear;
  old_shear.assign(wall_shear.begin(), wall_shear.end());
  const std::size_t stride = 3 * walls;
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t c = 0; c < stride; ++c)
      wall_shear[k * stride + c] = old_shear[order[k] * stride + c];
}

void ParticleStore::compact(const std::vector<std::uint8_t>& keep) {
  for_each_array(*this, [&keep](auto& a) {
    std::size_t out = 0;
    for (std::size_t k = 0; k < a.size(); ++k)
      if (keep[k]) a[out++] = a[k];
    a.resize(out);
  });
  const std::size_t stride = 3 * walls;
  std::size_t out = 0;
  for (std::size_t k = 0; k < keep.size(); ++k)
    if (keep[k]) {
      for (std::size_t c = 0; c < stride; ++c)
        wall_shear[out * stride + c] = wall_shear[k * stride + c];
      ++out;
    }
  wall_shear.resize(out * stride);
}

}  // namespace screendem
