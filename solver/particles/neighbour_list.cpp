#include "solver/particles/neighbour_list.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace screendem {

NeighbourSearch::NeighbourSearch(CellBox box, double skin, double max_radius, double reach)
    : box_(box), skin_(skin), margin_(reach + skin) {
  const double cutoff = 2.0 * max_radius + margin_;
  for (int a = 0; a < 3; ++a) {
    const double length = box_.length(a);
    cells_[a] = std::max(1, static_cast<int>(std::floor(length / cutoff)));
    cells_[a] = std::min(cells_[a], 1 << 10);
    inv_cell_size_[a] = cells_[a] / length;
    inv_length_[a] = box_.periodic[a] ? 1.0 / length : 0.0;
  }
}

namespace {

// The counting sorts here keep no cursor per bucket (one per cell cost as much again as the
// cells' starts, which on a screen outnumbered the particles by four). Before: bound[b + 1] is the
// end of bucket b (the counts summed); each item is placed at --bound[its bucket + 1], last item
// first, so that a bucket keeps the items' order; bound[b + 1] then is where bucket b starts.
// After: bound[b] is, and bound.back() the total.
template <class Bounds>
void shift_to_starts(Bounds& bound, std::uint32_t total) {
  std::shift_left(bound.begin(), bound.end(), 1);
  bound.back() = total;
}

}  // namespace

std::array<int, 3> NeighbourSearch::cell_of(double x, double y, double z) const {
  const double p[3] = {x, y, z};
  std::array<int, 3> c;
  for (int a = 0; a < 3; ++a) {
    const int k = static_cast<int>(std::floor((p[a] - box_.lower[a]) * inv_cell_size_[a]));
    c[a] = std::clamp(k, 0, cells_[a] - 1);
  }
  return c;
}

void NeighbourSearch::wrap_periodic(ParticleStore& p) const {
  HotVector<double>* coordinate[3] = {&p.x, &p.y, &p.z};
  for (int a = 0; a < 3; ++a) {
    if (!box_.periodic[a]) continue;
    const double lower = box_.lower[a], length = box_.length(a);
    // a clump's members move with their body, which the simulation wraps (all members alike)
    auto& values = *coordinate[a];
    for (std::size_t i = 0; i < values.size(); ++i)
      if (p.body_of(i) == 0) values[i] -= length * std::floor((values[i] - lower) / length);
  }
}

void NeighbourSearch::bucket_by_cell(const ParticleStore& p, std::vector<std::uint32_t>& members) {
  const std::size_t n = p.size();
  cell_of_particle_.resize(n);
  // the layers along z that hold particles (all of them on a periodic z): the cells above and
  // below are empty, and a screen's box is mostly those (its bed fills 5 of 22 layers)
  int z_low = cells_[2], z_high = -1;
  for (std::size_t i = 0; i < n; ++i) {
    const int cz = cell_of(p.x[i], p.y[i], p.z[i])[2];
    z_low = std::min(z_low, cz), z_high = std::max(z_high, cz);
  }
  if (box_.periodic[2] || n == 0) z_low = 0, z_high = cells_[2] - 1;
  z_first_ = z_low, z_layers_ = z_high - z_low + 1;
  const std::size_t cells = static_cast<std::size_t>(cells_[0]) * cells_[1] * z_layers_;
  // room for the cells in use, given back when those are fewer than half of it (the first
  // particles a feed drops span more layers than the bed they settle into): one reallocation then,
  // none while the layers in use stay within a factor of two
  if (cell_start_.capacity() > 2 * (cells + 1)) std::vector<std::uint32_t>().swap(cell_start_);
  reserve_with_slack(cell_start_, cells + 1);
  cell_start_.assign(cells + 1, 0u);
  for (std::size_t i = 0; i < n; ++i) {
    const auto [cx, cy, cz] = cell_of(p.x[i], p.y[i], p.z[i]);
    cell_of_particle_[i] = cell_index(cx, cy, cz);
    ++cell_start_[cell_of_particle_[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  members.resize(n);
  // counting sort, stable: within a cell the previous order is kept
  for (std::size_t i = n; i-- > 0;)
    members[--cell_start_[cell_of_particle_[i] + 1]] = static_cast<std::uint32_t>(i);
  shift_to_starts(cell_start_, static_cast<std::uint32_t>(n));
}

void NeighbourSearch::sort_by_cell(ParticleStore& p) {
  bucket_by_cell(p, order_);
  p.permute(order_);
}

void NeighbourSearch::build_half_stencil(int cx, int cy, int cz) {
  stencil_.clear();
  const int c[3] = {cx, cy, cz};
  for (int dz = -1; dz <= 1; ++dz)
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        const int d[3] = {dx, dy, dz};
        int k[3];
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          k[a] = c[a] + d[a];
          if (k[a] < 0 || k[a] >= cells_[a]) {
            if (!box_.periodic[a]) inside = false;
            k[a] = (k[a] + cells_[a]) % cells_[a];
          }
        }
        // a layer outside those in use holds no particle
        inside &= k[2] >= z_first_ && k[2] < z_first_ + z_layers_;
        if (!inside) continue;
        stencil_.push_back(cell_index(k[0], k[1], k[2]));
      }
  // fewer than three cells along a periodic axis: the same cell appears twice
  std::sort(stencil_.begin(), stencil_.end());
  stencil_.erase(std::unique(stencil_.begin(), stencil_.end()), stencil_.end());
  // half of it: a pair of neighbour cells is visited from the lower index only (neighbourhood is
  // symmetric, so this holds across periodic faces too), the own cell from each member on
  const std::uint32_t own = cell_index(cx, cy, cz);
  stencil_.erase(stencil_.begin(), std::lower_bound(stencil_.begin(), stencil_.end(), own));
  // the members of consecutive cells (the cells along z, which runs fastest) are one run; the
  // first run begins with the own cell
  runs_.clear();
  for (std::size_t k = 0; k < stencil_.size(); ++k) {
    const std::uint32_t begin = cell_start_[stencil_[k]];
    while (k + 1 < stencil_.size() && stencil_[k + 1] == stencil_[k] + 1) ++k;
    const std::uint32_t end = cell_start_[stencil_[k] + 1];
    if (end > begin || runs_.empty()) runs_.push_back({begin, end});
  }
}

void NeighbourSearch::rebuild(ParticleStore& p, NeighbourList& list) {
  prepare(p);
  build(p, list);
}

void NeighbourSearch::prepare(ParticleStore& p) {
  wrap_periodic(p);
  sort_by_cell(p);
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    p.ref_x[i] = p.x[i];
    p.ref_y[i] = p.y[i];
    p.ref_z[i] = p.z[i];
    p.refresh_view_geometry(i);  // wrapped positions
  }
}

