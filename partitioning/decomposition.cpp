#include "partitioning/decomposition.hpp"

#include <algorithm>
#include <cstring>
#include <numeric>
#include <stdexcept>

namespace screendem {
namespace {

// What a ghost carries: enough to find it as a partner and to compute a pair with it (the view
// holds the mass its contacts see; the material picks the pair's law).
struct GhostRecord {
  GlobalId id;
  PartnerView view;
  std::uint16_t material;
};

}  // namespace

Decomposition::Decomposition(Slabs slabs, double ghost_width, Communicator comm,
                             std::optional<std::array<double, 2>> periodic_x)
    : comm_(comm), slabs_(std::move(slabs)), ghost_width_(ghost_width), periodic_x_(periodic_x) {}

void Decomposition::migrate(ParticleStore& p, ContactHistory& history,
                            const std::vector<double>& rank_x) {
  const int me = rank();
  std::vector<std::vector<std::byte>> outgoing(static_cast<std::size_t>(ranks()));
  std::vector<std::uint8_t> keep(p.size(), 1);
  bool any = false;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int to = slabs_.rank_of(rank_x[i]);
    if (to == me) continue;
    keep[i] = 0;
    any = true;
    auto& out = outgoing[static_cast<std::size_t>(to)];
    // the particle, then the history rows it owns
    p.pack(i, out);
    const GlobalId id = p.id[i];
    const auto first = std::lower_bound(history.owner.begin(), history.owner.end(), id);
    const auto last = std::upper_bound(first, history.owner.end(), id);
    append_bytes(out, static_cast<std::uint64_t>(last - first));
    for (auto it = first; it != last; ++it)
      history.pack_row(static_cast<std::size_t>(it - history.owner.begin()), out);
  }
  if (any) p.compact(keep);
  const std::vector<std::byte> received = comm_.exchange(outgoing);
  if (received.empty()) return;
  const std::byte* in = received.data();
  const std::byte* end = in + received.size();
  while (in < end) {
    in = p.unpack(in);
    const auto rows = read_bytes<std::uint64_t>(in);
    for (std::uint64_t k = 0; k < rows; ++k) in = history.unpack_row(in);
  }
  history.sort();
}

void Decomposition::gather_ghosts(ParticleStore& p) {
  // the slab's faces (the outer slabs' are open, or with a periodic x the box's faces, across
  // which the other end's slab is the neighbour)
  const bool first = rank() == 0, last = rank() + 1 == ranks(), around = periodic_x_.has_value();
  const double lower = first && around ? (*periodic_x_)[0] : slab_lower();
  const double upper = last && around ? (*periodic_x_)[1] : slab_upper();
  const bool has_lower = !first || around, has_upper = !last || around;
  // on two ranks around a periodic x both neighbours are the other rank: a particle near both
  // faces goes once (the pairs' minimum image finds it across either)
  const bool one_neighbour = around && ranks() == 2;
  send_lower_.clear();
  send_upper_.clear();
  to_lower_.clear();
  to_upper_.clear();
  for (std::size_t i = p.first_owned; i < p.size(); ++i) {
    const GhostRecord g{p.id[i], p.view[i], p.material_of(i)};
    const bool to_lower = has_lower && p.x[i] < lower + ghost_width_;
    if (to_lower) {
      send_lower_.push_back(static_cast<std::uint32_t>(i));
      append_bytes(to_lower_, g);
    }
    if (has_upper && p.x[i] >= upper - ghost_width_ && !(one_neighbour && to_lower)) {
      send_upper_.push_back(static_cast<std::uint32_t>(i));
      append_bytes(to_upper_, g);
    }
  }
  comm_.swap_with_neighbours(to_lower_, to_upper_, from_lower_bytes_, from_upper_bytes_,
                             periodic_x_.has_value());
  const auto& from_lower = from_lower_bytes_;
  const auto& from_upper = from_upper_bytes_;
  from_lower_ = from_lower.size() / sizeof(GhostRecord);
  from_upper_ = from_upper.size() / sizeof(GhostRecord);
  const std::size_t count = from_lower_ + from_upper_;
  p.insert_ghosts(count);
  for (auto& i : send_lower_) i += static_cast<std::uint32_t>(count);
  for (auto& i : send_upper_) i += static_cast<std::uint32_t>(count);
  std::size_t k = 0;
  for (const auto* bytes : {&from_lower, &from_upper})
    for (const std::byte* in = bytes->data(); in < bytes->data() + bytes->size(); ++k) {
      const auto g = read_bytes<GhostRecord>(in);
      p.id[k] = g.id;
      p.mass[k] = g.view.contact_mass;
      if (p.columns().materials) p.material[k] = g.material;
      p.view[k] = g.view;
      p.x[k] = g.view.x, p.y[k] = g.view.y, p.z[k] = g.view.z;
      p.radius[k] = g.view.radius;
    }
}

