#pragma once
// Particle contacts with the screen deck: the wires of the mesh (or a slotted panel's faces and
// walls) and the solid feed plate, found by the O(1) lattice lookup of PHYSICS.md §3 (only wires
// whose index is within reach of x/p and y/p), never by a search over wires. Each contact is the
// wall law of wall_contact.hpp against a body moving rigidly with the deck. On a banana deck the
// lookup runs in the frame of the one panel the centre belongs to (geometry/deck_path.hpp).
//
// A wire contact's tangential spring lives in one of the slots of the particle's block of deck
// springs (particles/spring_pool.hpp: taken at its first contact, given back after its last),
// keyed by the wire (3 * index + kind, plus k key_stride on panel k), so it follows the contact
// from step to step.

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>

#include "solver/contact/wall_contact.hpp"
#include "solver/geometry/deck_path.hpp"
#include "solver/geometry/deck_pose.hpp"
#include "solver/geometry/screen_deck.hpp"

namespace screendem {

// One panel's openings as its contacts look them up: the lattice's pitch along x and pitch_y along
// y (the same for wires), the top (a wire's radius, a slotted panel's half thickness), the wires
// along x per period of the width (periodic) or the last index, the wires' shape and a slotted
// panel's bars (bars along y at x = i pitch and along x at y = j pitch_y, of these half widths).
struct DeckLattice {
  double pitch = 0.0, pitch_y = 0.0, wire_radius = 0.0;
  int wires_across = 0;
  bool square_wires = false;
  double half_bar_x = 0.0, half_bar_y = 0.0;

  static DeckLattice of(const ScreenSpec& s) {
    DeckLattice m;
    m.pitch = s.pitch_x();
    m.pitch_y = s.pitch_y();
    m.wire_radius = s.top();
    m.wires_across = static_cast<int>(std::lround(s.width / m.pitch_y));
    m.square_wires = s.wire_shape == WireShape::square;
    m.half_bar_x = 0.5 * s.bar_x();
    m.half_bar_y = 0.5 * s.bar_y();
    return m;
  }
};

struct DeckConstants {
  // the mesh of the deck (a banana deck: of its first panel, whose plane the feed plate continues);
  // wire_radius: the highest top of its panels, which the reach of every early out covers
  // plate_length: the feed plate's, behind the deck's start (the config's feed_length on the top
  // deck, longer on a lower one: it reaches back to the back wall)
  DeckLattice mesh;
  double wire_radius = 0.0, length = 0.0, plate_length = 0.0;
  int last_cross_wire = 0;  // wires along y at x = i p, i = 0 .. last_cross_wire
  bool periodic_width = true, cross_wires = true, panel = false;  // panel: a slotted panel
  // a banana deck's panels, or a lower deck's (count 1 and framed false: the flat top deck, in its
  // own frame, nothing turned); each panel's mesh starts at its start, its wire keys offset by
  // k key_stride
  bool framed = false;  // the lookup goes through the panels' frames
  // a lower deck that is only lower (one panel, as inclined as the frame, starting at x = 0): the
  // flat deck's lookup, its plane at frame z = offset_z (through the frames it was the same
  // numbers, with a pass over every particle first and the framed lookup's branches)
  double offset_z = 0.0;
  // the feed plate lies in the first panel's frame, which is not the particles' (a lower deck)
  bool plate_framed = false;
  struct Banana {
    static constexpr int most = 8;
    int count = 1;
    std::array<PanelFrame, most> frames{};
    PanelColumns columns;                    // the same, for locate_over_deck
    std::array<DeckLattice, most> meshes{};  // each panel's (the deck's where it has none)
    std::array<int, most> last_cross{};
    std::array<double, most> joint_margin{};  // per reach, see deck_contacts
    // the cross wire at the joint with the next panel is that panel's first (DeckConstants::of)
    std::array<bool, most> joint_wire{};
    std::int32_t key_stride = 0;
  } banana;
  std::uint32_t slots = 0;  // spring slots per particle
  // a multi-deck screen: added to every key of this deck (0 on the top deck), and the keys it spans
  std::int32_t key_offset = 0, key_span = 0;