template <bool PeriodicX, bool PeriodicY, bool PeriodicZ>
std::uint32_t NeighbourSearch::find_near(const ParticleStore& p, std::uint32_t m) {
  // every member of the half stencil's runs after m tested without a branch (a branch on each
  // member's distance was mispredicted often: the list build took a third longer), the near ones
  // kept in candidates_[0, found); the minimum image only on the periodic axes (elsewhere it
  // subtracts 0: the same numbers). The test is symmetric in the two particles to the bit (a
  // swap negates dx, dy, dz exactly), so that a pair is near from either side or neither.
  const double il[3] = {inv_length_[0], inv_length_[1], inv_length_[2]};
  const double len[3] = {box_.length(0), box_.length(1), box_.length(2)};
  const std::uint32_t* __restrict members = members_.data();
  const std::uint32_t i = members[m];
  const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
  // (bodies only in scenes with clumps; body 0, a free sphere, never reads them)
  const std::int32_t* __restrict bodies = p.body.data();
  const std::int32_t body = p.body_of(i);
  std::uint32_t* __restrict candidates = candidates_.data();
  std::uint32_t found = 0;
  for (std::size_t r = 0; r < runs_.size(); ++r) {
    const std::uint32_t begin = r == 0 ? m + 1 : runs_[r].first, end = runs_[r].second;
    for (std::uint32_t k = begin; k < end; ++k) {
      const std::uint32_t j = members[k];
      double dx = xi - p.x[j], dy = yi - p.y[j], dz = zi - p.z[j];
      if constexpr (PeriodicX) dx -= len[0] * std::nearbyint(dx * il[0]);
      if constexpr (PeriodicY) dy -= len[1] * std::nearbyint(dy * il[1]);
      if constexpr (PeriodicZ) dz -= len[2] * std::nearbyint(dz * il[2]);
      const double reach = ri + p.radius[j] + margin_;
      // not a member of its own clump (no contacts inside a clump)
      const bool other = body == 0 || body != bodies[j];
      candidates[found] = j;
      found += other & (dx * dx + dy * dy + dz * dz < reach * reach);
    }
  }
  return found;
}

