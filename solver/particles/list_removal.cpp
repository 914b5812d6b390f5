// remove_from_list: the list without the particles that left, in place (neighbour_list.hpp).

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
  // each entry's new place, held in owner[] meanwhile (owners are rebuilt from the ranges below;
  // an entry goes where either side left), and the new ranges (offset[i + 1] read before a new
  // range start can overwrite it)
  constexpr std::uint32_t gone = NeighbourList::no_mirror;
  std::uint32_t out = 0, begin = list.offset[0];
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t end = list.offset[i + 1];
    if (keep[i]) list.offset[new_index[i]] = out;
    for (std::uint32_t e = begin; e < end; ++e)
      list.owner[e] = keep[i] && keep[list.partner[e]] ? out++ : gone;
    begin = end;
  }
  // the mirrors by the new places (a kept entry's mirror is kept: the same two particles)
  for (std::uint32_t e = 0; e < list.entries(); ++e)
    if (list.owner[e] != gone && list.mirror[e] != NeighbourList::no_mirror)
      list.mirror[e] = list.owner[list.mirror[e]];
  const bool springs = list.shear_x.size() == list.entries();
  const bool bridges = list.bridged.size() == list.entries();
  for (std::uint32_t e = 0; e < list.entries(); ++e) {
    const std::uint32_t k = list.owner[e];
    if (k == gone) continue;
    list.partner[k] = new_index[list.partner[e]];
    list.mirror[k] = list.mirror[e];
    list.damping[k] = list.damping[e];
    if (springs) {
      // as a rebuild carries it over: without history it comes back +0
      const bool carried = holds_history(list.shear_x[e], list.shear_y[e], list.shear_z[e],
                                         bridges ? list.bridged[e] : std::uint8_t{0});
      list.shear_x[k] = carried ? list.shear_x[e] : 0.0;
      list.shear_y[k] = carried ? list.shear_y[e] : 0.0;
      list.shear_z[k] = carried ? list.shear_z[e] : 0.0;
    }
    if (bridges) list.bridged[k] = list.bridged[e];
  }
  list.offset[kept] = out;
  list.offset.resize(kept + 1);
  for (std::uint32_t i = 0; i < kept; ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) list.owner[e] = i;
  for (auto* v : {&list.owner, &list.partner, &list.mirror}) v->resize(out);
  list.damping.resize(out);
  if (springs)
    for (auto* v : {&list.shear_x, &list.shear_y, &list.shear_z}) v->resize(out);
  if (bridges) list.bridged.resize(out);
}

}  // namespace screendem
