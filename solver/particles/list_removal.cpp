// remove_from_list: the list without the particles that left, in place (neighbour_list.hpp).

#include "solver/particles/neighbour_list.hpp"

namespace screendem {

void remove_from_list(NeighbourList& list, const std::vector<std::uint8_t>& keep,
                      std::uint32_t first_owned, std::vector<std::uint32_t>& new_index) {
  const std::size_t n = keep.size();
  new_index.resize(n);
  std::uint32_t kept = 0;
  for (std::size_t i = 0; i < n; ++i) {
    new_index[i] = kept;
    kept += keep[i];
  }
  const std::size_t entries = list.entries();
  const bool springs = list.keeps_springs();
  const bool bridges = list.bridged.size() == entries;
  // pair `from`'s spring moves to `to` (to <= from: the pairs keep their order), as a rebuild
  // carries a spring over: without history it comes back +0
  const auto carry_spring = [&](std::uint32_t from, std::uint32_t to, std::uint8_t bridged) {
    const bool carried =
        holds_history(list.shear_x[from], list.shear_y[from], list.shear_z[from], bridged);
    list.shear_x[to] = carried ? list.shear_x[from] : 0.0;
    list.shear_y[to] = carried ? list.shear_y[from] : 0.0;
    list.shear_z[to] = carried ? list.shear_z[from] : 0.0;
  };
  // One pass in storage order: each kept entry moves to its new place `out` (out <= e, so nothing
  // unread is overwritten) and its partner takes its new index. A pair's two entries go or stay
  // together (the same two particles). The pairs are renumbered in the same pass: the entry that
  // sets a pair (sets_pair) comes first and numbers it; the later one, of a particle after its
  // partner, finds the number in the partner's row, moved already.
  // The new ranges: offset[i + 1] is read before a new range start can overwrite it.
  std::uint32_t out = 0, begin = list.offset[0], pairs = 0;
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t end = list.offset[i + 1];
    if (keep[i]) list.offset[new_index[i]] = out;
    for (std::uint32_t e = begin; e < end; ++e) {
      const std::uint32_t j = list.partner[e];
      if (!keep[i] || !keep[j]) continue;
      if (sets_pair(i, j, first_owned)) {
        if (springs) carry_spring(list.pair[e], pairs, bridges ? list.bridged[e] : std::uint8_t{0});
        list.pair[out] = pairs++;
      } else {
        list.pair[out] = list.pair[entry_with(list, new_index[j], new_index[i])];
      }
      list.partner[out] = new_index[j];
      if (bridges) list.bridged[out] = list.bridged[e];
      ++out;
    }
    begin = end;
  }
  list.offset[kept] = out;
  list.offset.resize(kept + 1);
  list.partner.resize(out);
  list.pair.resize(out);
  if (springs)
    for (auto* v : {&list.shear_x, &list.shear_y, &list.shear_z}) v->resize(pairs + 1u);
  if (bridges) list.bridged.resize(out);
}

}  // namespace screendem
