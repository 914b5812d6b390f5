#pragma once
// An allocator that starts each array at a different offset within a 4 KiB page. Large arrays come
// straight from mmap, all at the same page offset; the thirty-odd per-particle arrays the
// integrator streams through then map to the same L1 sets and alias each other's stores (4K
// aliasing). Measured on the bed benchmark, that made the integration loops the slowest part of the
// step.

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <new>
#include <vector>

namespace screendem {

template <class T>
struct StaggeredAllocator {
  using value_type = T;
  StaggeredAllocator() = default;
  template <class U>
  StaggeredAllocator(const StaggeredAllocator<U>&) {}

  static constexpr std::uintptr_t page = 4096;

  T* allocate(std::size_t n) {
    static std::atomic<unsigned> counter{0};
    // 63 offsets 64 bytes apart, visited in a scattered order; the gap before the data holds the
    // pointer that operator new gave
    const std::size_t shift = 64 * (1 + (counter++ * 29u) % 63u);
    // from the start of a page, so that the offset is the shift whatever the heap gave: small
    // arrays come from the heap at any offset, and two of them could otherwise still alias
    char* raw = static_cast<char*>(::operator new(n * sizeof(T) + page + shift));
    const auto page_start = (reinterpret_cast<std::uintptr_t>(raw) + page - 1) & ~(page - 1);
    char* data = reinterpret_cast<char*>(page_start) + shift;
    reinterpret_cast<void**>(data)[-1] = raw;
    return reinterpret_cast<T*>(data);
  }
  void deallocate(T* p, std::size_t) noexcept {
    ::operator delete(reinterpret_cast<void**>(p)[-1]);
  }
  template <class U>
  bool operator==(const StaggeredAllocator<U>&) const {
    return true;
  }
};

// The container of every hot per-particle and per-entry array.
template <class T>
using HotVector = std::vector<T, StaggeredAllocator<T>>;

}  // namespace screendem