void Decomposition::refresh_ghosts(ParticleStore& p) {
  to_lower_.resize(send_lower_.size() * sizeof(PartnerView));
  to_upper_.resize(send_upper_.size() * sizeof(PartnerView));
  for (std::size_t k = 0; k < send_lower_.size(); ++k)
    std::memcpy(&to_lower_[k * sizeof(PartnerView)], &p.view[send_lower_[k]], sizeof(PartnerView));
  for (std::size_t k = 0; k < send_upper_.size(); ++k)
    std::memcpy(&to_upper_[k * sizeof(PartnerView)], &p.view[send_upper_[k]], sizeof(PartnerView));
  comm_.swap_with_neighbours(to_lower_, to_upper_, from_lower_bytes_, from_upper_bytes_,
                             periodic_x_.has_value());
  const auto& from_lower = from_lower_bytes_;
  const auto& from_upper = from_upper_bytes_;
  // (no copy from an empty message: its data() may be null)
  if (!from_lower.empty()) std::memcpy(&p.view[0], from_lower.data(), from_lower.size());
  if (!from_upper.empty()) std::memcpy(&p.view[from_lower_], from_upper.data(), from_upper.size());
}

void Decomposition::find_departed_ghosts(std::vector<std::uint8_t>& keep) {
  // the flags of the particles each neighbour holds as ghosts, in the order it holds them
  to_lower_.resize(send_lower_.size());
  to_upper_.resize(send_upper_.size());
  for (std::size_t k = 0; k < send_lower_.size(); ++k)
    to_lower_[k] = static_cast<std::byte>(keep[send_lower_[k]]);
  for (std::size_t k = 0; k < send_upper_.size(); ++k)
    to_upper_[k] = static_cast<std::byte>(keep[send_upper_[k]]);
  comm_.swap_with_neighbours(to_lower_, to_upper_, from_lower_bytes_, from_upper_bytes_,
                             periodic_x_.has_value());
  if (from_lower_bytes_.size() != from_lower_ || from_upper_bytes_.size() != from_upper_)
    throw std::logic_error("decomposition: a neighbour's ghost flags do not match its ghosts");
  for (std::size_t k = 0; k < from_lower_; ++k)
    keep[k] = static_cast<std::uint8_t>(from_lower_bytes_[k]);
  for (std::size_t k = 0; k < from_upper_; ++k)
    keep[from_lower_ + k] = static_cast<std::uint8_t>(from_upper_bytes_[k]);
}

void Decomposition::renumber_after_removal(const std::vector<std::uint8_t>& keep,
                                           const std::vector<std::uint32_t>& new_index) {
  for (auto* sent : {&send_lower_, &send_upper_}) {
    std::size_t out = 0;
    for (const std::uint32_t i : *sent)
      if (keep[i]) (*sent)[out++] = new_index[i];
    sent->resize(out);
  }
  std::size_t lower = 0, upper = 0;
  for (std::size_t k = 0; k < from_lower_; ++k) lower += keep[k];
  for (std::size_t k = 0; k < from_upper_; ++k) upper += keep[from_lower_ + k];
  from_lower_ = lower, from_upper_ = upper;
}

}  // namespace screendem
