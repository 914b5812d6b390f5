#include "solver/contact/contact_history.hpp"

#include <algorithm>
#include <array>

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

void export_history(const ParticleStore& particles, const NeighbourList& list,
                    ContactHistory& history, SpringHolders holders) {
  history.clear();
  if (list.offset.size() != particles.size() + 1) return;  // no list yet
  // the history the list keeps (list.kept): the other parts are zero in every row
  const bool springs = list.shear_x.size() == list.entries();
  const bool bridges = list.bridged.size() == list.entries();
  const auto bridge_of = [&](std::uint32_t e) -> std::uint8_t {
    return bridges ? list.bridged[e] : 0;
  };
  const auto spring_of = [&](std::uint32_t e) -> std::array<double, 3> {
    if (!springs) return {0.0, 0.0, 0.0};
    return {list.shear_x[e], list.shear_y[e], list.shear_z[e]};
  };
  const auto holds_history = [&](std::uint32_t e) {
    const std::array<double, 3> s = spring_of(e);
    return screendem::holds_history(s[0], s[1], s[2], bridge_of(e));
  };
  const auto owners = static_cast<std::uint32_t>(list.offset.size() - 1);
  // the rows first counted, so that the history holds no more than an eighth of slack
  const bool one_side = holders == SpringHolders::later_partner;
  std::size_t rows_held = 0;
  for (std::uint32_t e = 0; e < list.entries(); ++e)
    if (!one_side) {
      rows_held += holds_history(e);
    } else if (list.partner[e] > list.owner[e] && holds_history(e)) {
      rows_held += 2;  // both orientations from this side
    }
  history.reserve(rows_held);
  if (holders == SpringHolders::every_entry) {
    // a particle's entries run in partner-id order already: the particles in id order give the
    // rows sorted (a sort of the particles, not of the rows)
    thread_local std::vector<std::uint32_t> by_id;
    by_id.resize(owners);
    for (std::uint32_t i = 0; i < owners; ++i) by_id[i] = i;
    std::sort(by_id.begin(), by_id.end(), [&particles](std::uint32_t a, std::uint32_t b) {
      return particles.id[a] < particles.id[b];
    });
    for (const std::uint32_t i : by_id)
      for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
        if (!holds_history(e)) continue;
        history.owner.push_back(particles.id[i]);
        history.partner.push_back(particles.id[list.partner[e]]);
        const std::array<double, 3> s = spring_of(e);
        history.shear_x.push_back(s[0]);
        history.shear_y.push_back(s[1]);
        history.shear_z.push_back(s[2]);
        history.bridged.push_back(bridge_of(e));
      }
    return;
  }
  // one side holds each spring: both orientations from it (the partner's is the exact negative);
  // which entry that is can change with the storage order at the next rebuild
  struct Spring {
    GlobalId owner, partner;
    double x, y, z;
    std::uint8_t bridged;
  };
  thread_local std::vector<Spring> rows;
  rows.clear();
  reserve_with_slack(rows, rows_held);
  for (std::uint32_t e = 0; e < list.entries(); ++e) {
    if (list.partner[e] < list.owner[e] || !holds_history(e)) continue;
    const GlobalId owner = particles.id[list.owner[e]], partner = particles.id[list.partner[e]];
    const std::uint8_t b = bridge_of(e);
    const std::array<double, 3> s = spring_of(e);
    rows.push_back({owner, partner, s[0], s[1], s[2], b});
    rows.push_back({partner, owner, -s[0], -s[1], -s[2], b});
  }
  std::sort(rows.begin(), rows.end(), [](const Spring& a, const Spring& b) {
    return a.owner != b.owner ? a.owner < b.owner : a.partner < b.partner;
  });
  for (const Spring& s : rows) {
    history.owner.push_back(s.owner);
    history.partner.push_back(s.partner);
    history.shear_x.push_back(s.x);
    history.shear_y.push_back(s.y);
    history.shear_z.push_back(s.z);
    history.bridged.push_back(s.bridged);
  }
}

void import_history(const ParticleStore& particles, const ContactHistory& history,
                    NeighbourList& list) {
  std::fill(list.shear_x.begin(), list.shear_x.end(), 0.0);
  std::fill(list.shear_y.begin(), list.shear_y.end(), 0.0);
  std::fill(list.shear_z.begin(), list.shear_z.end(), 0.0);
  const bool springs = list.shear_x.size() == list.entries();
  const bool bridges = list.bridged.size() == list.entries();
  if (bridges) std::fill(list.bridged.begin(), list.bridged.end(), std::uint8_t{0});
  if (history.size() == 0) return;
  for (std::uint32_t i = 0; i < particles.size(); ++i) {
    const GlobalId me = particles.id[i];
    auto first = std::lower_bound(history.owner.begin(), history.owner.end(), me);
    auto h = static_cast<std::size_t>(first - history.owner.begin());
    // both the particle's entries and its history run in ascending partner id: merge them
    for (std::uint32_t e = list.offset[i];
         e < list.offset[i + 1] && h < history.size() && history.owner[h] == me;) {
      const GlobalId partner = particles.id[list.partner[e]];
      if (history.partner[h] < partner) {
        ++h;  // the pair drifted out of range: its spring was already zero when it separated
      } else if (history.partner[h] > partner) {
        ++e;
      } else {
        if (springs) {
          list.shear_x[e] = history.shear_x[h];
          list.shear_y[e] = history.shear_y[h];
          list.shear_z[e] = history.shear_z[h];
        }
        if (bridges) list.bridged[e] = history.bridged[h];
        ++e;
        ++h;
      }
    }
  }
}

}  // namespace screendem
