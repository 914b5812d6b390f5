// remove_from_list: the list without the particles that left, in place (neighbour_list.hpp).

#include <algorithm>

#include "solver/particles/neighbour_list.hpp"

namespace screendem {

void remove_from_list(NeighbourList& list, const std::vector<std::uint8_t>& keep,
                      std::vector<std::uint32_t>& new_index) {
  const std::size_t n = keep.size();
  new_index.resize(n);
  std::uint32_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    new_index[i] = kept;
    kept += keep[i];
  }
  // The entries before the first that goes stay where they are. It is in the row of the first
  // particle that goes, or earlier: an entry of an earlier row whose partner goes, which is the
  // mirror of one of the partner's entries (a ghost has no row to find its partners by, but the
  // ghosts come first: when one goes, every row may change).
  constexpr std::uint32_t gone = NeighbourList::no_mirror;
  const auto first_gone =
      static_cast<std::size_t>(std::find(keep.begin(), keep.end(), 0) - keep.begin());
  std::uint32_t first_changed = list.offset[first_gone];
  for (std::size_t i = first_gone; i < n; ++i)
    if (!keep[i])
      for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
        if (list.mirror[e] != NeighbourList::no_mirror)
          first_changed = std::min(first_changed, list.mirror[e]);
  const std::size_t first_row =
      first_changed < list.offset[first_gone] ? list.owner[first_changed] : first_gone;
  const std::uint32_t start = list.offset[first_row];
  // from start on, each entry's new place, held in owner[] meanwhile (owners are rebuilt from the
  // ranges below; an entry goes where either side left), and the new ranges (offset[i + 1] read
  // before a new range start can overwrite it)
  std::uint32_t out = start, begin = start;
  for (std::size_t i = first_row; i < n; ++i) {
    const std::uint32_t end = list.offset[i + 1];
    if (keep[i]) list.offset[new_index[i]] = out;
    for (std::uint32_t e = begin; e < end; ++e)
      list.owner[e] = keep[i] && keep[list.partner[e]] ? out++ : gone;
    begin = end;
  }
  const std::size_t entries = list.entries();
  const bool springs = list.shear_x.size() == entries;
  const bool bridges = list.bridged.size() == entries;
  // as a rebuild carries a spring over: without history it comes back +0
  const auto carry_spring = [&](std::uint32_t from, std::uint32_t to) {
    const bool carried = holds_history(list.shear_x[from], list.shear_y[from], list.shear_z[from],
                                       bridges ? list.bridged[from] : std::uint8_t{0});
    list.shear_x[to] = carried ? list.shear_x[from] : 0.0;
    list.shear_y[to] = carried ? list.shear_y[from] : 0.0;
    list.shear_z[to] = carried ? list.shear_z[from] : 0.0;
  };
  // the mirrors by the new places (a kept entry's mirror is kept: the same two particles); before
  // start, only the indices change
  for (std::uint32_t e = 0; e < start; ++e) {
    if (list.mirror[e] != NeighbourList::no_mirror && list.mirror[e] >= start)
      list.mirror[e] = list.owner[list.mirror[e]];
    list.partner[e] = new_index[list.partner[e]];
    if (springs) carry_spring(e, e);
  }
  for (std::uint32_t e = start; e < entries; ++e)
    if (list.owner[e] != gone && list.mirror[e] != NeighbourList::no_mirror &&
        list.mirror[e] >= start)
      list.mirror[e] = list.owner[list.mirror[e]];
  for (std::uint32_t e = start; e < entries; ++e) {
    const std::uint32_t k = list.owner[e];
    if (k == gone) continue;
    list.partner[k] = new_index[list.partner[e]];
    list.mirror[k] = list.mirror[e];
    if (springs) carry_spring(e, k);
    if (bridges) list.bridged[k] = list.bridged[e];
  }
  list.offset[kept] = out;
  list.offset.resize(kept + 1);
  set_owners_from_offsets(list, first_row);  // the rows before it were all kept
  for (auto* v : {&list.owner, &list.partner, &list.mirror}) v->resize(out);
  if (springs)
    for (auto* v : {&list.shear_x, &list.shear_y, &list.shear_z}) v->resize(out);
  if (bridges) list.bridged.resize(out);
}

}  // namespace screendem
