#include "view/client_queue.h"

#include <gtest/gtest.h>

#include <string>

namespace swarmproof::view {
namespace {

TEST(ClientQueueTest, HoldsInOrderWithinItsBounds) {
  ClientQueue q(ClientLimits{.max_clients = 2, .max_queued_bytes = 100, .max_queued_messages = 3});
  EXPECT_TRUE(q.Push("a"));
  EXPECT_TRUE(q.Push("bb"));
  EXPECT_EQ(q.bytes(), 3u);
  EXPECT_EQ(*q.Pop(), "a");
  EXPECT_EQ(*q.Pop(), "bb");
  EXPECT_FALSE(q.Pop().has_value());
  EXPECT_EQ(q.bytes(), 0u);
  EXPECT_FALSE(q.overflowed());
}

TEST(ClientQueueTest, AClientThatStopsReadingIsCutOffNotBuffered) {
  ClientQueue bytes(ClientLimits{.max_clients = 2, .max_queued_bytes = 100, .max_queued_messages = 1000});
  size_t pushed = 0;
  while (bytes.Push(std::string(30, 'x'))) ++pushed;
  EXPECT_EQ(pushed, 3u);
  EXPECT_TRUE(bytes.overflowed());
  EXPECT_EQ(bytes.bytes(), 0u);  // the memory goes at once
  EXPECT_LE(bytes.peak_bytes(), 100u);
  EXPECT_FALSE(bytes.Push("y"));  // for good
  ClientQueue count(ClientLimits{.max_clients = 2, .max_queued_bytes = 1 << 20, .max_queued_messages = 2});
  EXPECT_TRUE(count.Push("1"));
  EXPECT_TRUE(count.Push("2"));
  EXPECT_FALSE(count.Push("3"));
  EXPECT_TRUE(count.overflowed());
}

TEST(ClientQueueTest, AdmitsUpToTheClientBound) {
  const ClientLimits l{.max_clients = 2};
  EXPECT_TRUE(CanAdmit(l, 0));
  EXPECT_TRUE(CanAdmit(l, 1));
  EXPECT_FALSE(CanAdmit(l, 2));
}

}  // namespace
}  // namespace swarmproof::view
