#include "solver/contact/contact_history.hpp"

#include <algorithm>
#include <array>
#include <stdexcept>

#include "solver/particles/bytes.hpp"
#include "solver/particles/capacity.hpp"

namespace screendem {

void ContactHistory::reserve(std::size_t rows) {
  reserve_with_slack(owner, rows);
  reserve_with_slack(partner, rows);
  for (auto* v : {&shear_x, &shear_y, &shear_z}) reserve_with_slack(*v, rows);
  reserve_with_slack(bridged, rows);
}

void ContactHistory::clear() {
  owner.clear();
  partner.clear();
  shear_x.clear();
  shear_y.clear();
  shear_z.clear();
  bridged.clear();
}

void ContactHistoryByIndex::clear() {
  first_row.clear();
  partner_at_export.clear();
  shear_x.clear();
  shear_y.clear();
  shear_z.clear();
  bridged.clear();
}

void ContactHistory::pack_row(std::size_t k, std::vector<std::byte>& out) const {
  append_bytes(out, owner[k]);
  append_bytes(out, partner[k]);
  append_bytes(out, shear_x[k]);
  append_bytes(out, shear_y[k]);
  append_bytes(out, shear_z[k]);
  append_bytes(out, bridged[k]);
}

const std::byte* ContactHistory::unpack_row(const std::byte* in) {
  owner.push_back(read_bytes<GlobalId>(in));
  partner.push_back(read_bytes<GlobalId>(in));
  shear_x.push_back(read_bytes<double>(in));
  shear_y.push_back(read_bytes<double>(in));
  shear_z.push_back(read_bytes<double>(in));
  bridged.push_back(read_bytes<std::uint8_t>(in));
  return in;
}

void ContactHistory::sort() {
  std::vector<std::size_t> order(size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [this](std::size_t a, std::size_t b) {
    return owner[a] != owner[b] ? owner[a] < owner[b] : partner[a] < partner[b];
  });
  auto reorder = [&order](auto& v) {
    auto old = v;
    for (std::size_t k = 0; k < order.size(); ++k) v[k] = old[order[k]];
  };
  reorder(owner);
  reorder(partner);
  reorder(shear_x);
  reorder(shear_y);
  reorder(shear_z);
  reorder(bridged);
  // a pair's row can arrive twice (from the migrating owner and from the local partner): the
  // values are the same, keep one
  std::size_t out = 0;
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (out > 0 && owner[out - 1] == owner[k] && partner[out - 1] == partner[k]) continue;
    owner[out] = owner[k], partner[out] = partner[k];
    shear_x[out] = shear_x[k], shear_y[out] = shear_y[k], shear_z[out] = shear_z[k];
    bridged[out] = bridged[k];
    ++out;
  }
  for (auto* v : {&shear_x, &shear_y, &shear_z}) v->resize(out);
  bridged.resize(out);
  owner.resize(out);
  partner.resize(out);
}

namespace {

// What the list keeps of the history (list.kept): the other parts are zero in every row.
struct KeptHistory {
  const NeighbourList& list;
  bool springs, bridges;
  explicit KeptHistory(const NeighbourList& l)
      : list(l), springs(l.keeps_springs()), bridges(l.bridged.size() == l.entries()) {}
  std::uint8_t bridge(std::uint32_t e) const { return bridges ? list.bridged[e] : 0; }
  // as entry e of particle i sees it
  std::array<double, 3> spring(std::uint32_t i, std::uint32_t e) const {
    if (!springs) return {0.0, 0.0, 0.0};
    return spring_of(list, i, e);
  }
  bool holds(std::uint32_t i, std::uint32_t e) const {
    const std::array<double, 3> s = spring(i, e);
    return holds_history(s[0], s[1], s[2], bridge(e));
  }
  // Whether entry e of particle i's row holds a pair's history that its side exports when each
  // pair is exported once: the side stored first.
  bool holds_as_first(std::uint32_t i, std::uint32_t e) const {
    return list.partner[e] > i && holds(i, e);
  }
  // how many entries do
  std::size_t rows_as_first() const {
    std::size_t held = 0;
    for (std::uint32_t i = 0; i + 1 < list.offset.size(); ++i)
      for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e)
        held += holds_as_first(i, e);
    return held;
  }
  // the rows every_entry exports, so that the history holds no more than an eighth of slack
  std::size_t rows() const {
    std::size_t held = 0;
    for (std::uint32_t i = 0; i + 1 < list.offset.size(); ++i)
      for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) held += holds(i, e);
    return held;
  }
};

// Appends particle i's rows by id (its entries that hold a history, in partner-id order): every
// column, what migration and a checkpoint read.
void append_rows(std::uint32_t i, const ParticleStore& particles, const KeptHistory& kept,
                 ContactHistory& history) {
  const NeighbourList& list = kept.list;
  for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
    if (!kept.holds(i, e)) continue;
    history.owner.push_back(particles.id[i]);
    history.partner.push_back(particles.id[list.partner[e]]);
    const std::array<double, 3> s = kept.spring(i, e);
    history.shear_x.push_back(s[0]);
    history.shear_y.push_back(s[1]);
    history.shear_z.push_back(s[2]);
    history.bridged.push_back(kept.bridge(e));
  }
}

