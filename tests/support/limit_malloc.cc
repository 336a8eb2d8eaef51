#include "tests/support/limit_malloc.h"

#include <cstdlib>
#include <new>

namespace {

// Plain thread-locals with no constructor: usable from operator new at any
// point of a thread's life, even before main.
thread_local size_t t_active = 0;       // counters alive on this thread
thread_local size_t t_allocations = 0;  // counted while t_active > 0
thread_local size_t t_bytes = 0;

void Note(size_t n) {
  if (t_active == 0) return;
  ++t_allocations;
  t_bytes += n;
}

void* Allocate(size_t n) {
  Note(n);
  return std::malloc(n == 0 ? 1 : n);
}

void* AllocateAligned(size_t n, std::align_val_t alignment) {
  Note(n);
  size_t a = static_cast<size_t>(alignment);
  if (a < sizeof(void*)) a = sizeof(void*);
  void* p = nullptr;
  if (posix_memalign(&p, a, n == 0 ? 1 : n) != 0) return nullptr;
  return p;
}

}  // namespace

namespace swarmproof::test_support {

AllocationCounter::AllocationCounter() : allocations_at_start_(t_allocations), bytes_at_start_(t_bytes) {
  ++t_active;
}

AllocationCounter::~AllocationCounter() { --t_active; }

size_t AllocationCounter::allocations() const { return t_allocations - allocations_at_start_; }

size_t AllocationCounter::bytes() const { return t_bytes - bytes_at_start_; }

void Escape(const void* p) { asm volatile("" : : "g"(p) : "memory"); }

}  // namespace swarmproof::test_support

// ---- The replacements. Throwing forms throw std::bad_alloc as the standard
// ones do; every delete goes to free(), posix_memalign's memory included.

void* operator new(size_t n) {
  if (void* p = Allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n) {
  if (void* p = Allocate(n)) return p;
  throw std::bad_alloc();
}
void* operator new(size_t n, const std::nothrow_t&) noexcept { return Allocate(n); }
void* operator new[](size_t n, const std::nothrow_t&) noexcept { return Allocate(n); }
void* operator new(size_t n, std::align_val_t a) {
  if (void* p = AllocateAligned(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new[](size_t n, std::align_val_t a) {
  if (void* p = AllocateAligned(n, a)) return p;
  throw std::bad_alloc();
}
void* operator new(size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return AllocateAligned(n, a); }
void* operator new[](size_t n, std::align_val_t a, const std::nothrow_t&) noexcept { return AllocateAligned(n, a); }

void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