void NeighbourSearch::find_pairs(const ParticleStore& p, NeighbourList& list) {
  using Finder = std::uint32_t (NeighbourSearch::*)(const ParticleStore&, std::uint32_t);
  static constexpr Finder finders[8] = {&NeighbourSearch::find_near<false, false, false>,
                                        &NeighbourSearch::find_near<false, false, true>,
                                        &NeighbourSearch::find_near<false, true, false>,
                                        &NeighbourSearch::find_near<false, true, true>,
                                        &NeighbourSearch::find_near<true, false, false>,
                                        &NeighbourSearch::find_near<true, false, true>,
                                        &NeighbourSearch::find_near<true, true, false>,
                                        &NeighbourSearch::find_near<true, true, true>};
  const Finder near_of = finders[4 * box_.periodic[0] + 2 * box_.periodic[1] + box_.periodic[2]];
  const std::size_t n = p.size();
  const auto first_owned = static_cast<std::uint32_t>(p.first_owned);
  // the pairs (a, b) go into the pair column, which the pairs' numbers overwrite after: no scratch
  // of their own. The partners b found from members_[m] = a are pair[pairs_from_[m] ..
  // pairs_from_[m + 1]); each owned particle's partners counted into offset[i + 1]
  list.offset.assign(n + 1, 0u);
  list.pair.clear();
  pairs_from_.resize(members_.size() + 1);
  for (std::uint32_t c = 0; c + 1 < cell_start_.size(); ++c) {
    if (cell_start_[c] == cell_start_[c + 1]) continue;
    const int cz = z_first_ + static_cast<int>(c) % z_layers_,
              cy = (static_cast<int>(c) / z_layers_) % cells_[1],
              cx = static_cast<int>(c) / (z_layers_ * cells_[1]);
    build_half_stencil(cx, cy, cz);
    std::uint32_t members = 0;
    for (const auto& [begin, end] : runs_) members += end - begin;
    if (candidates_.size() < members) candidates_.resize(members);
    for (std::uint32_t m = cell_start_[c]; m < cell_start_[c + 1]; ++m) {
      const std::uint32_t found = (this->*near_of)(p, m);
      const std::uint32_t a = members_[m];
      const bool a_owned = a >= first_owned;
      pairs_from_[m] = static_cast<std::uint32_t>(list.pair.size());
      // a pair takes one or two entries, so the pairs fit where the entries will
      reserve_with_slack(list.pair, list.pair.size() + found);
      for (std::uint32_t k = 0; k < found; ++k) {
        const std::uint32_t b = candidates_[k];
        const bool b_owned = b >= first_owned;
        if (!a_owned && !b_owned) continue;  // between two ghosts: no row lists it
        list.pair.push_back(b);
        list.offset[a + 1] += a_owned;
        list.offset[b + 1] += b_owned;
      }
    }
  }
  pairs_from_[members_.size()] = static_cast<std::uint32_t>(list.pair.size());
  for (std::size_t i = 1; i <= n; ++i) list.offset[i] += list.offset[i - 1];
  // each pair into both rows (an owned particle's), then each row in ascending partner id
  const std::size_t entries = list.offset[n];
  reserve_with_slack(list.partner, entries);
  list.partner.resize(entries);
  for (std::size_t m = members_.size(); m-- > 0;) {
    const std::uint32_t a = members_[m];
    for (std::uint32_t k = pairs_from_[m + 1]; k-- > pairs_from_[m];) {
      const std::uint32_t b = list.pair[k];
      if (a >= first_owned) list.partner[--list.offset[a + 1]] = b;
      if (b >= first_owned) list.partner[--list.offset[b + 1]] = a;
    }
  }
  shift_to_starts(list.offset, static_cast<std::uint32_t>(entries));
  for (std::uint32_t i = first_owned; i < n; ++i) {
    const std::uint32_t begin = list.offset[i], end = list.offset[i + 1];
    by_id_.resize(end - begin);
    for (std::uint32_t e = begin; e < end; ++e)
      by_id_[e - begin] = {p.id[list.partner[e]], list.partner[e]};
    std::sort(by_id_.begin(), by_id_.end());
    for (std::uint32_t e = begin; e < end; ++e) list.partner[e] = by_id_[e - begin].second;
  }
}

void NeighbourSearch::build(ParticleStore& p, NeighbourList& list) {
  const std::size_t n = p.size();
  const auto first_owned = static_cast<std::uint32_t>(p.first_owned);
  // every particle, ghosts included, bucketed by cell (the store itself is not reordered here)
  bucket_by_cell(p, members_);
  find_pairs(p, list);
  // each pair numbered from the entry that sets it, in list order, and the number given to the
  // partner's entry: the partner's list runs in ascending id too, so a binary search finds i in it
  reserve_with_slack(list.pair, list.entries());
  list.pair.resize(list.entries());
  const std::uint32_t* partner = list.partner.data();
  std::uint32_t pairs = 0;
  for (std::uint32_t i = first_owned; i < n; ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
      const std::uint32_t j = partner[e];
      if (!sets_pair(i, j, first_owned)) continue;  // numbered from j's row
      list.pair[e] = pairs;
      if (j >= first_owned) {
        const std::uint32_t* begin = partner + list.offset[j];
        const std::uint32_t* end = partner + list.offset[j + 1];
        const std::uint32_t* found = std::lower_bound(
            begin, end, p.id[i], [&p](std::uint32_t k, GlobalId id) { return p.id[k] < id; });
        if (found == end || *found != i)
          throw std::logic_error("neighbour list: a pair is listed on one side only");
        list.pair[static_cast<std::size_t>(found - partner)] = pairs;
      }
      ++pairs;
    }
  // room for the springs where the list keeps them (their values are left to the history's
  // import), and the discarded one
  const std::size_t springs = list.kept.springs ? pairs + std::size_t{1} : 0;
  for (auto* v : {&list.shear_x, &list.shear_y, &list.shear_z}) {
    reserve_with_slack(*v, springs);
    v->resize(springs);
  }
  reserve_with_slack(list.bridged, list.kept.bridges ? list.entries() : 0);
  list.bridged.assign(list.kept.bridges ? list.entries() : 0, 0);
}

}  // namespace screendem