// The same rows by export index, each pair's once: those of particle i's entries whose partner
// comes later in storage, with the partner's index at the export and what the list keeps.
void append_later_rows(std::uint32_t i, const KeptHistory& kept, ContactHistoryByIndex& history) {
  const NeighbourList& list = kept.list;
  for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
    if (!kept.holds_as_first(i, e)) continue;
    history.partner_at_export.push_back(list.partner[e]);  // at the export: its index now
    if (kept.springs) {
      const std::array<double, 3> s = kept.spring(i, e);
      history.shear_x.push_back(s[0]);
      history.shear_y.push_back(s[1]);
      history.shear_z.push_back(s[2]);
    }
    if (kept.bridges) history.bridged.push_back(list.bridged[e]);
  }
}

// Zeroes the list's springs and bridges before an import (the columns it does not keep are
// empty).
void zero_history(NeighbourList& list) {
  std::fill(list.shear_x.begin(), list.shear_x.end(), 0.0);
  std::fill(list.shear_y.begin(), list.shear_y.end(), 0.0);
  std::fill(list.shear_z.begin(), list.shear_z.end(), 0.0);
  std::fill(list.bridged.begin(), list.bridged.end(), std::uint8_t{0});
}

// Whose orientation a row has: the entry's own, or its partner's (rows by export index hold each
// pair once).
enum class Orientation { own, partners };

// List entry e of particle i takes row h's spring (where spring: the list keeps springs and the
// entry sets its pair's, sets_pair) and bridge (where the list keeps bridges). A partner's row
// gives the exact negative, 0 - s, not -s, as the other side of a pair reads its spring
// (reads_negated). A zero component may so change its sign, as it may on another rank count: no sum
// sees the sign.
template <class History>
void take_row(std::uint32_t i, std::uint32_t e, std::size_t h, const History& history,
              NeighbourList& list, bool spring, bool bridges,
              Orientation orientation = Orientation::own) {
  if (spring) {
    const bool partners = orientation == Orientation::partners;
    set_spring(list, i, e,
               {as_seen(history.shear_x[h], partners), as_seen(history.shear_y[h], partners),
                as_seen(history.shear_z[h], partners)});
  }
  if (bridges) list.bridged[e] = history.bridged[h];
}

// Sets the list entries of particle i from its rows h .. h_end - 1: both run in ascending partner
// id, so they are merged.
void merge_rows(std::uint32_t i, std::size_t h, std::size_t h_end, const ParticleStore& particles,
                const ContactHistory& history, NeighbourList& list, bool springs, bool bridges) {
  for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1] && h < h_end;) {
    const GlobalId partner = particles.id[list.partner[e]];
    const bool sets =
        sets_pair(i, list.partner[e], static_cast<std::uint32_t>(particles.first_owned));
    if (history.partner[h] < partner) {
      ++h;  // the pair drifted out of range: its spring was already zero when it separated
    } else if (history.partner[h] > partner) {
      ++e;
    } else {
      take_row(i, e, h, history, list, springs && sets, bridges);
      ++e;
      ++h;
    }
  }
}

// The same for rows by export index, which name the partner by its index then and hold each pair
// once, in the rows of the side that came first at the export. That side's entries and its rows
// still run in the same order (ascending partner id), so each entry looks for its partner from the
// row after the last match on; the rows it passes are pairs no longer listed. The other side looks
// in the partner's rows (rows per particle are few: the bed has 2.2).
void match_rows_by_index(std::uint32_t i, const ParticleStore& particles,
                         const ContactHistoryByIndex& history, NeighbourList& list, bool springs,
                         bool bridges) {
  const std::uint32_t me = particles.index_at_export[i];
  std::size_t h = history.first_row[me];
  const std::size_t h_end = history.first_row[me + 1];
  for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
    const bool sets =
        sets_pair(i, list.partner[e], static_cast<std::uint32_t>(particles.first_owned));
    if (!bridges && !sets) continue;  // its partner's entry sets the spring
    const std::uint32_t was = particles.index_at_export[list.partner[e]];
    if (was > me) {
      for (std::size_t r = h; r < h_end; ++r)
        if (history.partner_at_export[r] == was) {
          take_row(i, e, r, history, list, springs && sets, bridges);
          h = r + 1;
          break;
        }
    } else {
      for (std::size_t r = history.first_row[was]; r < history.first_row[was + 1]; ++r)
        if (history.partner_at_export[r] == me) {
          take_row(i, e, r, history, list, springs && sets, bridges, Orientation::partners);
          break;
        }
    }
  }
}

}  // namespace

