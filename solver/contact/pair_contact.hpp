#pragma once
// Particle-particle contacts of a block of particles against all partners in their lists
// (PHYSICS.md §2), in three passes: which entries touch (touch_test.hpp), the contacts of those
// selected (entry_forces.hpp, pair_force.hpp), then each particle's sum in list order. The loops
// have no data-dependent branch.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>
#if defined(__AVX512F__)
#include <immintrin.h>
#endif

#include "solver/contact/contact_sum.hpp"
#include "solver/contact/entry_forces.hpp"
#include "solver/contact/pair_force.hpp"
#include "solver/contact/touch_test.hpp"
#include "solver/particles/capacity.hpp"
#include "solver/particles/neighbour_list.hpp"
#include "solver/particles/particle_store.hpp"

namespace screendem {

// Which touching entries of a block the kernel computes.
enum class PairSelection {
  every,          // all of them (single calls)
  once_in_block,  // a pair of two particles of the block once (from the earlier's entry); a pair
                  // whose partner is outside the block (or a ghost) from this side too
  later_partner   // only those whose partner comes later in storage (each pair once; scatter mode)
};

// Work space of the pair kernels: the entries of a block of particles that are computed, compacted,
// and their results. Sized once for the largest block; reused every step. Entries are numbered
// within the block: e is list entry offset[first] + e.
struct PairBlockScratch {
  std::vector<std::uint32_t> owner;         // per entry of the block: the particle it belongs to
  std::vector<std::uint32_t> entry;         // entries computed: see compute_touching_entries
  std::vector<std::uint32_t> all_touching;  // every touching entry, in list order (canonical)
  std::vector<std::uint32_t> touches;       // per entry of the block: 1 if it touches
  // per entry of the block: 1 if its pair's spring is released here; those entries
  std::vector<std::uint32_t> apart, released;
  // ... and is computed first: a pair inside the block (later_partner: any later partner) / the
  // others this side computes (once_in_block)
  std::vector<std::uint32_t> in_block, crossing;
  // once_in_block: per entry of the block, 1 if it is the later side of a touching pair inside the
  // block (its partner's entry is computed); those entries; per pair the block's rows set, where
  // its computed result is
  std::vector<std::uint32_t> later_side, later_entry, result_of_pair;
  std::vector<std::uint32_t> slot;  // per entry of the block: where its result is
  std::vector<double> fx, fy, fz, tx, ty, tz, ex, ey, ez;
  std::vector<double> excess;      // overlap minus half the smaller radius (> 0: runaway)
  std::vector<double> sx, sy, sz;  // the springs after the step
  std::vector<double> partner_tx, partner_ty, partner_tz;  // torque on the partner
  // the rare results, kept out of the sums' loop: computed entries with an edge correction or a
  // runaway overlap (flags, then their positions), and the edge corrections to add
  std::vector<std::uint32_t> rare, rare_entry;
  struct EdgeTerm {
    // entry of the block (its position orders the sum), storage index
    std::uint32_t entry, particle;
    double x, y, z;
  };
  std::vector<EdgeTerm> edges;
  // several laws between particle materials: each computed entry's law, and the entries by law
  std::vector<std::uint8_t> law_of_entry;
  std::vector<std::uint32_t> by_law;
  std::size_t allocated_bytes() const {
    return screendem::allocated_bytes(
        owner, entry, all_touching, touches, apart, released, in_block, crossing, later_side,
        later_entry, result_of_pair, slot, fx, fy, fz, tx, ty, tz, ex, ey, ez, excess, sx, sy, sz,
        partner_tx, partner_ty, partner_tz, rare, rare_entry, edges, law_of_entry, by_law);
  }
  void reserve(std::size_t n) {
    if (entry.size() >= n + 16) return;
    // room for a whole vector of entries past the last (the compaction)
    entry.resize(n + 16);
    all_touching.resize(n + 16);
    owner.resize(n + 16);  // owners_of_rows writes past the last
    released.resize(n + 16);
    later_entry.resize(n + 16);
    for (auto* v :
         {&touches, &apart, &in_block, &crossing, &later_side, &result_of_pair, &slot, &rare})
      v->resize(n);
    rare_entry.resize(n + 16);
    law_of_entry.resize(n);
    by_law.resize(n);
    edges.resize(2 * n);  // each computed entry and its partner's at most
    for (auto* v : {&fx, &fy, &fz, &tx, &ty, &tz, &ex, &ey, &ez, &excess, &sx, &sy, &sz,
                    &partner_tx, &partner_ty, &partner_tz})
      v->resize(n);
  }
  // pass 2's arrays: the pairs of the list's entries from `begin` on and their springs (none
  // without friction), the results here
  EntryForceArrays arrays(const NeighbourList& list, std::uint32_t begin) {
    const std::uint32_t* pair = list.keeps_springs() ? list.pair.data() + begin : nullptr;
    return {pair,
            list.shear_x.data(),
            list.shear_y.data(),
            list.shear_z.data(),
            fx.data(),
            fy.data(),
            fz.data(),
            tx.data(),
            ty.data(),
            tz.data(),
            partner_tx.data(),
            partner_ty.data(),
            partner_tz.data(),
            ex.data(),
            ey.data(),
            ez.data(),
            excess.data(),
            sx.data(),
            sy.data(),
            sz.data()};
  }
};

// Writes the indices first_index + k of the flags[k] != 0, k < count, to out; returns how many.
// out has room for 16 more than it keeps.
inline std::uint32_t compact_flagged(const std::uint32_t* __restrict flags, std::uint32_t count,
                                     std::uint32_t first_index, std::uint32_t* __restrict out) {
  std::uint32_t kept = 0, k0 = 0;
#if defined(__AVX512F__)
  // sixteen at a time: compress the flagged ones in a register, store all sixteen lanes, keep as
  // many as were flagged
  const __m512i lanes = _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15);
  for (; k0 + 16 <= count; k0 += 16) {
    const __m512i t = _mm512_loadu_si512(flags + k0);
    const __mmask16 flagged = _mm512_test_epi32_mask(t, t);
    const __m512i e =
        _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(first_index + k0)), lanes);
    _mm512_storeu_si512(out + kept, _mm512_maskz_compress_epi32(flagged, e));
    kept += static_cast<std::uint32_t>(std::popcount(static_cast<unsigned>(flagged)));
  }
