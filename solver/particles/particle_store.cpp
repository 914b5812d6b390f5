#include "solver/particles/particle_store.hpp"

#include <algorithm>
#include <cstring>
#include <limits>
#include <type_traits>

#include "solver/particles/capacity.hpp"

namespace screendem {
namespace {

// Every per-particle array of s that a particle takes along to another rank or into a checkpoint
// (a const store gives const arrays), in the order of its bytes; absent(a, value) for a column the
// store does not hold (Columns), which keeps its place in that order (value: what the array would
// hold, of its type).
template <class Store, class Fn, class Absent>
void for_each_packed_array(Store& s, Fn&& fn, Absent&& absent) {
  // fn(a) if the store holds a, else absent(a, value)
  auto held_or = [&](bool kept, auto& a, auto value) { kept ? fn(a) : absent(a, value); };
  const ParticleStore::Columns& held = s.columns();
  for (auto* a : {&s.x,  &s.y,     &s.z,     &s.vx,    &s.vy,     &s.vz,   &s.wx,
                  &s.wy, &s.wz,    &s.fx,    &s.fy,    &s.fz,     &s.tx,   &s.ty,
                  &s.tz, &s.ref_x, &s.ref_y, &s.ref_z, &s.radius, &s.mass, &s.inv_inertia})
    fn(*a);
  for (auto* a : {&s.entry_time, &s.cross_x})
    held_or(held.screen_times, *a, std::numeric_limits<double>::quiet_NaN());
  held_or(held.clumps, s.contact_mass, 0.0);
  fn(s.id);
  held_or(held.materials, s.material, std::uint16_t{0});
  fn(s.size_class);
  held_or(held.decks, s.deck_level, std::uint8_t{0});
  held_or(held.clumps, s.body, std::int32_t{0});
  fn(s.view);
}

// Every per-particle array: the packed ones and those that only follow the particles on this rank.
template <class Store, class Fn>
void for_each_array(Store& s, Fn&& fn) {
  for_each_packed_array(s, fn, [](auto&, auto) {});
  fn(s.index_at_export);
}

// Arrays with `stride` values per particle (the walls' only where there are walls, the deck's only
// where it has slots).
template <class Store, class Fn>
void for_each_strided(Store& s, Fn&& fn) {
  fn(s.wall_block, s.walls() > 0 ? 1 : 0);
  const std::size_t on_deck = s.deck_slots() > 0 ? 1 : 0;
  fn(s.deck_block, on_deck);
  fn(s.deck_held, on_deck);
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
  // In place, one cycle at a time: along a cycle k -> order[k] -> order[order[k]] -> ... each
  // slot takes the value of the next and the last takes the first's, held aside. No array is
  // copied whole (a copy of the largest, the partner view, cost 108 B per particle on the bed).
  // The cycles are written out once as their indices in walking order, each cycle's first
  // flagged: every array then reads that list front to back, so that its loads do not wait on
  // one another as they would when following order[] from each index to the next.
  constexpr std::uint32_t starts_cycle = 1u << 31, index_bits = starts_cycle - 1;
  const std::size_t n = order.size();
  reserve_with_slack(permute_seen, n);
  reserve_with_slack(permute_walk, n);
  permute_seen.assign(n, 0);
  permute_walk.clear();
  for (std::uint32_t k = 0; k < n; ++k) {
    if (permute_seen[k] != 0 || order[k] == k) continue;
    permute_walk.push_back(k | starts_cycle);
    for (std::uint32_t j = order[k]; j != k; j = order[j]) {
      permute_seen[j] = 1;
      permute_walk.push_back(j);
    }
  }
  const std::uint32_t* walk = permute_walk.data();
  const std::size_t steps = permute_walk.size();
  // along each cycle: hold(first), move(to, from) for each next, restore(last)
  auto walk_cycles = [walk, steps](auto hold, auto move, auto restore) {
    for (std::size_t t = 0; t < steps;) {
      std::uint32_t j = walk[t++] & index_bits;
      hold(j);
      for (; t < steps && walk[t] < starts_cycle; j = walk[t++]) move(j, walk[t]);
      restore(j);
    }
  };
  auto permute_array = [&](auto& a, std::size_t stride) {
    using T = typename std::remove_reference_t<decltype(a)>::value_type;
    static_assert(std::is_trivially_copyable_v<T>);
    if (a.empty()) return;
    if (stride == 1) {  // the common case, typed: a copy of one value, not a call
      T* values = a.data();
      T first{};
      walk_cycles([&](std::size_t j) { first = values[j]; },
                  [values](std::size_t to, std::size_t from) { values[to] = values[from]; },
                  [&](std::size_t j) { values[j] = first; });
      return;
    }
    const std::size_t row = stride * sizeof(T);
    reserve_with_slack(permute_row, row);
    permute_row.resize(row);
    std::byte* held = permute_row.data();
    auto* rows = reinterpret_cast<std::byte*>(a.data());
    walk_cycles([&](std::size_t j) { std::memcpy(held, rows + j * row, row); },
                [&](std::size_t to, std::size_t from) {
                  std::memcpy(rows + to * row, rows + from * row, row);
                },
                [&](std::size_t j) { std::memcpy(rows + j * row, held, row); });
  };
  for_each_array(*this, [&permute_array](auto& a) { permute_array(a, 1); });
  for_each_strided(*this, permute_array);
}

void ParticleStore::compact(const std::vector<std::uint8_t>& keep) {
  // the particles before the first that goes stay where they are
  const auto first_gone =
      static_cast<std::size_t>(std::find(keep.begin(), keep.end(), 0) - keep.begin());
  for (std::size_t k = first_gone; k < keep.size(); ++k) {
    if (keep[k]) continue;
    if (walls() > 0 && wall_block[k] != SpringPool::no_block)
      wall_springs.clear_and_give_back(wall_block[k]);
    if (deck_slots() > 0 && deck_block[k] != SpringPool::no_block)
      deck_springs.clear_and_give_back(deck_block[k]);
  }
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
  // size bytes from data, or zeros where there is none (a spring block the particle does not hold)
  auto put = [&bytes](const void* data, std::size_t size) {
    const std::size_t at = bytes.size();
    bytes.resize(at + size, std::byte{0});
    if (data) std::memcpy(bytes.data() + at, data, size);
  };
  for_each_packed_array(
      *this, [&](auto& a) { put(&a[i], sizeof(a[i])); },
      [&](auto&, auto value) { put(&value, sizeof(value)); });
  if (walls() > 0) {
    const std::uint32_t block = wall_block[i];
    put(block != SpringPool::no_block ? wall_springs.springs(block) : nullptr,
        3 * walls() * sizeof(double));
  }
  if (const std::size_t slots = deck_slots(); slots > 0) {
    const std::uint32_t block = deck_block[i];
    const bool held = block != SpringPool::no_block;
    put(held ? deck_springs.keys(block) : nullptr, slots * sizeof(std::int32_t));
    put(held ? deck_springs.springs(block) : nullptr, 3 * slots * sizeof(double));
    put(&deck_held[i], sizeof(std::uint32_t));
  }
}

std::size_t ParticleStore::allocated_bytes() const {
  std::size_t bytes = 0;
  for_each_array(*this, [&](auto& a) { bytes += screendem::allocated_bytes(a); });
  for_each_strided(*this, [&](auto& a, std::size_t) { bytes += screendem::allocated_bytes(a); });
  return bytes + wall_springs.allocated_bytes() + deck_springs.allocated_bytes() +
         screendem::allocated_bytes(permute_seen, permute_walk, permute_row);
}

std::size_t ParticleStore::packed_size() const {
  std::size_t bytes = 0;
  for_each_packed_array(
      *this, [&](auto& a) { bytes += sizeof(a[0]); },
      [&](auto&, auto value) { bytes += sizeof(value); });
  return bytes + 3 * walls() * sizeof(double) +
         (deck_slots() > 0 ? deck_springs.block_bytes() + sizeof(std::uint32_t) : 0);
}

const std::byte* ParticleStore::unpack(const std::byte* bytes) {
  const std::size_t k = size();
  resize(k + 1);
  for_each_packed_array(
      *this,
      [&](auto& a) {
        std::memcpy(&a[k], bytes, sizeof(a[k]));
        bytes += sizeof(a[k]);
      },
      [&](auto&, auto value) { bytes += sizeof(value); });
  if (const std::size_t size = 3 * walls() * sizeof(double); size > 0) {
    // a particle whose springs are not all zero bits takes a block (one touching a wall with a
    // zero spring takes a fresh one, all zeros, at its next contact: the same values)
    if (std::any_of(bytes, bytes + size, [](std::byte b) { return b != std::byte{0}; })) {
      const std::uint32_t block = wall_block[k] = wall_springs.take();
      std::memcpy(wall_springs.springs(block), bytes, size);
    }
    bytes += size;
  }
  if (const std::size_t slots = deck_slots(); slots > 0) {
    const std::byte* keys = bytes;
    const std::byte* springs = keys + slots * sizeof(std::int32_t);
    bytes += deck_springs.block_bytes();
    std::memcpy(&deck_held[k], bytes, sizeof(std::uint32_t));
    bytes += sizeof(std::uint32_t);
    if (deck_held[k] != 0) {  // a particle that touches the deck (it holds a contact)
      const std::uint32_t block = deck_block[k] = deck_springs.take();
      std::memcpy(deck_springs.keys(block), keys, slots * sizeof(std::int32_t));
      std::memcpy(deck_springs.springs(block), springs, 3 * slots * sizeof(double));
    }
  }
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
