// Several ranks: the slabs along x, balanced by cell costs with METIS or a prefix split, and
// re-balanced at rebuilds when the imbalance exceeds the tolerance.

#include <fmt/format.h>

#include <algorithm>

#include "solver/simulation.hpp"

namespace screendem {

void Simulation::set_up_decomposition(double cutoff) {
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
  split_ = partition(cost, comm_.size());
  // a periodic x: the first and the last slab are neighbours (the slabs still start at the box's
  // lower x face, and the particles are wrapped into the box before they migrate)
  const std::optional<std::array<double, 2>> periodic_x =
      scene_.periodic[0]
          ? std::optional(std::array{scene_.domain_lower.x(), scene_.domain_upper.x()})
          : std::nullopt;
  decomposition_.emplace(slabs_of(split_, first_cell_x_, cell_width_), cutoff + clump_reach_, comm_,
                         periodic_x);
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
  comm_.sum(cost);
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

CellSplit Simulation::partition(const std::vector<std::int64_t>& cost, int ranks) const {
  return scene_.parallel.metis ? metis_partition(cost, halo_traffic(cost), ranks, min_cells_)
                               : prefix_partition(cost, ranks, min_cells_);
}

void Simulation::rebalance() {
  if (step_ - last_rebalance_ < scene_.parallel.rebalance_interval) return;
  last_rebalance_ = step_;
  const std::vector<std::int64_t> cost = cell_costs();
  if (imbalance(cost, split_) <= scene_.parallel.imbalance_tolerance) return;
  const CellSplit split = partition(cost, decomposition_->ranks());
  if (imbalance(cost, split) >= imbalance(cost, split_)) return;  // no better
  split_ = split;
  decomposition_->set_slabs(slabs_of(split_, first_cell_x_, cell_width_));
  ++repartitions_;
}

}  // namespace screendem
