#include "contact/contact_history.hpp"

#include <algorithm>
#include <numeric>

namespace screendem {

void ContactHistory::clear() {
  owner.clear();
  partner.clear();
  shear_x.clear();
  shear_y.clear();
  shear_z.clear();
}

void export_history(const ParticleStore& particles, const NeighbourList& list,
                    ContactHistory& history) {
  history.clear();
  if (list.offset.size() != particles.size() + 1) return;  // no list yet
  thread_local std::vector<std::uint32_t> by_id;
  by_id.resize(particles.size());
  std::iota(by_id.begin(), by_id.end(), 0u);
  std::sort(by_id.begin(), by_id.end(),
            [&](std::uint32_t a, std::uint32_t b) { return particles.id[a] < particles.id[b]; });
  for (std::uint32_t i : by_id) {
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1]; ++e) {
      if (list.shear_x[e] == 0.0 && list.shear_y[e] == 0.0 && list.shear_z[e] == 0.0) continue;
      history.owner.push_back(particles.id[i]);
      history.partner.push_back(list.partner_id[e]);
      history.shear_x.push_back(list.shear_x[e]);
      history.shear_y.push_back(list.shear_y[e]);
      history.shear_z.push_back(list.shear_z[e]);
    }
  }
}

void import_history(const ParticleStore& particles, const ContactHistory& history,
                    NeighbourList& list) {
  std::fill(list.shear_x.begin(), list.shear_x.end(), 0.0);
  std::fill(list.shear_y.begin(), list.shear_y.end(), 0.0);
  std::fill(list.shear_z.begin(), list.shear_z.end(), 0.0);
  if (history.size() == 0) return;
  for (std::uint32_t i = 0; i < particles.size(); ++i) {
    const GlobalId me = particles.id[i];
    auto first = std::lower_bound(history.owner.begin(), history.owner.end(), me);
    auto h = static_cast<std::size_t>(first - history.owner.begin());
    // both the particle's entries and its history run in ascending partner id: merge them
    for (std::uint32_t e = list.offset[i]; e < list.offset[i + 1] && h < history.size() &&
                                           history.owner[h] == me;) {
      if (history.partner[h] < list.partner_id[e]) {
        ++h;  // the pair drifted out of range: its spring was already zero when it separated
      } else if (history.partner[h] > list.partner_id[e]) {
        ++e;
      } else {
        list.shear_x[e] = history.shear_x[h];
        list.shear_y[e] = history.shear_y[h];
        list.shear_z[e] = history.shear_z[h];
        ++e;
        ++h;
      }
    }
  }
}

}  // namespace screendem