#endif
  for (std::uint32_t k = k0; k < count; ++k) {
    out[kept] = first_index + k;
    kept += flags[k];
  }
  return kept;
}

// Pass 2 with several laws between particle materials: the computed entries entry[begin, end)
// grouped by their law (a stable counting sort, in place), each law's run with its constants and
// its kind's kernel. The order in which entries are computed changes no sum: pass 3 reads each
// result by its slot.
template <bool Friction, bool Rolling, bool WithPartner>
inline void entry_forces_by_law(const PartnerView* view, const std::uint32_t* owner,
                                const std::uint32_t* partner, const std::uint16_t* material,
                                std::uint32_t* entry, std::uint32_t begin, std::uint32_t end,
                                const PairConstants& c, const EntryForceArrays& a,
                                PairBlockScratch& o) {
  const PairLaws& laws = *c.laws;
  const std::size_t count = laws.laws.size();
  std::array<std::uint32_t, PairLaws::most + 1> start{};  // law g's run: start[g] .. start[g+1]
  std::uint8_t* law = o.law_of_entry.data();
  for (std::uint32_t k = begin; k < end; ++k) {
    const std::uint32_t e = entry[k];
    law[k - begin] = laws.index(material[owner[e]], material[partner[e]]);
    ++start[law[k - begin] + 1u];
  }
  for (std::size_t g = 0; g < count; ++g) start[g + 1] += start[g];
  std::array<std::uint32_t, PairLaws::most> next{};
  std::copy(start.begin(), start.begin() + static_cast<long>(count), next.begin());
  std::uint32_t* sorted = o.by_law.data();
  for (std::uint32_t k = begin; k < end; ++k) sorted[next[law[k - begin]]++] = entry[k];
  std::copy(sorted, sorted + (end - begin), entry + begin);
  for (std::size_t g = 0; g < count; ++g) {
    const std::uint32_t first = begin + start[g], run = start[g + 1] - start[g];
    if (run == 0) continue;
    PairConstants with_law = c;
    with_law.law = laws.laws[g];
    with_law.damping_per_sqrt_mass = c.law_damping[g];
    if (with_law.law.hertz())
      entry_forces<Friction, Rolling, WithPartner, true>(view, owner, partner, entry + first, run,
                                                         with_law, a.from(first));
    else
      entry_forces<Friction, Rolling, WithPartner, false>(view, owner, partner, entry + first, run,
                                                          with_law, a.from(first));
  }
}

