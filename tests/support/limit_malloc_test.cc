// The allocation counter itself: it sees what it must (the control every
// allocation claim relies on), only on its own thread, and nests.
#include "tests/support/limit_malloc.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <new>
#include <string>
#include <thread>
#include <vector>

namespace swarmproof::test_support {
namespace {

TEST(AllocationCounterTest, CatchesAVectorPushBack) {
  std::vector<int> v;
  AllocationCounter counter;
  v.push_back(1);
  Escape(v.data());
  EXPECT_EQ(counter.allocations(), 1u);
  EXPECT_GE(counter.bytes(), sizeof(int));
}

TEST(AllocationCounterTest, CountsNothingWhenNothingIsAllocated) {
  std::vector<int> v;
  v.reserve(8);
  AllocationCounter counter;
  for (int i = 0; i < 8; ++i) v.push_back(i);
  Escape(v.data());
  EXPECT_EQ(counter.allocations(), 0u);
  EXPECT_EQ(counter.bytes(), 0u);
}

TEST(AllocationCounterTest, CatchesEveryFormOfNew) {
  AllocationCounter counter;
  int* a = new int(1);
  int* b = new int[3];
  int* c = new (std::nothrow) int(2);
  struct alignas(64) Wide {
    char bytes[64];
  };
  auto* d = new Wide;
  auto* e = new Wide[2];
  Escape(a), Escape(b), Escape(c), Escape(d), Escape(e);
  EXPECT_EQ(counter.allocations(), 5u);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(d) % 64, 0u);
  EXPECT_EQ(reinterpret_cast<uintptr_t>(e) % 64, 0u);
  delete a;
  delete[] b;
  delete c;
  delete d;
  delete[] e;
}

TEST(AllocationCounterTest, CatchesAStringBeyondTheSmallStringBuffer) {
  std::string s = "short";
  AllocationCounter counter;
  s = "a colour name too long for the small-string buffer";
  Escape(s.data());
  EXPECT_EQ(counter.allocations(), 1u);
}

TEST(AllocationCounterTest, IgnoresOtherThreads) {
  AllocationCounter counter;
  std::unique_ptr<int> elsewhere;
  std::thread t([&] {
    AllocationCounter theirs;
    elsewhere = std::make_unique<int>(7);
    EXPECT_EQ(theirs.allocations(), 1u);
  });
  const size_t before_join = counter.allocations();  // std::thread's own state was allocated here
  t.join();
  EXPECT_EQ(counter.allocations(), before_join);
  EXPECT_EQ(*elsewhere, 7);
}

TEST(AllocationCounterTest, Nests) {
  AllocationCounter outer;
  auto a = std::make_unique<int>(1);
  {
    AllocationCounter inner;
    auto b = std::make_unique<int>(2);
    Escape(b.get());
    EXPECT_EQ(inner.allocations(), 1u);
  }
  Escape(a.get());
  EXPECT_EQ(outer.allocations(), 2u);
}

TEST(AllocationCounterTest, NothingCountedOutsideAScope) {
  size_t seen = 0;
  {
    AllocationCounter first;
    seen = first.allocations();
  }
  auto unseen = std::make_unique<int>(3);  // no counter alive: not counted anywhere
  Escape(unseen.get());
  AllocationCounter second;
  EXPECT_EQ(second.allocations(), 0u);
  EXPECT_EQ(seen, 0u);
}

}  // namespace
}  // namespace swarmproof::test_support
