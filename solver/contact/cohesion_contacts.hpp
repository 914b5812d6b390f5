#pragma once
// The cohesion of a block of particles with their list partners (cohesion.hpp), added to their
// contact sums, in three passes as the contacts' (pair_contact.hpp): which entries attract
// (touching, as the contacts found, or holding a bridge within the reach; the bridge flags
// follow), their pulls, then each
// particle's pulls in list order (its partners' id order), whose sum is added to its contact sum,
// so that the result does not depend on the rank count. Both sides of a pair compute it (the
// expressions are odd-symmetric, like pair_force.hpp's). A scene without cohesion never calls it.

#include <cstdint>
#include <vector>

#include "solver/contact/cohesion.hpp"
#include "solver/contact/contact_sum.hpp"
#include "solver/contact/pair_contact.hpp"
#include "solver/contact/touch_test.hpp"
#include "solver/particles/neighbour_list.hpp"
#include "solver/particles/particle_store.hpp"

namespace screendem {

// Work space: per entry of a block whether it may attract, the compacted entries and their pulls.
// Sized once for the largest block; reused every step.
struct CohesionScratch {
  std::vector<std::uint32_t> attracts, entry, holds;
  std::vector<double> fx, fy, fz;
  void reserve(std::size_t n) {
    if (entry.size() >= n + 16) return;
    attracts.resize(n);
    holds.resize(n);
    entry.resize(n + 16);  // the compaction's room past the last
    for (auto* v : {&fx, &fy, &fz}) v->resize(n);
  }
};

// Particles first .. last-1 (sums[0] is first's), right after their contacts (pair_contacts_block
// or pair_contacts_scatter over the same block): their pass 1 flags per entry of the block and the
// entries' owners are in `contacts`. Entries are numbered within the block, as there. With liquid
// bridges the list's flags are updated (list.bridged has one per entry).
inline void cohesion_block(std::uint32_t first, std::uint32_t last, const ParticleStore& p,
                           NeighbourList& list, const CohesionConstants& c, const PeriodicBox& box,
                           const PairBlockScratch& contacts, CohesionScratch& o, ContactSum* sums) {
  const std::uint32_t begin = list.offset[first], count = list.offset[last] - begin;
  o.reserve(count);
  const PartnerView* __restrict view = p.view.data();
  const std::uint32_t* __restrict touching = contacts.touches.data();
  const std::uint32_t* __restrict owner = contacts.owner.data();
  const std::uint32_t* __restrict partner = list.partner.data() + begin;
  std::uint32_t* __restrict entry = o.entry.data();
  // pass 1: the touching entries, and (bridges) those bridged before and not yet past the
  // rupture distance; their flags after the step
  std::uint32_t n = 0;
  if (c.model != CohesionModel::liquid_bridge) {
    n = compact_flagged(touching, count, 0, entry);
  } else {
    std::uint8_t* __restrict bridged = list.bridged.data() + begin;
    std::uint32_t* __restrict candidate = o.attracts.data();
#pragma omp simd
    for (std::uint32_t k = 0; k < count; ++k)
      candidate[k] = touching[k] | static_cast<std::uint32_t>(bridged[k] != 0);
    const std::uint32_t candidates = compact_flagged(candidate, count, 0, entry);
    // (branch-free: whether a bridged pair touches is no better than a coin toss)
    std::uint32_t* __restrict holds = o.holds.data();
#pragma omp simd
    for (std::uint32_t q = 0; q < candidates; ++q) {
      const std::uint32_t e = entry[q];
      const PartnerView& pi = view[owner[e]];
      const PartnerView& pj = view[partner[e]];
      double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
      minimum_image(dx, dy, dz, box);
      const double apart = (pi.radius + pj.radius) + c.reach;
      holds[q] =
          touching[e] | static_cast<std::uint32_t>(dx * dx + dy * dy + dz * dz < apart * apart);
    }
    for (std::uint32_t q = 0; q < candidates; ++q) {
      bridged[entry[q]] = static_cast<std::uint8_t>(holds[q]);
      entry[n] = entry[q];  // in place: n <= q
      n += holds[q];
    }
  }

  // pass 2: their pulls, on the owner towards the partner: -pull n, n = d / |d|
  double* __restrict fx = o.fx.data(), * __restrict fy = o.fy.data(), * __restrict fz = o.fz.data();
#pragma omp simd
  for (std::uint32_t q = 0; q < n; ++q) {
    const PartnerView& pi = view[owner[entry[q]]];
    const PartnerView& pj = view[partner[entry[q]]];
    double dx = pi.x - pj.x, dy = pi.y - pj.y, dz = pi.z - pj.z;
    minimum_image(dx, dy, dz, box);
    const double dist = std::sqrt(dx * dx + dy * dy + dz * dz);
    const double scale =
        cohesion_pull_over(c, (pi.radius + pj.radius) - dist, pi.radius, pj.radius, dist);
    fx[q] = -(scale * dx), fy[q] = -(scale * dy), fz[q] = -(scale * dz);
  }

  // pass 3: each particle's, in list order
  std::uint32_t q = 0;
  for (std::uint32_t i = first; i < last; ++i) {
    double sx = 0.0, sy = 0.0, sz = 0.0;
    for (; q < n && owner[entry[q]] == i; ++q) sx += fx[q], sy += fy[q], sz += fz[q];
    ContactSum& sum = sums[i - first];
    sum.fx += sx, sum.fy += sy, sum.fz += sz;
  }
}

}  // namespace screendem