// Releases the springs (sets them to +0) of the block's pairs that do not touch (touches[k] = 0;
// owner, partner, pair: the block's), each from the side that numbers it (sets_pair), whose pairs
// follow each other in the list's spring arrays; every pair has that side, which is tested every
// step. The entries to release are compacted first: about half the entries of a resting bed do
// not touch, in no predictable pattern (a branch per entry made the bed a third slower).
inline void release_springs(const std::uint32_t* __restrict touches,
                            const std::uint32_t* __restrict owner,
                            const std::uint32_t* __restrict partner, std::uint32_t first_owned,
                            const std::uint32_t* __restrict pair, std::uint32_t count,
                            NeighbourList& list, PairBlockScratch& o) {
  std::uint32_t* __restrict apart = o.apart.data();
#pragma omp simd
  for (std::uint32_t k = 0; k < count; ++k)
    apart[k] = (touches[k] ^ 1u) &
               static_cast<std::uint32_t>(sets_pair(owner[k], partner[k], first_owned));
  std::uint32_t* __restrict released = o.released.data();
  const std::uint32_t n = compact_flagged(apart, count, 0, released);
  double *__restrict sx = list.shear_x.data(), *__restrict sy = list.shear_y.data(),
         *__restrict sz = list.shear_z.data();
  for (std::uint32_t r = 0; r < n; ++r) {
    const std::uint32_t q = pair[released[r]];
    sx[q] = 0.0, sy[q] = 0.0, sz[q] = 0.0;
  }
}

// How many entries compute_touching_entries computed: o.entry[0, in_block) are pairs inside the
// block (with once_in_block: their partners' entries are not computed), o.entry[in_block, total)
// the others; touching counts every touching entry (in o.all_touching, in list order: with
// once_in_block, and with several laws, whose computed entries are grouped by law);
// first_inner_pair is the lowest pair number among the pairs inside the block (once_in_block).
struct ComputedEntries {
  std::uint32_t in_block = 0, total = 0, touching = 0, first_inner_pair = 0;
};

