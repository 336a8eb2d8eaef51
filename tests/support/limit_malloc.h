// A scoped count of heap allocations, for tests that assert a claim such as
// "Step allocates nothing" (the idea of Drake's LimitMalloc, written here).
//
//   AllocationCounter counter;          // counts from here, on this thread
//   world.Step(motions);
//   EXPECT_EQ(counter.allocations(), 0u);
//
// limit_malloc.cc replaces the global operator new and delete (every form:
// array, nothrow, aligned, sized), so it must be compiled into the test
// binary itself (listed in its SRCS), never into a library: a binary links
// one replacement at most.
//
// Invariants: only allocations made by the thread that made the counter,
// while it lives, are counted (DDS's or gtest's threads are not); counters
// nest, each seeing everything done during its own lifetime. Only operator
// new is seen, which every standard container and std::string goes through;
// a C library's direct malloc is not.
//
// Thread-safety: a counter belongs to the thread that made it.
#ifndef SWARMPROOF_TESTS_SUPPORT_LIMIT_MALLOC_H_
#define SWARMPROOF_TESTS_SUPPORT_LIMIT_MALLOC_H_

#include <cstddef>
#include <vector>

namespace swarmproof::test_support {

class AllocationCounter {
 public:
  AllocationCounter();
  ~AllocationCounter();
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  // Calls of operator new (any form) on this thread since construction.
  size_t allocations() const;
  // The bytes they asked for.
  size_t bytes() const;

 private:
  size_t allocations_at_start_;
  size_t bytes_at_start_;
};

// Keeps the compiler from proving `p` unused, so that a new/delete pair
// around it cannot be elided (C++14 allows eliding them).
void Escape(const void* p);

// What a counter sees of one push_back into an empty std::vector: 1 in a
// binary whose SRCS list limit_malloc.cc, 0 where the replacement is not in
// effect. Each binary that asserts an allocation claim checks this first, so
// that a 0 elsewhere in it means "allocates nothing", not "counts nothing".
// Inline: in limit_malloc.cc, beside the replacement operators, gcc would see
// the vector's delete meet its own malloc and warn.
inline size_t CountedAllocationsOfOnePushBack() {
  std::vector<int> v;
  AllocationCounter counter;
  v.push_back(1);
  Escape(v.data());
  return counter.allocations();
}

}  // namespace swarmproof::test_support

#endif  // SWARMPROOF_TESTS_SUPPORT_LIMIT_MALLOC_H_
