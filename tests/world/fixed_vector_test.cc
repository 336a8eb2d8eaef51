#include "world/fixed_vector.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace swarmproof::world {
namespace {

TEST(FixedVectorTest, PushIterateAndClear) {
  FixedVector<int, 3> v;
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(v.capacity(), 3u);
  v.push_back(4);
  v.push_back(5);
  v.push_back(6);
  EXPECT_TRUE(v.full());
  EXPECT_EQ(v.size(), 3u);
  EXPECT_EQ(v.back(), 6);
  EXPECT_EQ(std::vector<int>(v.begin(), v.end()), (std::vector<int>{4, 5, 6}));
  v.pop_back();
  EXPECT_EQ(v.size(), 2u);
  EXPECT_EQ(v[1], 5);
  v.clear();
  EXPECT_TRUE(v.empty());
  EXPECT_EQ(v.begin(), v.end());
}

TEST(FixedVectorTest, GrowBackReusesTheSlotsEarlierContents) {
  FixedVector<std::string, 2> v;
  v.push_back(std::string(100, 'x'));  // longer than any small-string buffer
  const char* buffer = v[0].data();
  v.clear();
  std::string& slot = v.grow_back();
  EXPECT_EQ(v.size(), 1u);
  EXPECT_EQ(slot.size(), 100u);  // still there until overwritten: why refilling need not allocate
  slot.assign("green");
  EXPECT_EQ(v[0], "green");
  EXPECT_EQ(v[0].data(), buffer);  // same heap buffer, reused
}

}  // namespace
}  // namespace swarmproof::world