// Passes 1 and 2 for the entries of particles first .. last-1:
// 1. find the entries that touch (cheap: positions and radii) and release the springs of the
//    others;
// 2. compute the selected touching entries of the whole block (entry_forces); unless the
//    selection is every, the partner's torque too. The results are in o, in the order of o.entry
//    (ComputedEntries), and the springs back in the list.
// A pair's spring is written once per step, by the side that computes it last: a pair inside the
// block computed once, else the entry that reads it negated (its partner was stored first: in an
// earlier block, which has read the old spring already, or a ghost). The touch test is the same
// from both sides, so either may release a spring.
template <bool Friction, bool Rolling, PairSelection Select, bool Hertz = false>
inline ComputedEntries compute_touching_entries(std::uint32_t first, std::uint32_t last,
                                                const ParticleStore& p, NeighbourList& list,
                                                const PairConstants& c, PairBlockScratch& o) {
  constexpr bool with_partner = Select != PairSelection::every;
  const PartnerView* __restrict view = p.view.data();
  const std::uint32_t entries_begin = list.offset[first], entries_end = list.offset[last];
  const std::uint32_t block_entries = entries_end - entries_begin;
  o.reserve(block_entries + 1);
  owners_of_rows(list, first, last, o.owner.data());

  // pass 1: the touch test over the block's entries, the springs of those that do not touch
  // released, the selection from the flags, then a branch-free compaction
  std::uint32_t* __restrict touches = o.touches.data();
  std::uint32_t* __restrict in_block = o.in_block.data();
  std::uint32_t* __restrict crossing = o.crossing.data();
  std::uint32_t* __restrict later_side = o.later_side.data();
  const std::uint32_t* __restrict block_owner = o.owner.data();
  const std::uint32_t* __restrict block_partner = list.partner.data() + entries_begin;
  touch_test(view, block_owner, block_partner, block_entries, c.box, touches);
  // the block's pairs (none kept without friction)
  const std::uint32_t* __restrict block_pair = nullptr;
  if constexpr (Friction) {
    block_pair = list.pair.data() + entries_begin;
    release_springs(touches, block_owner, block_partner, static_cast<std::uint32_t>(p.first_owned),
                    block_pair, block_entries, list, o);
  }
  if constexpr (Select == PairSelection::once_in_block) {
#pragma omp simd
    for (std::uint32_t k = 0; k < block_entries; ++k) {
      const std::uint32_t j = block_partner[k];
      const std::uint32_t inside = (j >= first) & (j < last);
      in_block[k] = touches[k] & inside & (j > block_owner[k]);
      later_side[k] = touches[k] & inside & (j < block_owner[k]);
      crossing[k] = touches[k] & (inside ^ 1u);
    }
  } else if constexpr (Select == PairSelection::later_partner) {
#pragma omp simd
    for (std::uint32_t k = 0; k < block_entries; ++k)
      in_block[k] = touches[k] & (block_partner[k] > block_owner[k]);
  }
  ComputedEntries computed;
  std::uint32_t* __restrict selected = o.entry.data();
  if constexpr (Select == PairSelection::every) {
    computed.total = computed.touching = compact_flagged(touches, block_entries, 0, selected);
  } else if constexpr (Select == PairSelection::later_partner) {
    computed.total = compact_flagged(in_block, block_entries, 0, selected);
  } else {
    computed.in_block = compact_flagged(in_block, block_entries, 0, selected);
    // in list order (before several laws group them): the first names the lowest pair
    if (computed.in_block > 0) computed.first_inner_pair = list.pair[entries_begin + selected[0]];
    computed.total = computed.in_block +
                     compact_flagged(crossing, block_entries, 0, selected + computed.in_block);
    computed.touching = compact_flagged(touches, block_entries, 0, o.all_touching.data());
  }
  const std::uint32_t touching_count = computed.total;

  // pass 2
  const EntryForceArrays arrays = o.arrays(list, entries_begin);
  if (c.laws == nullptr) {
    entry_forces<Friction, Rolling, with_partner, Hertz>(view, block_owner, block_partner, selected,
                                                         touching_count, c, arrays);
  } else {
    // the entries in list order kept for the sums (once_in_block has them already), then each
    // section by law: pairs inside the block (whose partners take the negated results) first
    if constexpr (Select != PairSelection::once_in_block)
      std::copy(selected, selected + touching_count, o.all_touching.data());
    const std::uint32_t inside = Select == PairSelection::once_in_block ? computed.in_block : 0;
    entry_forces_by_law<Friction, Rolling, with_partner>(
        view, block_owner, block_partner, p.material.data(), selected, 0, inside, c, arrays, o);
    entry_forces_by_law<Friction, Rolling, with_partner>(view, block_owner, block_partner,
                                                         p.material.data(), selected, inside,
                                                         touching_count, c, arrays, o);
  }
  if constexpr (Friction) {
    // the springs back into the list, each by its writer (above): plain stores (a vector scatter
    // costs more on some machines). First those always written, which never read negated (pairs
    // inside the block, computed from the earlier side; with later_partner every computed entry);
    // then the others, written where they read negated, into the discarded spring elsewhere.
    const std::uint32_t written_by_all =
        Select == PairSelection::later_partner ? touching_count : computed.in_block;
    const std::uint32_t discard = list.discard();
    const double* __restrict osx = o.sx.data(), * __restrict osy = o.sy.data(), * __restrict osz = o.sz.data();
    double *__restrict shear_x = list.shear_x.data(), *__restrict shear_y = list.shear_y.data(),
           *__restrict shear_z = list.shear_z.data();
    for (std::uint32_t k = 0; k < written_by_all; ++k) {
      const std::uint32_t q = block_pair[selected[k]];
      shear_x[q] = osx[k], shear_y[q] = osy[k], shear_z[q] = osz[k];
    }
    for (std::uint32_t k = written_by_all; k < touching_count; ++k) {
      const std::uint32_t e = selected[k];
      const std::uint32_t writes = reads_negated(block_owner[e], block_partner[e]);
      // (GCC makes a branch of a ?: here)
      const std::uint32_t q = discard ^ ((discard ^ block_pair[e]) & (0u - writes));
      shear_x[q] = as_seen(osx[k], true);
      shear_y[q] = as_seen(osy[k], true);
      shear_z[q] = as_seen(osz[k], true);
    }
  }
  return computed;
}

