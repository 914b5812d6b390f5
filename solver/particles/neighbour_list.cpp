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
  cell_start_.resize(static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2] + 1);
}

std::uint32_t NeighbourSearch::cell_of(double x, double y, double z) const {
  const double p[3] = {x, y, z};
  int c[3];
  for (int a = 0; a < 3; ++a) {
    const int k = static_cast<int>(std::floor((p[a] - box_.lower[a]) * inv_cell_size_[a]));
    c[a] = std::clamp(k, 0, cells_[a] - 1);
  }
  return cell_index(c[0], c[1], c[2]);
}

void NeighbourSearch::wrap_periodic(ParticleStore& p) const {
  HotVector<double>* coordinate[3] = {&p.x, &p.y, &p.z};
  for (int a = 0; a < 3; ++a) {
    if (!box_.periodic[a]) continue;
    const double lower = box_.lower[a], length = box_.length(a);
    // a clump's members move with their body, which the simulation wraps (all members alike)
    auto& values = *coordinate[a];
    for (std::size_t i = 0; i < values.size(); ++i)
      if (p.body[i] == 0) values[i] -= length * std::floor((values[i] - lower) / length);
  }
}

void NeighbourSearch::bucket_by_cell(const ParticleStore& p, std::vector<std::uint32_t>& members) {
  const std::size_t n = p.size();
  cell_of_particle_.resize(n);
  std::fill(cell_start_.begin(), cell_start_.end(), 0u);
  for (std::size_t i = 0; i < n; ++i) {
    cell_of_particle_[i] = cell_of(p.x[i], p.y[i], p.z[i]);
    ++cell_start_[cell_of_particle_[i] + 1];
  }
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  members.resize(n);
  // counting sort, stable: within a cell the previous order is kept
  thread_local std::vector<std::uint32_t> fill;
  fill.assign(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i)
    members[fill[cell_of_particle_[i]]++] = static_cast<std::uint32_t>(i);
}

void NeighbourSearch::sort_by_cell(ParticleStore& p) {
  bucket_by_cell(p, order_);
  p.permute(order_);
}

void NeighbourSearch::build_stencil(int cx, int cy, int cz) {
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
        if (!inside) continue;
        stencil_.push_back(cell_index(k[0], k[1], k[2]));
      }
  // fewer than three cells along a periodic axis: the same cell appears twice
  std::sort(stencil_.begin(), stencil_.end());
  stencil_.erase(std::unique(stencil_.begin(), stencil_.end()), stencil_.end());
  // the members of consecutive cells (the cells along z, which runs fastest) are one run
  runs_.clear();
  std::uint32_t members = 0;
  for (std::size_t k = 0; k < stencil_.size(); ++k) {
    const std::uint32_t begin = cell_start_[stencil_[k]];
    while (k + 1 < stencil_.size() && stencil_[k + 1] == stencil_[k] + 1) ++k;
    const std::uint32_t end = cell_start_[stencil_[k] + 1];
    if (end > begin) runs_.push_back({begin, end});
    members += end - begin;
  }
  if (candidates_.size() < members) candidates_.resize(members);
}

void NeighbourSearch::rebuild(ParticleStore& p, NeighbourList& list,
                              PairDamping damping_per_sqrt_mass) {
  prepare(p);
  build(p, list, damping_per_sqrt_mass);
}

void NeighbourSearch::prepare(ParticleStore& p) {
  wrap_periodic(p);
  sort_by_cell(p);
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    p.ref_x[i] = p.x[i];
    p.ref_y[i] = p.y[i];
    p.ref_z[i] = p.z[i];
    p.refresh_view(i);  // wrapped positions
  }
}

