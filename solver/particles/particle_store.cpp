#include "solver/particles/particle_store.hpp"

#include <algorithm>
#include <cstring>
#include <type_traits>

#include "solver/particles/capacity.hpp"

namespace screendem {
namespace {

// Every per-particle array of s (a const store gives const arrays).
template <class Store, class Fn>
void for_each_array(Store& s, Fn&& fn) {
  for (auto* a : {&s.x,          &s.y,        &s.z,           &s.vx,
                  &s.vy,         &s.vz,       &s.wx,          &s.wy,
                  &s.wz,         &s.pvx,      &s.pvy,         &s.pvz,
                  &s.pwx,        &s.pwy,      &s.pwz,         &s.fx,
                  &s.fy,         &s.fz,       &s.tx,          &s.ty,
                  &s.tz,         &s.ex,       &s.ey,          &s.ez,
                  &s.ref_x,      &s.ref_y,    &s.ref_z,       &s.radius,
                  &s.mass,       &s.inv_mass, &s.inv_inertia, &s.wall_damping,
                  &s.entry_time, &s.cross_x,  &s.contact_mass})
    fn(*a);
  fn(s.id);
  fn(s.material);
  fn(s.size_class);
  fn(s.deck_level);
  fn(s.body);
  fn(s.view);
}

// Arrays with `stride` values per particle.
template <class Store, class Fn>
void for_each_strided(Store& s, Fn&& fn) {
  fn(s.wall_shear, 3 * s.walls);
  fn(s.deck_key, s.deck_slots);
  fn(s.deck_shear, 3 * s.deck_slots);
  fn(s.deck_held, std::size_t{s.deck_slots > 0 ? 1u : 0u});
}

}  // namespace

void ParticleStore::reserve(std::size_t n) {
  for_each_array(*this, [n](auto& a) { reserve_with_slack(a, n); });
  for_each_strided(*this, [n](auto& a, std::size_t stride) { reserve_with_slack(a, stride * n); });
}

void ParticleStore::resize(std::size_t n) {
  reserve(n);
  for_each_array(*this, [n](auto& a) { a.resize(n); });
  for_each_strided(*this, [n](auto& a, std::size_t stride) { a.resize(stride * n); });
}

void ParticleStore::permute(const std::vector<std::uint32_t>& order) {
  // One scratch for every array, as bytes, reused across rebuilds: no allocation once the store
  // has its size, and counted in the memory report.
  auto gather = [&](auto& a, std::size_t stride) {
    using T = typename std::remove_reference_t<decltype(a)>::value_type;
    static_assert(std::is_trivially_copyable_v<T>);
    const std::size_t bytes = a.size() * sizeof(T), row = stride * sizeof(T);
    reserve_with_slack(permute_scratch, bytes);
    permute_scratch.resize(bytes);
    if (bytes == 0) return;
    std::memcpy(permute_scratch.data(), a.data(), bytes);
    const std::byte* old = permute_scratch.data();
    auto* out = reinterpret_cast<std::byte*>(a.data());
    for (std::size_t k = 0; k < order.size(); ++k)
      std::memcpy(out + k * row, old + order[k] * row, row);
  };
  for_each_array(*this, [&gather](auto& a) { gather(a, 1); });
  for_each_strided(*this, gather);
}

void ParticleStore::compact(const std::vector<std::uint8_t>& keep) {
  // the particles before the first that goes stay where they are
  const auto first_gone =
      static_cast<std::size_t>(std::find(keep.begin(), keep.end(), 0) - keep.begin());
  for_each_array(*this, [&keep, first_gone](auto& a) {
    std::size_t out = first_gone;
    for (std::size_t k = first_gone; k < a.size(); ++k)
      if (keep[k]) a[out++] = a[k];
    a.resize(out);
  });
  for_each_strided(*this, [&keep, first_gone](auto& a, std::size_t stride) {
    std::size_t out = first_gone;
    for (std::size_t k = first_gone; k < keep.size(); ++k)
      if (keep[k]) {
        for (std::size_t c = 0; c < stride; ++c) a[out * stride + c] = a[k * stride + c];
        ++out;
      }
    a.resize(out * stride);
  });
}

void ParticleStore::pack(std::size_t i, std::vector<std::byte>& bytes) const {
  auto put = [&bytes](const void* data, std::size_t size) {
    const std::size_t at = bytes.size();
    bytes.resize(at + size);
    std::memcpy(bytes.data() + at, data, size);
  };
  for_each_array(*this, [&](auto& a) { put(&a[i], sizeof(a[i])); });
  for_each_strided(*this, [&](auto& a, std::size_t stride) {
    if (stride) put(&a[i * stride], stride * sizeof(a[0]));
  });
}

std::size_t ParticleStore::allocated_bytes() const {
  std::size_t bytes = 0;
  for_each_array(*this, [&](auto& a) { bytes += screendem::allocated_bytes(a); });
  for_each_strided(*this, [&](auto& a, std::size_t) { bytes += screendem::allocated_bytes(a); });
  return bytes + screendem::allocated_bytes(permute_scratch);
}

std::size_t ParticleStore::packed_size() const {
  std::size_t bytes = 0;
  for_each_array(*this, [&](auto& a) { bytes += sizeof(a[0]); });
  for_each_strided(*this, [&](auto& a, std::size_t stride) { bytes += stride * sizeof(a[0]); });
  return bytes;
}

const std::byte* ParticleStore::unpack(const std::byte* bytes) {
  const std::size_t k = size();
  resize(k + 1);
  for_each_array(*this, [&](auto& a) {
    std::memcpy(&a[k], bytes, sizeof(a[k]));
    bytes += sizeof(a[k]);
  });
  for_each_strided(*this, [&](auto& a, std::size_t stride) {
    if (!stride) return;
    std::memcpy(&a[k * stride], bytes, stride * sizeof(a[0]));
    bytes += stride * sizeof(a[0]);
  });
  return bytes;
}

void ParticleStore::drop_ghosts() {
  const std::size_t g = first_owned;
  if (g == 0) return;
  for_each_array(*this, [g](auto& a) { a.erase(a.begin(), a.begin() + static_cast<long>(g)); });
  for_each_strided(*this, [g](auto& a, std::size_t stride) {
    a.erase(a.begin(), a.begin() + static_cast<long>(g * stride));
  });
  first_owned = 0;
}

void ParticleStore::insert_ghosts(std::size_t count) {
  reserve(size() + count);
  for_each_array(*this, [count](auto& a) {
    a.insert(a.begin(), count, typename std::remove_reference_t<decltype(a)>::value_type{});
  });
  for_each_strided(*this, [count](auto& a, std::size_t stride) {
    a.insert(a.begin(), count * stride,
             typename std::remove_reference_t<decltype(a)>::value_type{});
  });
  first_owned = count;
}

}  // namespace screendem