// Contact sums of particles first .. last-1 against all their partners, in list order, i.e. the
// partners' global-id order. Once = true (the time loop) computes a pair of two particles of the
// block once and gives the partner's entry the negated result with the partner's torque (the
// partner reads the pair's spring negated): bit for bit what the partner would compute, as the pair
// computation is odd-symmetric (pair_force.hpp), so the sums do not depend on which side computed a
// pair. Pairs that leave the block are computed by both sides. Once = false computes every entry
// (single calls). Then 3. add each particle's results one by one in list order.
template <bool Friction, bool Rolling, bool Once = true, bool Hertz = false>
inline void pair_contacts_block(std::uint32_t first, std::uint32_t last, const ParticleStore& p,
                                NeighbourList& list, const PairConstants& c, PairBlockScratch& o,
                                ContactSum* sums) {
  constexpr PairSelection select = Once ? PairSelection::once_in_block : PairSelection::every;
  const ComputedEntries computed =
      compute_touching_entries<Friction, Rolling, select, Hertz>(first, last, p, list, c, o);
  const std::uint32_t entries_begin = list.offset[first];
  const std::uint32_t block_entries = list.offset[last] - entries_begin;
  const std::uint32_t* __restrict entry = o.entry.data();
  double* __restrict ofx = o.fx.data(), * __restrict ofy = o.fy.data(), * __restrict ofz = o.fz.data();
  double* __restrict otx = o.tx.data(), * __restrict oty = o.ty.data(), * __restrict otz = o.tz.data();
  const double *__restrict oex = o.ex.data(), *__restrict oey = o.ey.data(),
               *__restrict oez = o.ez.data(), *__restrict oov = o.excess.data();
  std::uint32_t* __restrict slot = o.slot.data();
  // in list order: with several laws the computed entries are grouped by law
  const std::uint32_t* __restrict touching_entry =
      Once || c.laws != nullptr ? o.all_touching.data() : entry;
  const std::uint32_t* __restrict owner = o.owner.data();
  const std::uint32_t* __restrict partner = list.partner.data() + entries_begin;
  if constexpr (Once) {
    // the partners' forces and torques after the computed ones (through pointers of their own:
    // indexed as at + k in unsigned arithmetic, which may wrap, GCC cannot tell the stores are
    // contiguous)
    const std::uint32_t n = computed.in_block, at = computed.total;
    const double *__restrict optx = o.partner_tx.data(), *__restrict opty = o.partner_ty.data(),
                 *__restrict optz = o.partner_tz.data();
    double* __restrict mfx = ofx + at, * __restrict mfy = ofy + at, * __restrict mfz = ofz + at;
    double* __restrict mtx = otx + at, * __restrict mty = oty + at, * __restrict mtz = otz + at;
#pragma omp simd
    for (std::uint32_t k = 0; k < n; ++k) {
      mfx[k] = -ofx[k], mfy[k] = -ofy[k], mfz[k] = -ofz[k];
      mtx[k] = optx[k], mty[k] = opty[k], mtz[k] = optz[k];
    }
    // the partners' entries find them by pair: the pairs the block's rows set are numbered one
    // after the other
    const std::uint32_t* __restrict pair = list.pair.data() + entries_begin;
    std::uint32_t* __restrict result_of_pair = o.result_of_pair.data();
    const std::uint32_t base = computed.first_inner_pair;
    for (std::uint32_t k = 0; k < n; ++k) result_of_pair[pair[entry[k]] - base] = at + k;
    std::uint32_t* __restrict later_entry = o.later_entry.data();
    const std::uint32_t later = compact_flagged(o.later_side.data(), block_entries, 0, later_entry);
    for (std::uint32_t r = 0; r < later; ++r)
      slot[later_entry[r]] = result_of_pair[pair[later_entry[r]] - base];
  }
  for (std::uint32_t k = 0; k < computed.total; ++k) slot[entry[k]] = k;

  // pass 3: the forces and torques (the sums in locals: GCC cannot tell that sums does not alias
  // the results and would keep them in memory, one store-to-load round trip per addition)
  std::uint32_t k = 0;
  for (std::uint32_t i = first; i < last; ++i) {
    double fx = 0.0, fy = 0.0, fz = 0.0, tx = 0.0, ty = 0.0, tz = 0.0;
    for (; k < computed.touching && owner[touching_entry[k]] == i; ++k) {
      const std::uint32_t r = slot[touching_entry[k]];
      fx += ofx[r], fy += ofy[r], fz += ofz[r];
      if constexpr (Friction || Rolling) tx += otx[r], ty += oty[r], tz += otz[r];
    }
    sums[i - first] = {fx, fy, fz, tx, ty, tz, 0.0, 0.0, 0.0, false};
  }

  // the rare results: an edge correction (a contact that begins or ends within the step, about one
  // entry in two thousand in a resting bed) or a runaway overlap. An edge sum over only the
  // non-zero terms in list order has the bits of one over all of them: from +0, adding a zero
  // changes nothing.
  std::uint32_t* __restrict rare = o.rare.data();
#pragma omp simd
  for (std::uint32_t q = 0; q < computed.total; ++q)
    rare[q] = (oex[q] != 0.0) | (oey[q] != 0.0) | (oez[q] != 0.0) | (oov[q] > 0.0);
  const std::uint32_t rare_count = compact_flagged(rare, computed.total, 0, o.rare_entry.data());
  if (rare_count == 0) return;
  std::uint32_t edge_count = 0;
  for (std::uint32_t r = 0; r < rare_count; ++r) {
    const std::uint32_t q = o.rare_entry[r], e = entry[q];
    const bool mirrored = Once && q < computed.in_block;  // the partner's side is in the block
    if (oov[q] > 0.0) {
      sums[owner[e] - first].runaway = true;
      if (mirrored) sums[partner[e] - first].runaway = true;
    }
    if (oex[q] == 0.0 && oey[q] == 0.0 && oez[q] == 0.0) continue;
    o.edges[edge_count++] = {e, owner[e], oex[q], oey[q], oez[q]};
    if (mirrored) {
      const std::uint32_t partners_entry = entry_with(list, partner[e], owner[e]) - entries_begin;
      o.edges[edge_count++] = {partners_entry, partner[e], -oex[q], -oey[q], -oez[q]};
    }
  }
  std::sort(o.edges.begin(), o.edges.begin() + edge_count,
            [](const PairBlockScratch::EdgeTerm& a, const PairBlockScratch::EdgeTerm& b) {
              return a.entry < b.entry;
            });
  for (std::uint32_t r = 0; r < edge_count; ++r) {
    ContactSum& sum = sums[o.edges[r].particle - first];
    sum.ex += o.edges[r].x, sum.ey += o.edges[r].y, sum.ez += o.edges[r].z;
  }
}