template <bool PeriodicX, bool PeriodicY, bool PeriodicZ>
std::uint32_t NeighbourSearch::find_near(const ParticleStore& p, std::uint32_t i) {
  // every member of the stencil's runs tested without a branch (a branch on each member's
  // distance was mispredicted often: the list build took a third longer), the near ones kept in
  // candidates_[0, found); the minimum image only on the periodic axes (elsewhere it subtracts 0:
  // the same numbers)
  const double il[3] = {inv_length_[0], inv_length_[1], inv_length_[2]};
  const double len[3] = {box_.length(0), box_.length(1), box_.length(2)};
  const double xi = p.x[i], yi = p.y[i], zi = p.z[i], ri = p.radius[i];
  const std::int32_t body = p.body[i];
  const std::uint32_t* __restrict members = members_.data();
  std::uint32_t* __restrict candidates = candidates_.data();
  std::uint32_t found = 0;
  for (const auto& [begin, end] : runs_)
    for (std::uint32_t m = begin; m < end; ++m) {
      const std::uint32_t j = members[m];
      double dx = xi - p.x[j], dy = yi - p.y[j], dz = zi - p.z[j];
      if constexpr (PeriodicX) dx -= len[0] * std::nearbyint(dx * il[0]);
      if constexpr (PeriodicY) dy -= len[1] * std::nearbyint(dy * il[1]);
      if constexpr (PeriodicZ) dz -= len[2] * std::nearbyint(dz * il[2]);
      const double reach = ri + p.radius[j] + margin_;
      // not itself, nor a member of its own clump (no contacts inside a clump)
      const bool other = (j != i) & ((body == 0) | (body != p.body[j]));
      candidates[found] = j;
      found += other & (dx * dx + dy * dy + dz * dz < reach * reach);
    }
  return found;
}

void NeighbourSearch::build(ParticleStore& p, NeighbourList& list,
                            PairDamping damping_per_sqrt_mass) {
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
  // every particle, ghosts included, bucketed by cell (the store itself is not reordered here)
  bucket_by_cell(p, members_);

  list.offset.assign(n + 1, 0u);
  list.owner.clear();
  list.partner.clear();
  list.damping.clear();
  int last_cell = -1;
  for (auto i = static_cast<std::uint32_t>(p.first_owned); i < n; ++i) {
    const int cell = static_cast<int>(cell_of_particle_[i]);
    if (cell != last_cell) {
      const int cz = cell % cells_[2], cy = (cell / cells_[2]) % cells_[1],
                cx = cell / (cells_[2] * cells_[1]);
      build_stencil(cx, cy, cz);
      last_cell = cell;
    }
    const std::uint32_t found = (this->*near_of)(p, i);
    // in ascending partner id
    by_id_.resize(found);
    for (std::uint32_t k = 0; k < found; ++k) by_id_[k] = {p.id[candidates_[k]], candidates_[k]};
    std::sort(by_id_.begin(), by_id_.end());
    const std::size_t needed = list.partner.size() + found;
    for (auto* v : {&list.owner, &list.partner}) reserve_with_slack(*v, needed);
    reserve_with_slack(list.damping, needed);
    for (const auto& [id, j] : by_id_) {
      list.owner.push_back(i);
      list.partner.push_back(j);
      // a clump's members meet others with the whole clump's mass (0: not set, a free sphere's own)
      const double mi = p.contact_mass[i] > 0 ? p.contact_mass[i] : p.mass[i];
      const double mj = p.contact_mass[j] > 0 ? p.contact_mass[j] : p.mass[j];
      const double reduced_mass = mi * mj / (mi + mj);
      list.damping.push_back(damping_per_sqrt_mass.between(p.material[i], p.material[j]) *
                             std::sqrt(reduced_mass));
    }
    list.offset[i + 1] = static_cast<std::uint32_t>(list.partner.size());
  }
  // the mirrors: the partner's list runs in ascending id too, so a binary search finds i in it
  reserve_with_slack(list.mirror, list.entries());
  list.mirror.resize(list.entries());
  const std::uint32_t* partner = list.partner.data();
  for (auto i = static_cast<std::uint32_t>(p.first_owned); i < n; ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
      const std::uint32_t j = partner[e];
      if (j < p.first_owned) {
        list.mirror[e] = NeighbourList::no_mirror;
        continue;
      }
      const std::uint32_t* begin = partner + list.offset[j];
      const std::uint32_t* end = partner + list.offset[j + 1];
      const std::uint32_t* found = std::lower_bound(
          begin, end, p.id[i], [&p](std::uint32_t k, GlobalId id) { return p.id[k] < id; });
      if (found == end || *found != i)
        throw std::logic_error("neighbour list: a pair is listed on one side only");
      list.mirror[e] = static_cast<std::uint32_t>(found - partner);
    }
  const std::size_t springs = list.kept.springs ? list.entries() : 0;
  for (auto* v : {&list.shear_x, &list.shear_y, &list.shear_z}) {
    reserve_with_slack(*v, springs);
    v->resize(springs);
  }
  reserve_with_slack(list.bridged, list.kept.bridges ? list.entries() : 0);
  list.bridged.assign(list.kept.bridges ? list.entries() : 0, 0);
}

}  // namespace screendem
