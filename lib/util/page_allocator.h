// PageAllocator: the allocator of the core's large flat buffers (a Merkle
// tree's node storage), for containers whose every element is written before
// it is read.
//
// Two costs of std::allocator dominate building a large tree on these
// machines (virtual, where a page fault is dear), and this allocator removes both:
//   - value-initialisation: vector<uint8_t>::resize() zero-fills, touching
//     every page once before the real writes touch it again. construct() here
//     default-initialises, so resize() leaves trivial elements indeterminate.
//   - first touches: each fresh 4 KiB page costs a ~11 us fault. Blocks of at
//     least kHugePageBytes are mapped directly, 2 MiB-aligned, and advised as
//     transparent huge pages, so 2 MiB take one fault instead of 512. This is
//     memory management only: no file is mapped. Where the kernel offers no
//     huge pages the advice is ignored and the block is an ordinary mapping.
// Smaller blocks come from operator new, aligned to a cache line so that no
// 32-byte digest stored at a multiple of 32 straddles two lines.
//
// The allocator is stateless: all instances compare equal.
#ifndef SWARMPROOF_UTIL_PAGE_ALLOCATOR_H_
#define SWARMPROOF_UTIL_PAGE_ALLOCATOR_H_

#include <cstddef>
#include <limits>
#include <new>
#include <type_traits>
#include <utility>

namespace swarmproof {

// Blocks from this size up are mapped and advised as huge pages.
inline constexpr size_t kHugePageBytes = size_t{2} << 20;

// Raw storage for PageAllocator: at least 64-byte aligned. Throws
// std::bad_alloc when the memory cannot be had.
void* AllocatePages(size_t bytes);
// REQUIRES: p came from AllocatePages(bytes), with the same bytes.
void FreePages(void* p, size_t bytes) noexcept;

template <typename T>
class PageAllocator {
 public:
  using value_type = T;

  PageAllocator() noexcept = default;
  template <typename U>
  PageAllocator(const PageAllocator<U>&) noexcept {}  // NOLINT: rebinding is implicit by design

  T* allocate(size_t n) {
    if (n > std::numeric_limits<size_t>::max() / sizeof(T)) throw std::bad_array_new_length();
    return static_cast<T*>(AllocatePages(n * sizeof(T)));
  }
  void deallocate(T* p, size_t n) noexcept { FreePages(p, n * sizeof(T)); }

  // Default-initialisation: no zero-fill for trivial types (see the top).
  template <typename U>
  void construct(U* p) noexcept(std::is_nothrow_default_constructible_v<U>) {
    ::new (static_cast<void*>(p)) U;
  }
  template <typename U, typename... Args>
  void construct(U* p, Args&&... args) {
    ::new (static_cast<void*>(p)) U(std::forward<Args>(args)...);
  }

  friend bool operator==(const PageAllocator&, const PageAllocator&) noexcept { return true; }
};

}  // namespace swarmproof

#endif  // SWARMPROOF_UTIL_PAGE_ALLOCATOR_H_