// The arrays a scatter adds into (forces, torques, edge corrections of every particle).
struct ForceArrays {
  double *fx, *fy, *fz, *tx, *ty, *tz, *ex, *ey, *ez;
};

// simulation.canonical_order = false: each pair of particles first .. last-1 with a later partner
// is computed once and added to both sides in list order (Newton's third law). Faster, but the sums
// then run in storage order, so results depend on the rank count. Returns whether any overlap ran
// away.
template <bool Friction, bool Rolling, bool Hertz = false>
inline bool pair_contacts_scatter(std::uint32_t first, std::uint32_t last, const ParticleStore& p,
                                  NeighbourList& list, const PairConstants& c, PairBlockScratch& o,
                                  const ForceArrays& f) {
  const std::uint32_t touching_count =
      compute_touching_entries<Friction, Rolling, PairSelection::later_partner, Hertz>(
          first, last, p, list, c, o)
          .total;
  bool runaway = false;
  const std::uint32_t* __restrict partner = list.partner.data() + list.offset[first];
  auto scatter = [&](std::uint32_t k) {
    const std::uint32_t e = o.entry[k];
    const std::uint32_t i = o.owner[e], j = partner[e];
    f.fx[i] += o.fx[k], f.fy[i] += o.fy[k], f.fz[i] += o.fz[k];
    f.fx[j] -= o.fx[k], f.fy[j] -= o.fy[k], f.fz[j] -= o.fz[k];
    if constexpr (Friction || Rolling) {
      f.tx[i] += o.tx[k], f.ty[i] += o.ty[k], f.tz[i] += o.tz[k];
      f.tx[j] += o.partner_tx[k], f.ty[j] += o.partner_ty[k], f.tz[j] += o.partner_tz[k];
    }
    f.ex[i] += o.ex[k], f.ey[i] += o.ey[k], f.ez[i] += o.ez[k];
    f.ex[j] -= o.ex[k], f.ey[j] -= o.ey[k], f.ez[j] -= o.ez[k];
    runaway |= o.excess[k] > 0.0;
  };
  if (c.laws == nullptr) {
    for (std::uint32_t k = 0; k < touching_count; ++k) scatter(k);
  } else {
    // several laws: the results are grouped by law, added in list order all the same
    for (std::uint32_t k = 0; k < touching_count; ++k) o.slot[o.entry[k]] = k;
    for (std::uint32_t q = 0; q < touching_count; ++q) scatter(o.slot[o.all_touching[q]]);
  }
  return runaway;
}

// One particle's contact sums added to sum (tests and single calls; the time loop uses blocks).
template <bool Friction, bool Rolling, bool Hertz = false>
inline void pair_contacts(std::uint32_t i, const ParticleStore& p, NeighbourList& list,
                          const PairConstants& c, ContactSum& sum) {
  thread_local PairBlockScratch scratch;
  ContactSum one;
  pair_contacts_block<Friction, Rolling, false, Hertz>(i, i + 1, p, list, c, scratch, &one);
  sum.fx += one.fx, sum.fy += one.fy, sum.fz += one.fz;
  sum.tx += one.tx, sum.ty += one.ty, sum.tz += one.tz;
  sum.ex += one.ex, sum.ey += one.ey, sum.ez += one.ez;
  sum.runaway |= one.runaway;
}

}  // namespace screendem
