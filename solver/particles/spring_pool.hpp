#pragma once
// The tangential springs of the particles' contacts with a surface, kept for the particles that
// touch it only: a block of `slots` (key, spring) per such particle, taken from the pool at its
// first contact and given back when its last one ends. A block for every particle cost the screen
// section 149 B per particle against the deck, most of its bed being above the bottom layer.
// The deck (contact/deck_contact.hpp) keys each slot by the wire or panel it touches, key 0 a free
// slot; the plane walls (contact/wall_contact.hpp) keep wall w's spring in slot w and no key. A
// block in the pool's free list is all zeros.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "solver/particles/capacity.hpp"
#include "solver/particles/staggered_allocator.hpp"

namespace screendem {

class SpringPool {
 public:
  // The block a particle holds: 0 for none, so that a particle added with zeros holds none.
  static constexpr std::uint32_t no_block = 0;

  explicit SpringPool(std::size_t slots = 0) : slots_(slots) {}
  std::size_t slots() const { return slots_; }

  // A block whose slots are all free.
  std::uint32_t take() {
    if (free_.empty()) return grow();
    const std::uint32_t block = free_.back();
    free_.pop_back();
    return block;
  }
  // Puts a block whose slots are all free back in the pool.
  void give_back(std::uint32_t block) { free_.push_back(block); }
  // Frees slot q of the block (key 0, spring zero).
  void free_slot(std::uint32_t block, std::size_t q) {
    keys(block)[q] = 0;
    double* s = springs(block) + 3 * q;
    s[0] = s[1] = s[2] = 0.0;
  }
  // Frees every slot of the block and puts it back (a particle that leaves: its slots in use are
  // not known here).
  void clear_and_give_back(std::uint32_t block) {
    for (std::size_t q = 0; q < slots_; ++q) free_slot(block, q);
    give_back(block);
  }
  // Bytes of one block's keys and springs (what a particle carries to another rank or into a
  // checkpoint, ParticleStore::pack).
  std::size_t block_bytes() const { return slots_ * (sizeof(std::int32_t) + 3 * sizeof(double)); }
  // The block's keys (slots of them) and springs (3 per slot, m).
  std::int32_t* keys(std::uint32_t block) { return &key_[(block - 1) * slots_]; }
  double* springs(std::uint32_t block) { return &shear_[3 * (block - 1) * slots_]; }
  const std::int32_t* keys(std::uint32_t block) const { return &key_[(block - 1) * slots_]; }
  const double* springs(std::uint32_t block) const { return &shear_[3 * (block - 1) * slots_]; }

  // Blocks taken and not given back.
  std::size_t blocks_in_use() const {
    return (slots_ == 0 ? 0 : key_.size() / slots_) - free_.size();
  }
  std::size_t allocated_bytes() const { return screendem::allocated_bytes(key_, shear_, free_); }

 private:
  // One more block, all zeros (the arrays growing by an eighth, capacity.hpp); out of line, so
  // that the contacts that take a block inline only the free list.
  [[gnu::noinline]] std::uint32_t grow() {
    const std::size_t blocks = key_.size() / slots_ + 1;
    reserve_with_slack(key_, blocks * slots_);
    reserve_with_slack(shear_, 3 * blocks * slots_);
    reserve_with_slack(free_, blocks);
    key_.resize(blocks * slots_, 0);
    shear_.resize(3 * blocks * slots_, 0.0);
    return static_cast<std::uint32_t>(blocks);
  }

  std::size_t slots_;
  HotVector<std::int32_t> key_;
  HotVector<double> shear_;
  std::vector<std::uint32_t> free_;
};

}  // namespace screendem
