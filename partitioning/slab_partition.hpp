#pragma once
// The deck cut into P contiguous slabs along x (DESIGN.md §3): thin cells along x carry a measured
// cost; a partitioner groups them into P runs of cells, each at least `min_cells` wide (one
// interaction cutoff). Two partitioners: the exact 1-D prefix-sum split (the reference) and METIS
// on the weighted chain of cells with contiguous parts.

#include <cstdint>
#include <string>
#include <vector>

namespace screendem {

// Slab r owns lower_x[r] <= x < lower_x[r+1] (the first slab from -infinity, the last to
// +infinity).
struct Slabs {
  std::vector<double> lower_x;  // P + 1 values, the ends infinite
  int rank_of(double x) const;
  int count() const { return static_cast<int>(lower_x.size()) - 1; }
};

// first[r] = index of slab r's first cell; first[P] = the number of cells.
using CellSplit = std::vector<int>;

// The split with the smallest largest part (exact, by bisection over the bottleneck with a greedy
// test). Throws std::invalid_argument when P slabs of min_cells do not fit.
CellSplit prefix_partition(const std::vector<std::int64_t>& cost, int parts, int min_cells);

// METIS_PartGraphKway on the chain of cells (vertex weight: cost, edge weight: halo traffic between
// neighbouring cells) with METIS_OPTION_CONTIG, parts renumbered along x; a part narrower than
// min_cells falls back to the prefix split. Throws std::invalid_argument as prefix_partition.
CellSplit metis_partition(const std::vector<std::int64_t>& cost,
                          const std::vector<std::int64_t>& halo_traffic, int parts, int min_cells);

// The largest part's cost over the mean part's cost.
double imbalance(const std::vector<std::int64_t>& cost, const CellSplit& split);

// Slab bounds from a split of cells of width `cell_width` starting at `first_x`.
Slabs slabs_of(const CellSplit& split, double first_x, double cell_width);

}  // namespace screendem