void export_history(const ParticleStore& particles, const NeighbourList& list,
                    ContactHistory& history, SpringHolders holders) {
  history.clear();
  if (list.offset.size() != particles.size() + 1) return;  // no list yet
  const KeptHistory kept(list);
  const auto owners = static_cast<std::uint32_t>(list.offset.size() - 1);
  if (holders == SpringHolders::every_entry) {
    history.reserve(kept.rows());
    // a particle's entries run in partner-id order already: the particles in id order give the
    // rows sorted (a sort of the particles, not of the rows)
    thread_local std::vector<std::uint32_t> by_id;
    by_id.resize(owners);
    for (std::uint32_t i = 0; i < owners; ++i) by_id[i] = i;
    std::sort(by_id.begin(), by_id.end(), [&particles](std::uint32_t a, std::uint32_t b) {
      return particles.id[a] < particles.id[b];
    });
    for (const std::uint32_t i : by_id) append_rows(i, particles, kept, history);
    return;
  }
  // one side holds each spring: both orientations from it (the partner's is the exact negative);
  // which entry that is can change with the storage order at the next rebuild
  const std::size_t rows_held = 2 * kept.rows_as_first();
  history.reserve(rows_held);
  struct Spring {
    GlobalId owner, partner;
    double x, y, z;
    std::uint8_t bridged;
  };
  thread_local std::vector<Spring> springs;
  springs.clear();
  reserve_with_slack(springs, rows_held);
  for (std::uint32_t i = 0; i < owners; ++i)
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
      if (!kept.holds_as_first(i, e)) continue;
      const GlobalId owner = particles.id[i], partner = particles.id[list.partner[e]];
      const std::uint8_t b = kept.bridge(e);
      const std::array<double, 3> s = kept.spring(i, e);
      springs.push_back({owner, partner, s[0], s[1], s[2], b});
      springs.push_back({partner, owner, -s[0], -s[1], -s[2], b});
    }
  std::sort(springs.begin(), springs.end(), [](const Spring& a, const Spring& b) {
    return a.owner != b.owner ? a.owner < b.owner : a.partner < b.partner;
  });
  for (const Spring& s : springs) {
    history.owner.push_back(s.owner);
    history.partner.push_back(s.partner);
    history.shear_x.push_back(s.x);
    history.shear_y.push_back(s.y);
    history.shear_z.push_back(s.z);
    history.bridged.push_back(s.bridged);
  }
}

void export_history_by_index(ParticleStore& particles, const NeighbourList& list,
                             ContactHistoryByIndex& history) {
  history.clear();
  if (list.offset.size() != particles.size() + 1) return;  // no list yet
  const KeptHistory kept(list);
  const auto owners = static_cast<std::uint32_t>(particles.size());
  const std::size_t rows = kept.rows_as_first();
  reserve_with_slack(history.partner_at_export, rows);
  if (kept.springs)
    for (auto* v : {&history.shear_x, &history.shear_y, &history.shear_z})
      reserve_with_slack(*v, rows);
  if (kept.bridges) reserve_with_slack(history.bridged, rows);
  reserve_with_slack(history.first_row, std::size_t{owners} + 1);
  history.first_row.resize(std::size_t{owners} + 1);
  for (std::uint32_t i = 0; i < owners; ++i) {
    particles.index_at_export[i] = i;
    history.first_row[i] = static_cast<std::uint32_t>(history.size());
    append_later_rows(i, kept, history);
  }
  history.first_row[owners] = static_cast<std::uint32_t>(history.size());
}

void import_history(const ParticleStore& particles, const ContactHistory& history,
                    NeighbourList& list) {
  zero_history(list);
  if (history.size() == 0) return;
  const KeptHistory kept(list);
  const auto n = static_cast<std::uint32_t>(particles.size());
  for (std::uint32_t i = 0; i < n; ++i) {
    const GlobalId me = particles.id[i];
    const auto h = static_cast<std::size_t>(
        std::lower_bound(history.owner.begin(), history.owner.end(), me) - history.owner.begin());
    std::size_t h_end = h;
    while (h_end < history.size() && history.owner[h_end] == me) ++h_end;
    merge_rows(i, h, h_end, particles, history, list, kept.springs, kept.bridges);
  }
}

void import_history(const ParticleStore& particles, const ContactHistoryByIndex& history,
                    NeighbourList& list) {
  zero_history(list);
  if (history.size() == 0) return;
  const KeptHistory kept(list);
  if ((kept.springs && history.shear_x.size() != history.size()) ||
      (kept.bridges && history.bridged.size() != history.size()))
    throw std::logic_error("contact history: the list keeps more than was exported");
  const std::size_t exported = history.first_row.size() - 1;
  const auto n = static_cast<std::uint32_t>(particles.size());
  for (std::uint32_t i = 0; i < n; ++i)
    if (particles.index_at_export[i] >= exported)
      throw std::logic_error("contact history: a particle that was not there at the export");
  for (std::uint32_t i = 0; i < n; ++i)
    match_rows_by_index(i, particles, history, list, kept.springs, kept.bridges);
}

}  // namespace screendem
