#include "util/page_allocator.h"

#include <cstdint>

#if defined(__linux__)
#include <sys/mman.h>
#define SWARMPROOF_HAVE_MMAP 1
#endif

namespace swarmproof {
namespace {

constexpr size_t kSmallAlignment = 64;  // a cache line
constexpr size_t kSmallPageBytes = 4096;

constexpr uintptr_t RoundUp(uintptr_t value, uintptr_t multiple) {
  return (value + multiple - 1) / multiple * multiple;
}

}  // namespace

#if SWARMPROOF_HAVE_MMAP

void* AllocatePages(size_t bytes) {
  if (bytes < kHugePageBytes) return ::operator new(bytes, std::align_val_t{kSmallAlignment});
  // Map one huge page more than needed, then unmap the unaligned head and the
  // surplus tail: what stays is [start, start + length), 2 MiB-aligned, so
  // every whole 2 MiB stretch of the block can be one huge page. The length is
  // not rounded up to 2 MiB: that could hold almost 2 MiB the caller never
  // asked for; a partial last stretch just keeps 4 KiB pages.
  const size_t length = RoundUp(bytes, kSmallPageBytes);
  if (length > SIZE_MAX - kHugePageBytes) throw std::bad_alloc();
  void* raw = mmap(nullptr, length + kHugePageBytes, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const uintptr_t begin = reinterpret_cast<uintptr_t>(raw);
  const uintptr_t start = RoundUp(begin, kHugePageBytes);
  if (start > begin) munmap(raw, start - begin);
  const uintptr_t tail = begin + length + kHugePageBytes - (start + length);
  if (tail > 0) munmap(reinterpret_cast<void*>(start + length), tail);
#ifdef MADV_HUGEPAGE
  // Advice only: if the kernel refuses (THP disabled), the pages stay small.
  madvise(reinterpret_cast<void*>(start), length, MADV_HUGEPAGE);
#endif
  return reinterpret_cast<void*>(start);
}

void FreePages(void* p, size_t bytes) noexcept {
  if (bytes < kHugePageBytes) {
    ::operator delete(p, std::align_val_t{kSmallAlignment});
    return;
  }
  munmap(p, RoundUp(bytes, kSmallPageBytes));
}

#else  // no mmap: every block from the aligned operator new

void* AllocatePages(size_t bytes) { return ::operator new(bytes, std::align_val_t{kSmallAlignment}); }

void FreePages(void* p, size_t) noexcept { ::operator delete(p, std::align_val_t{kSmallAlignment}); }

#endif

}  // namespace swarmproof
