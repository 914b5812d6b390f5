#include "partitioning/slab_partition.hpp"

#include <fmt/format.h>
#include <metis.h>

#include <algorithm>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace screendem {
namespace {

void require_fit(std::size_t cells, int parts, int min_cells) {
  if (parts < 1 || static_cast<std::size_t>(parts) * static_cast<std::size_t>(min_cells) > cells)
    throw std::invalid_argument(fmt::format(
        "{} ranks need {} slabs of at least one interaction cutoff ({} cells), but the deck has "
        "{} cells: use at most {} ranks",
        parts, parts, min_cells, cells, cells / static_cast<std::size_t>(std::max(1, min_cells))));
}

// Greedy: the fewest parts with at most `bottleneck` cost each and at least min_cells cells, or
// parts + 1 when it does not fit; fills split when it fits.
bool fits(const std::vector<std::int64_t>& cost, int parts, int min_cells, std::int64_t bottleneck,
          CellSplit* split) {
  const int n = static_cast<int>(cost.size());
  CellSplit s{0};
  int start = 0;
  for (int r = 0; r < parts; ++r) {
    const int remaining_parts = parts - r - 1;
    // the part must leave min_cells for each later part
    const int last_allowed = n - remaining_parts * min_cells;
    int end = start + min_cells;
    if (end > last_allowed) return false;
    std::int64_t load = 0;
    for (int c = start; c < end; ++c) load += cost[c];
    if (load > bottleneck) return false;
    if (remaining_parts == 0) {
      for (int c = end; c < n; ++c) load += cost[c];
      if (load > bottleneck) return false;
      end = n;
    } else {
      while (end < last_allowed && load + cost[end] <= bottleneck) load += cost[end++];
    }
    s.push_back(end);
    start = end;
  }
  if (split) *split = s;
  return true;
}

}  // namespace

int Slabs::rank_of(double x) const {
  // lower_x is sorted; the owner is the last slab whose lower bound is <= x
  const auto it = std::upper_bound(lower_x.begin() + 1, lower_x.end() - 1, x);
  return static_cast<int>(it - (lower_x.begin() + 1));
}

CellSplit prefix_partition(const std::vector<std::int64_t>& cost, int parts, int min_cells) {
  require_fit(cost.size(), parts, min_cells);
  std::int64_t lower = 0, upper = std::accumulate(cost.begin(), cost.end(), std::int64_t{0});
  for (std::int64_t c : cost) lower = std::max(lower, c - 1);
  while (upper - lower > 1) {
    const std::int64_t mid = lower + (upper - lower) / 2;
    (fits(cost, parts, min_cells, mid, nullptr) ? upper : lower) = mid;
  }
  CellSplit split;
  if (!fits(cost, parts, min_cells, upper, &split))
    throw std::logic_error("prefix partition: no split at the total cost");
  return split;
}

CellSplit metis_partition(const std::vector<std::int64_t>& cost,
                          const std::vector<std::int64_t>& halo_traffic, int parts, int min_cells) {
  require_fit(cost.size(), parts, min_cells);
  if (parts == 1) return {0, static_cast<int>(cost.size())};
  idx_t n = static_cast<idx_t>(cost.size()), constraints = 1, nparts = parts, objective = 0;
  std::vector<idx_t> xadj{0}, adjncy, adjwgt, vwgt(cost.size()), part(cost.size());
  for (idx_t c = 0; c < n; ++c) {
    vwgt[c] = static_cast<idx_t>(std::max<std::int64_t>(1, cost[c]));  // METIS wants > 0
    for (idx_t d : {c - 1, c + 1})
      if (d >= 0 && d < n) {
        adjncy.push_back(d);
        adjwgt.push_back(
            static_cast<idx_t>(std::max<std::int64_t>(1, halo_traffic[std::min(c, d)])));
      }
    xadj.push_back(static_cast<idx_t>(adjncy.size()));
  }
  idx_t options[METIS_NOPTIONS];
  METIS_SetDefaultOptions(options);
  options[METIS_OPTION_CONTIG] = 1;
  options[METIS_OPTION_SEED] = 1;
  if (METIS_PartGraphKway(&n, &constraints, xadj.data(), adjncy.data(), vwgt.data(), nullptr,
                          adjwgt.data(), &nparts, nullptr, nullptr, options, &objective,
                          part.data()) != METIS_OK)
    return prefix_partition(cost, parts, min_cells);
  // contiguous parts: renumber them in the order they appear along x
  CellSplit split{0};
  for (idx_t c = 1; c < n; ++c)
    if (part[c] != part[c - 1]) split.push_back(static_cast<int>(c));
  split.push_back(static_cast<int>(n));
  if (static_cast<int>(split.size()) != parts + 1) return prefix_partition(cost, parts, min_cells);
  for (int r = 0; r < parts; ++r)
    if (split[r + 1] - split[r] < min_cells) return prefix_partition(cost, parts, min_cells);
  return split;
}

double imbalance(const std::vector<std::int64_t>& cost, const CellSplit& split) {
  const int parts = static_cast<int>(split.size()) - 1;
  std::int64_t largest = 0, total = 0;
  for (int r = 0; r < parts; ++r) {
    std::int64_t load = 0;
    for (int c = split[r]; c < split[r + 1]; ++c) load += cost[c];
    largest = std::max(largest, load);
    total += load;
  }
  return total > 0 ? static_cast<double>(largest) * parts / static_cast<double>(total) : 1.0;
}

Slabs slabs_of(const CellSplit& split, double first_x, double cell_width) {
  Slabs s;
  const double inf = std::numeric_limits<double>::infinity();
  s.lower_x.push_back(-inf);
  for (std::size_t r = 1; r + 1 < split.size(); ++r)
    s.lower_x.push_back(first_x + split[r] * cell_width);
  s.lower_x.push_back(inf);
  return s;
}

}  // namespace screendem
