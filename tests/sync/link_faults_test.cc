#include "sync/link_faults.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace swarmproof {
namespace {

// Beacons tagged by index, so a test can tell which message came out.
PeerMessage Tagged(uint64_t tag) {
  Beacon b;
  b.from = 7;
  b.index = tag;
  return b;
}

uint64_t TagOf(const PeerMessage& m) { return std::get<Beacon>(m).index; }

LinkFaultConfig Delay(double mean, double max, uint64_t seed = 1) {
  LinkFaultConfig c;
  c.mean_delay_ms = mean;
  c.max_delay_ms = max;
  c.seed = seed;
  return c;
}

// Submits `count` messages, one every `gap_ms`, and takes due messages every
// millisecond until the queue is empty. Returns tag -> (submitted, released).
std::map<uint64_t, std::pair<uint64_t, uint64_t>> Drive(LinkFaults& f, uint64_t count, uint64_t gap_ms,
                                                       std::vector<uint64_t>* order = nullptr) {
  std::map<uint64_t, std::pair<uint64_t, uint64_t>> times;
  uint64_t next_tag = 0;
  for (uint64_t now = 0; next_tag < count || f.queued() > 0; ++now) {
    if (next_tag < count && now == next_tag * gap_ms) {
      times[next_tag].first = now;
      f.Submit(Tagged(next_tag++), now);
    }
    for (const PeerMessage& m : f.TakeDue(now)) {
      times[TagOf(m)].second = now;
      if (order != nullptr) order->push_back(TagOf(m));
    }
    if (now > 10'000'000) {
      ADD_FAILURE() << "queue never drained";
      break;
    }
  }
  return times;
}

TEST(LinkFaultsTest, NoFaultsReleasesEverythingAtOnceInOrder) {
  LinkFaults f(LinkFaultConfig{});
  f.Submit(Tagged(1), 100);
  f.Submit(Tagged(2), 100);
  EXPECT_EQ(f.NextDueMs(), std::optional<uint64_t>(100));
  auto out = f.TakeDue(100);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(TagOf(out[0]), 1u);
  EXPECT_EQ(TagOf(out[1]), 2u);
  EXPECT_EQ(f.NextDueMs(), std::nullopt);
  EXPECT_EQ(f.counters().released, 2u);
  EXPECT_EQ(f.counters().total_delay_ms, 0u);
}

TEST(LinkFaultsTest, DelaysStayWithinTheBoundAndKeepSubmissionOrder) {
  LinkFaults f(Delay(50, 120));
  std::vector<uint64_t> order;
  // Messages 5 ms apart with delays of ~50 ms: later ones would often
  // overtake earlier ones if the queue did not hold them.
  auto times = Drive(f, 2000, 5, &order);
  ASSERT_EQ(order.size(), 2000u);
  for (uint64_t k = 0; k < order.size(); ++k) EXPECT_EQ(order[k], k) << "released out of order";
  uint64_t longest = 0;
  for (const auto& [tag, t] : times) {
    ASSERT_GE(t.second, t.first);
    longest = std::max(longest, t.second - t.first);
  }
  EXPECT_LE(longest, 120u);
  EXPECT_EQ(f.counters().max_delay_ms, longest);
  // Exponential draws past 120 ms (e^-2.4, about 9%) are cut, and waiting for
  // an earlier message adds a little: the bound is reached.
  EXPECT_EQ(longest, 120u);
}

TEST(LinkFaultsTest, SparseMessagesHaveTheRequestedMeanDelay) {
  // Messages 1 s apart never wait for each other, so each delay is its own
  // draw: the mean of an exponential of mean 40 cut at 400 is 40 (1 - e^-10).
  LinkFaults f(Delay(40, 400, 9));
  auto times = Drive(f, 4000, 1000);
  double sum = 0, below_mean = 0;
  for (const auto& [tag, t] : times) {
    const double d = static_cast<double>(t.second - t.first);
    sum += d;
    below_mean += d < 40 ? 1 : 0;
  }
  const double mean = sum / static_cast<double>(times.size());
  EXPECT_NEAR(mean, 40.0, 2.5);
  // An exponential has 1 - e^-1 (63%) of its mass below its mean; a uniform
  // or constant delay of the same mean would not.
  EXPECT_NEAR(below_mean / static_cast<double>(times.size()), 1 - std::exp(-1.0), 0.03);
  EXPECT_EQ(f.counters().released, 4000u);
}

TEST(LinkFaultsTest, NothingIsReleasedBeforeItIsDue) {
  LinkFaults f(Delay(30, 100, 3));
  f.Submit(Tagged(0), 1000);
  const auto due = f.NextDueMs();
  ASSERT_TRUE(due.has_value());
  ASSERT_GE(*due, 1000u);
  ASSERT_LE(*due, 1100u);
  if (*due > 1000) {
    EXPECT_TRUE(f.TakeDue(*due - 1).empty());
  }
  EXPECT_EQ(f.TakeDue(*due).size(), 1u);
}

TEST(LinkFaultsTest, SameSeedSameFaultsOtherSeedOtherFaults) {
  auto run = [](uint64_t seed) {
    LinkFaultConfig c = Delay(25, 100, seed);
    c.drop_probability = 0.2;
    LinkFaults f(c);
    std::vector<uint64_t> order;
    auto times = Drive(f, 500, 7, &order);
    std::vector<std::pair<uint64_t, uint64_t>> released;
    for (uint64_t tag : order) released.push_back({tag, times[tag].second});
    return released;
  };
  const auto a = run(42), b = run(42), c = run(43);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(LinkFaultsTest, DropsTheRequestedShareAndCountsEveryMessageOnce) {
  LinkFaultConfig c;
  c.drop_probability = 0.2;
  c.seed = 5;
  LinkFaults f(c);
  for (uint64_t k = 0; k < 10000; ++k) f.Submit(Tagged(k), k);
  const auto out = f.TakeDue(10000);
  EXPECT_EQ(f.counters().submitted, 10000u);
  EXPECT_EQ(f.counters().dropped + f.counters().released, 10000u);
  EXPECT_EQ(out.size(), f.counters().released);
  EXPECT_NEAR(static_cast<double>(f.counters().dropped) / 10000.0, 0.2, 0.015);
  for (size_t k = 1; k < out.size(); ++k) EXPECT_LT(TagOf(out[k - 1]), TagOf(out[k]));
}

TEST(LinkFaultsTest, DropEverythingDeliversNothing) {
  LinkFaultConfig c;
  c.drop_probability = 1;
  LinkFaults f(c);
  for (uint64_t k = 0; k < 100; ++k) f.Submit(Tagged(k), k);
  EXPECT_TRUE(f.TakeDue(1000).empty());
  EXPECT_EQ(f.counters().dropped, 100u);
}

TEST(LinkFaultsTest, AClockGoingBackwardsCannotReleaseEarly) {
  LinkFaults f(Delay(20, 20));  // every draw above 20 is cut to 20
  f.Submit(Tagged(0), 500);
  f.Submit(Tagged(1), 100);  // taken as sent at 500
  EXPECT_TRUE(f.TakeDue(120).empty());
  EXPECT_GE(*f.NextDueMs(), 500u);
  EXPECT_EQ(f.TakeDue(520).size(), 2u);
}

TEST(LinkFaultsTest, BadConfigsAreRefusedWithAReason) {
  EXPECT_TRUE(CheckLinkFaultConfig({}).ok());
  EXPECT_TRUE(CheckLinkFaultConfig(Delay(50, 200)).ok());
  EXPECT_FALSE(CheckLinkFaultConfig(Delay(-1, 10)).ok());
  EXPECT_FALSE(CheckLinkFaultConfig(Delay(std::nan(""), 10)).ok());
  EXPECT_FALSE(CheckLinkFaultConfig(Delay(10, INFINITY)).ok());
  EXPECT_FALSE(CheckLinkFaultConfig(Delay(10, 1e9)).ok());
  const Status below = CheckLinkFaultConfig(Delay(50, 10));
  ASSERT_FALSE(below.ok());
  EXPECT_NE(below.error().find("below the mean"), std::string::npos);
  LinkFaultConfig p;
  p.drop_probability = 1.5;
  EXPECT_FALSE(CheckLinkFaultConfig(p).ok());
  p.drop_probability = -0.1;
  EXPECT_FALSE(CheckLinkFaultConfig(p).ok());
}

}  // namespace
}  // namespace swarmproof