  // path: the deck's panels in the particles' frame (ScreenSpec::path, or deck_stack.hpp's for a
  // lower deck); key_offset: above every key of the decks before
  static DeckConstants of(const ScreenSpec& s, std::uint32_t slots) {
    return of(s, slots, s.path(), 0);
  }
  static DeckConstants of(const ScreenSpec& s, std::uint32_t slots, const DeckPath& path,
                          std::int32_t key_offset) {
    DeckConstants d;
    d.mesh = DeckLattice::of(s.of_panel(0));
    d.wire_radius = s.highest_top();
    d.length = s.length;
    d.plate_length = s.feed_length;
    d.last_cross_wire = static_cast<int>(std::floor(s.length / d.mesh.pitch * (1.0 + 1e-12)));
    d.periodic_width = s.periodic_width;
    d.cross_wires = s.mesh == MeshKind::square;
    d.panel = s.panel();
    // above every key of one panel: 8 per opening of a slotted panel, 3 per wire, over the
    // deck's whole length in the finest panel's lattice
    std::int32_t stride = 0;
    for (std::size_t k = 0; k < s.panel_count(); ++k) {
      const DeckLattice m = DeckLattice::of(s.of_panel(k));
      const auto cross = static_cast<int>(std::floor(s.length / m.pitch * (1.0 + 1e-12)));
      stride = std::max(stride, 8 * (cross + 2) * (m.wires_across + 2));
    }
    const bool only_lower = path.flat() && !path.panels.empty() && path.panels[0].sin_turn == 0.0 &&
                            path.panels[0].cos_turn == 1.0 && path.panels[0].origin_x == 0.0;
    d.offset_z = only_lower ? path.panels[0].origin_z : 0.0;
    d.framed = !path.in_own_frame() && !only_lower;
    if (d.framed) {
      d.banana.count = static_cast<int>(path.panels.size());
      for (int k = 0; k < d.banana.count; ++k) {
        d.banana.frames[k] = path.panels[k];
        const DeckLattice& m = d.banana.meshes[k] = DeckLattice::of(s.of_panel(k));
        // a joined panel's cross wire at its end (a whole number of pitches) is the next
        // panel's first: seen from either panel under that one's key, so that a contact with it
        // keeps its spring across the switch (joint_wire; a slotted panel keeps its end bar)
        const PanelFrame& f = path.panels[k];
        const bool joined = k + 1 < d.banana.count;
        int last_cross = static_cast<int>(std::floor(f.length / m.pitch * (1.0 + 1e-12)));
        d.banana.joint_wire[k] = joined && d.cross_wires && !d.panel;
        if (d.banana.joint_wire[k] && f.length - last_cross * m.pitch <= 1e-9 * m.pitch)
          --last_cross;
        d.banana.last_cross[k] = last_cross;
        // tan of the turn to the next panel: sin(b - a) / cos(b - a) from both panels' turns
        const PanelFrame& g = joined ? path.panels[k + 1] : f;
        const double to_next = (g.sin_turn * f.cos_turn - g.cos_turn * f.sin_turn) /
                               (g.cos_turn * f.cos_turn + g.sin_turn * f.sin_turn);
        d.banana.joint_margin[k] = 2.0 * (std::fabs(f.sin_turn) + std::fabs(to_next)) + 1.0;
      }
      d.banana.columns = path.columns;
      d.banana.key_stride = stride;
      const PanelFrame& first = path.panels[0];
      d.plate_framed = first.origin_z != 0.0 || first.sin_turn != 0.0;
      if (d.plate_framed) d.plate_length = path.plate_length(s.feed_length);
    }
    d.key_offset = key_offset;
    d.key_span = stride * d.banana.count + 8;
    d.slots = slots;
    return d;
  }
  // Wires one sphere of radius r can touch at once: those within r + d_w/2 in x and in y. A
  // panel: an opening's four walls or a face, and the feed plate.
  static std::uint32_t slots_for(const ScreenSpec& s, double max_radius) {
    if (s.panel()) return 6;
    std::uint32_t slots = 0;  // of the panel that needs most
    for (std::size_t k = 0; k < s.panel_count(); ++k) {
      const ScreenSpec m = s.of_panel(k);
      const double reach = max_radius + m.wire_radius();
      const auto per_axis = static_cast<std::uint32_t>(std::floor(2.0 * reach / m.pitch())) + 1;
      // + the feed plate
      slots = std::max(slots, (s.mesh == MeshKind::square ? 2 : 1) * per_axis + 1);
    }
    return slots;
  }
};

// A slotted panel: the slab |z| <= t/2 from x = 0 to L minus its openings. A centre over solid
// material touches the top face (or the bottom one, from below); a centre over an opening touches
// that opening's walls, each at its nearest point (the rim from above). touch(key, dx, dy, dz):
// the vector from the nearest point of a surface to the centre. Keys: 3 the top face (the feed
// plate's), 2 the bottom face, 8 * opening + 4 + side a wall.
template <class Touch>
inline void panel_contacts(const DeckConstants& d, const DeckLattice& m, double length,
                           int last_cross, bool joined, double x, double y, double z,
                           Touch&& touch) {
  const double px = m.pitch, py = m.pitch_y, hx = m.half_bar_x, hy = m.half_bar_y;
  const double ht = m.wire_radius;
  // above a banana deck's joint, past this panel's end: the edge of its top face
  if (joined && x > length) return touch(3, x - length, 0.0, z - ht);
  if (!(x > 0.0 && x <= length)) return;  // the feed plate's, or past the discharge
  // the opening whose cell holds the centre: cross bars at x = i px, side bars at y = j py
  const int i = static_cast<int>(std::floor(x / px)), j = static_cast<int>(std::floor(y / py));
  const double x0 = i * px + hx, x1 = (i + 1) * px - hx, y0 = j * py + hy, y1 = (j + 1) * py - hy;
  const bool last = i >= last_cross;  // no cross bar downstream: open to the discharge
  const bool over_solid = x < x0 || (x > x1 && !last) || y < y0 || y > y1;
  if (over_solid) {
    if (z >= 0.0)
      touch(3, 0.0, 0.0, z - ht);
    else
      touch(2, 0.0, 0.0, z + ht);
    return;
  }
  int column = j;
  if (d.periodic_width) {
    column = j % m.wires_across;
    if (column < 0) column += m.wires_across;
  }
  const std::int32_t key = 8 * (i * (m.wires_across + 1) + column) + 4;
  const double dz = z - std::clamp(z, -ht, ht);
  touch(key, x - x0, 0.0, dz);
  if (!last) touch(key + 1, x - x1, 0.0, dz);
  if (d.periodic_width || j >= 0) touch(key + 2, 0.0, y - y0, dz);
  if (d.periodic_width || j + 1 <= m.wires_across) touch(key + 3, 0.0, y - y1, dz);
}

// Where particles first .. first + n are over a framed deck (d.framed): the panel below each
// centre by x and the centre's height above it (locate_on_panels), in one vectorised pass before
// their contacts. Looked up inside the contacts, the answer came late for the branches that wait
// on it: the banana deck's contacts took 40 % longer than the flat deck's.
// Rocks: the deck rocks (each centre turned into the deck frame, DeckPose::to_deck).
template <int Panels, bool Rocks>
inline void locate_over_panels(const PanelColumns& columns, const double* __restrict x,
                               const double* __restrict z, const DeckPose& pose, std::uint32_t n,
                               std::int32_t* __restrict panel, double* __restrict height) {
  const PanelColumns c = columns;  // a local copy: no store in the loop can change it
  const double shift_x = pose.shift_x, shift_z = pose.shift_z, px = pose.pivot_x, pz = pose.pivot_z,
               cos_a = pose.cos_angle, sin_a = pose.sin_angle;
#pragma omp simd
  for (std::uint32_t k = 0; k < n; ++k) {
    int below;
    double path, xd = x[k] - shift_x, zd = z[k] - shift_z;
    if constexpr (Rocks) DeckPose::unturn(cos_a, sin_a, px, pz, xd, zd);
    locate_on_panels<Panels>(c, xd, zd, below, path, height[k]);
    panel[k] = below;
  }
}

inline void locate_over_deck(const DeckConstants& d, const DeckPose& deck, const ParticleStore& p,
                             std::uint32_t first, std::uint32_t n, std::int32_t* panel,
                             double* height) {
  with_panel_count(d.banana.columns.count, [&](auto panels) {
    constexpr int count = decltype(panels)::value;
    if (deck.rocks)
      locate_over_panels<count, true>(d.banana.columns, p.x.data() + first, p.z.data() + first,
                                      deck, n, panel, height);
    else
      locate_over_panels<count, false>(d.banana.columns, p.x.data() + first, p.z.data() + first,
                                       deck, n, panel, height);
  });
}

// The contacts of particle i with one deck. used (bit q: slot q holds a contact of this step)
// carries over the decks of a multi-deck screen; release_unused_deck_slots ends the particle's
// step. Framed: d.framed (the lookup through the panels' frames), a template argument so that
// each kind of deck gets its own inlined lookup (both in one function made the banana deck's
// lookup a call per candidate); below and above: the particle's panel and height over it from
// locate_over_deck (Framed only); Rocks: the deck rocks (deck.rocks; a template argument so that
// a deck that does not rock has none of its arithmetic or branches).
template <bool Friction, bool Rolling, bool Framed, bool Hertz = false, bool Rocks = false>
inline void deck_contacts(std::uint32_t i, const DeckConstants& d, const DeckPose& deck,
                          ParticleStore& p, const WallConstants& c, ContactSum& sum,
                          std::uint32_t& used, std::size_t below = 0, double above = 0.0) {
  // reach: of the highest top of the deck's panels (each panel's mesh looks with its own)
  const double r = p.radius[i], reach = r + d.wire_radius;
  // position relative to the deck at rest
  double deck_x = p.x[i] - deck.shift_x, deck_z = p.z[i] - deck.shift_z;
  if constexpr (Rocks)
    DeckPose::unturn(deck.cos_angle, deck.sin_angle, deck.pivot_x, deck.pivot_z, deck_x, deck_z);
  if constexpr (!Framed) deck_z -= d.offset_z;  // above this deck's plane (a lower deck's)
  const double y = p.y[i] - deck.shift_y;
  // out of reach of the mesh (below) and of an unframed feed plate (within a reach of z = 0):
  // nothing to touch, so none of the lookup's set-up either (most of a bed is above its bottom
  // layer; the set-up cost as much as the lookup)
  const bool near_plane = deck_z < reach && deck_z > -2.0 * reach;
  // over a banana deck a centre within two reaches of its panel may touch the next panel's wires
  // near a joint; away from the joints (and on a deck of one panel) what is a reach above its
  // panel touches nothing. Away from them it is its panel's (panel_of's answer, found without a
  // search): its start is behind the centre if x - origin_x > 2 reach |sin turn|, the next
  // panel's ahead if x_end - x > 2 reach (|sin turn| + tan(turn between them)); a reach more for
  // round-off
  bool near_a_joint = false;
  if constexpr (Framed) {
    const PanelFrame& under = d.banana.frames[below];
    const double margin = d.banana.joint_margin[below] * reach;
    near_a_joint =
        (below > 0 && deck_x - under.origin_x < margin) ||
        (below + 1 < static_cast<std::size_t>(d.banana.count) && under.x_end - deck_x < margin);
  }
  const double up = near_a_joint ? 2.0 * reach : reach;
  const bool near_mesh = Framed ? above < up && above > -2.0 * reach : near_plane;
  // a lower deck's plate lies in its first panel's plane: over that panel, out of the mesh's
  // reach is out of the plate's
  if (!near_mesh && (d.plate_framed ? below == 0 : !near_plane)) return;
  // the particle's springs (none before its first contact: a block is taken then)
  std::int32_t* keys = nullptr;
  double* springs = nullptr;
  if constexpr (Friction) {
    if (const std::uint32_t block = p.deck_block[i]; block != SpringPool::no_block)
      keys = p.deck_springs.keys(block), springs = p.deck_springs.springs(block);
  }
  // the panel of a banana deck being looked at (none: the first, whose frame is the deck's), the
  // centre's height above it and that panel's top
  const PanelFrame* turned = nullptr;
  double height = deck_z, top = d.mesh.wire_radius;

  // one candidate: dx, dy, dz from the body's core (wire axis, box or plate surface) to the centre,
  // in the frame of the panel looked at
  auto touch = [&](std::int32_t key, double dx, double dy, double dz, double core_radius) {
    key += d.key_offset;
    const double distance2 = dx * dx + dy * dy + dz * dz;
    const double contact = r + core_radius;
    if (!(distance2 < contact * contact)) return;
    double distance = std::sqrt(distance2), nx, ny, nz, overlap;
    if (distance > 1e-9 * r) {
      nx = dx / distance, ny = dy / distance, nz = dz / distance;
      overlap = contact - distance;
    } else {  // centre inside a square wire: push up through its top face
      nx = 0.0, ny = 0.0, nz = 1.0;
      overlap = r + (top - height);
    }
    if (turned) {
      const Eigen::Vector3d n = turned->to_frame({nx, ny, nz});
      nx = n.x(), ny = n.y(), nz = n.z();
    }
    // the deck's velocity at the point touched (lever arm r - overlap / 2 from the centre)
    double ux = deck.velocity_x, uz = deck.velocity_z;
    if constexpr (Rocks) {
      deck.turn_to_lab(nx, nz);
      const double arm = r - 0.5 * overlap;
      deck.velocity_at(p.x[i] - arm * nx, p.z[i] - arm * nz, ux, uz);
    }
    double scratch[3] = {0.0, 0.0, 0.0};
    double* spring = scratch;
    if constexpr (Friction) {
      if (!keys) {  // its first contact (with this deck or the one above it, this step)
        const std::uint32_t block = p.deck_block[i] = p.deck_springs.take();
        keys = p.deck_springs.keys(block), springs = p.deck_springs.springs(block);
      }
      std::uint32_t q = 0;
      while (q < d.slots && keys[q] != key) ++q;
      if (q == d.slots) {  // a new contact takes a free slot
        q = 0;
        while (q < d.slots && (keys[q] != 0 || (used >> q & 1u))) ++q;
        if (q < d.slots) {
          keys[q] = key;
          springs[3 * q] = springs[3 * q + 1] = springs[3 * q + 2] = 0.0;
        }
      }
      if (q < d.slots) {
        used |= 1u << q;
        spring = &springs[3 * q];
      }
    }
    surface_contact<Friction, Rolling, Hertz>(i, nx, ny, nz, overlap, ux, deck.velocity_y, uz,
                                              spring, p, c, sum);
  };

  // the mesh m of one panel: x along it from its start, z above it; its keys offset by `keyed`;
  // next: the next panel's mesh when its first cross wire is this panel's joint wire
  // inlined: a call per particle here cost the flat deck 6-10 % (bench_screen)
  auto mesh = [&](const DeckLattice& lattice, double x, double z, double length, int last_cross,
                  bool joined, const DeckLattice* next, std::int32_t keyed)
      __attribute__((always_inline)) {
    // a copy: the compiler cannot tell that the contacts' stores leave the deck's constants alone
    const DeckLattice m = lattice;
    const double rw = m.wire_radius, wire_reach = r + rw;
    top = rw;
    if (d.panel) {
      if (z < wire_reach && z > -wire_reach)
        panel_contacts(d, m, length, last_cross, joined, x, y, z,
                       [&](std::int32_t key, double dx, double dy, double dz) {
                         touch(key + keyed, dx, dy, dz, 0.0);
                       });
      return;
    }
    if (!(z < wire_reach)) return;
    const double pitch = m.pitch;
    // wires along x at y = j p, from x = 0 to L
    const int j_first = static_cast<int>(std::ceil((y - wire_reach) / pitch));
    const int j_last = static_cast<int>(std::floor((y + wire_reach) / pitch));
    const double cx = std::clamp(x, 0.0, length);
    for (int j = j_first; j <= j_last; ++j) {
      int index = j;
      if (d.periodic_width) {
        index = j % m.wires_across;
        if (index < 0) index += m.wires_across;
      } else if (j < 0 || j > m.wires_across) {
        continue;
      }
      const double wy = j * pitch;
      const std::int32_t key = 3 * index + 1 + keyed;
      if (m.square_wires)
        touch(key, x - cx, y - std::clamp(y, wy - rw, wy + rw), z - std::clamp(z, -rw, rw), 0.0);
      else
        touch(key, x - cx, y - wy, z, rw);
    }
    // wires along y at x = i p
    if (d.cross_wires) {
      auto cross_wire = [&](double rc, bool square, double wx, std::int32_t key) {
        if (square)
          touch(key, x - std::clamp(x, wx - rc, wx + rc), 0.0, z - std::clamp(z, -rc, rc), 0.0);
        else
          touch(key, x - wx, 0.0, z, rc);
      };
      const int i_first = std::max(0, static_cast<int>(std::ceil((x - wire_reach) / pitch)));
      const int i_last =
          std::min(last_cross, static_cast<int>(std::floor((x + wire_reach) / pitch)));
      for (int k = i_first; k <= i_last; ++k)
        cross_wire(rw, m.square_wires, k * pitch, 3 * k + 2 + keyed);
      // a banana panel's joint: the next panel's first cross wire (of its mesh), within reach of
      // a centre that still belongs to this panel (its key the next panel's, so that the contact
      // goes on across the switch)
      if (next && x + r + next->wire_radius > length)
        cross_wire(next->wire_radius, next->square_wires, length, 2 + keyed + d.banana.key_stride);
    }
  };

  if constexpr (!Framed) {
    // (well below it, on a lower deck, it touches none)
    if (near_mesh) mesh(d.mesh, deck_x, deck_z, d.length, d.last_cross_wire, false, nullptr, 0);
  } else {
    // the one panel the centre belongs to (DeckPath::panel_of), in its own frame; out of the band
    // above the panel below it (near_mesh) it touches none
    const auto count = static_cast<std::size_t>(d.banana.count);
    if (near_mesh) {
      const auto k = static_cast<int>(
          near_a_joint ? panel_of(d.banana.frames, count, below, deck_x, deck_z) : below);
      const PanelFrame& f = d.banana.frames[k];
      turned = f.sin_turn == 0.0 ? nullptr : &f;
      height = f.height(deck_x, deck_z);
      mesh(d.banana.meshes[k], f.path(deck_x, deck_z) - f.path_start, height, f.length,
           d.banana.last_cross[k], k + 1 < d.banana.count,
           d.banana.joint_wire[k] ? &d.banana.meshes[k + 1] : nullptr, k * d.banana.key_stride);
      turned = nullptr;
      height = deck_z;
    }
  }
  // the feed plate: its top face at the first panel's top, from x = -plate_length to 0 (a panel
  // takes over at x = 0, in the same plane)
  const double rw = top = d.mesh.wire_radius;
  if (!d.plate_framed) {
    if (deck_z < reach && d.plate_length > 0.0 && (d.panel ? deck_x <= 0.0 : deck_x < r))
      touch(3, deck_x - std::clamp(deck_x, -d.plate_length, 0.0), 0.0, deck_z - rw, 0.0);
  } else {  // a lower deck's, in its first panel's frame
    const PanelFrame& f = d.banana.frames[0];
    const double px = f.path(deck_x, deck_z), pz = f.height(deck_x, deck_z);
    if (pz < reach && pz > -reach && d.plate_length > 0.0 && (d.panel ? px <= 0.0 : px < r)) {
      turned = f.sin_turn == 0.0 ? nullptr : &f;
      height = pz;
      touch(3, px - std::clamp(px, -d.plate_length, 0.0), 0.0, pz - rw, 0.0);
      turned = nullptr;
      height = deck_z;
    }
  }
}

// After every deck's contacts of particle i: the springs of the contacts that ended are freed (the
// whole block, back to the pool, when none is left), and the slots used this step are the ones it
// holds. Inlined: a call per particle (the pool's free list made it too big for the compiler to
// inline by itself) cost the flat deck 3 % (perf record of bench_screen).
template <bool Friction>
[[gnu::always_inline]] inline void release_unused_deck_slots(std::uint32_t i, ParticleStore& p,
                                                             std::uint32_t used) {
  if constexpr (Friction) {
    std::uint32_t& held = p.deck_held[i];
    if (std::uint32_t ended = held & ~used; ended != 0) {
      std::uint32_t& block = p.deck_block[i];
      for (; ended != 0; ended &= ended - 1)
        p.deck_springs.free_slot(block, static_cast<std::size_t>(std::countr_zero(ended)));
      if (used == 0) {  // its slots all free now
        p.deck_springs.give_back(block);
        block = SpringPool::no_block;
      }
    }
    held = used;
  }
}

}  // namespace screendem
