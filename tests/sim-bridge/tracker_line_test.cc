// The tracker's wire format and the other pure parsers of the sim-bridge:
// pose lines in (good and many malformed), command lines out, HOST:PORT,
// task lists, and the log rate limiter.
#include "sim-bridge/tracker_line.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "sim-bridge/udp.h"
#include "sim-bridge/world_driver.h"
#include "util/rate_limit.h"

namespace swarmproof::bridge {
namespace {

const TrackerBounds kBounds{4, 2.5, 0.035};

TEST(TrackerLineTest, ParsesTheDocumentedLine) {
  auto p = ParseTrackerLine(R"({"robot": 1, "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1234})", kBounds);
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_EQ(p->robot, 1u);
  EXPECT_EQ(p->x, 0.3);
  EXPECT_EQ(p->y, 0.4);
  EXPECT_EQ(p->theta, 1.57);
  EXPECT_EQ(p->t_ms, 1234);
}

TEST(TrackerLineTest, VersionOneOrNoneIsRead) {
  auto with = ParseTrackerLine(R"({"version": 1, "robot": 2, "x": 0.3, "y": 0.4, "theta": 0, "t": 5})", kBounds);
  ASSERT_TRUE(with.ok()) << with.error();
  EXPECT_TRUE(with->versioned);
  EXPECT_EQ(with->robot, 2u);
  auto without = ParseTrackerLine(R"({"robot": 2, "x": 0.3, "y": 0.4, "theta": 0, "t": 5})", kBounds);
  ASSERT_TRUE(without.ok()) << without.error();
  EXPECT_FALSE(without->versioned);
  auto later = ParseTrackerLine(R"({"version": 2, "robot": 2, "x": 0.3, "y": 0.4, "theta": 0, "t": 5})", kBounds);
  ASSERT_FALSE(later.ok());
  EXPECT_NE(later.error().find("not supported"), std::string::npos) << later.error();
}

TEST(TrackerLineTest, AcceptsWhitespaceOtherOrderExtraMembersAndIntegers) {
  auto p = ParseTrackerLine("  \t{\"t\":0,\"theta\":-7,\"y\":1,\"x\":2,\"robot\":4,\"quality\":0.9}\r\n", kBounds);
  ASSERT_TRUE(p.ok()) << p.error();
  EXPECT_EQ(p->robot, 4u);
  EXPECT_EQ(p->x, 2.0);
  EXPECT_EQ(p->y, 1.0);
  EXPECT_EQ(p->theta, -7.0);  // any finite heading; the world wraps it
  EXPECT_EQ(p->t_ms, 0.0);
}

TEST(TrackerLineTest, WallLimitsAreSetPosesOwn) {
  // Exactly one radius from the walls is allowed, a hair closer is not.
  EXPECT_TRUE(ParseTrackerLine(R"({"robot":1,"x":0.035,"y":2.465,"theta":0,"t":1})", kBounds).ok());
  EXPECT_FALSE(ParseTrackerLine(R"({"robot":1,"x":0.0349,"y":1,"theta":0,"t":1})", kBounds).ok());
  EXPECT_FALSE(ParseTrackerLine(R"({"robot":1,"x":1,"y":2.4651,"theta":0,"t":1})", kBounds).ok());
  // Without bounds only the syntax counts.
  EXPECT_TRUE(ParseTrackerLine(R"({"robot":99,"x":-5,"y":40,"theta":0,"t":1})").ok());
}

struct Malformed {
  const char* why;
  std::string line;
};

TEST(TrackerLineTest, RefusesMalformedLinesWithAReason) {
  const std::vector<Malformed> cases = {
      {"empty", ""},
      {"blank", "   \r\n"},
      {"not json", "hello"},
      {"truncated json", R"({"robot": 1, "x": 0.3)"},
      {"trailing garbage", R"({"robot":1,"x":0.3,"y":0.4,"theta":0,"t":1} x)"},
      {"two objects", R"({"robot":1,"x":0.3,"y":0.4,"theta":0,"t":1}{"robot":2})"},
      {"array", "[1, 0.3, 0.4, 0, 1]"},
      {"number", "42"},
      {"string", R"("robot")"},
      {"null", "null"},
      {"empty object", "{}"},
      {"version 0", R"({"version":0,"robot":1,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"version negative", R"({"version":-1,"robot":1,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"version float", R"({"version":1.0,"robot":1,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"version string", R"({"version":"1","robot":1,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"version null", R"({"version":null,"robot":1,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"version huge", R"({"version":99999999999999999999999,"robot":1,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"no robot", R"({"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"no x", R"({"robot":1,"y":0.4,"theta":0,"t":1})"},
      {"no y", R"({"robot":1,"x":0.3,"theta":0,"t":1})"},
      {"no theta", R"({"robot":1,"x":0.3,"y":0.4,"t":1})"},
      {"no t", R"({"robot":1,"x":0.3,"y":0.4,"theta":0})"},
      {"robot string", R"({"robot":"1","x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"robot float", R"({"robot":1.0,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"robot exponent", R"({"robot":1e0,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"robot zero", R"({"robot":0,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"robot negative", R"({"robot":-1,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"robot above 32 bits", R"({"robot":4294967296,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"robot huge", R"({"robot":99999999999999999999999,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"robot bool", R"({"robot":true,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"robot null", R"({"robot":null,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"unknown robot", R"({"robot":5,"x":0.3,"y":0.4,"theta":0,"t":1})"},
      {"x string", R"({"robot":1,"x":"0.3","y":0.4,"theta":0,"t":1})"},
      {"x array", R"({"robot":1,"x":[0.3],"y":0.4,"theta":0,"t":1})"},
      {"y null", R"({"robot":1,"x":0.3,"y":null,"theta":0,"t":1})"},
      {"NaN literal", R"({"robot":1,"x":NaN,"y":0.4,"theta":0,"t":1})"},
      {"Infinity literal", R"({"robot":1,"x":0.3,"y":0.4,"theta":Infinity,"t":1})"},
      {"overflowing number", R"({"robot":1,"x":0.3,"y":0.4,"theta":1e999,"t":1})"},
      {"negative t", R"({"robot":1,"x":0.3,"y":0.4,"theta":0,"t":-1})"},
      {"t string", R"({"robot":1,"x":0.3,"y":0.4,"theta":0,"t":"now"})"},
      {"in the left wall", R"({"robot":1,"x":0.01,"y":0.4,"theta":0,"t":1})"},
      {"outside the arena", R"({"robot":1,"x":3.0,"y":0.4,"theta":0,"t":1})"},
      {"below the arena", R"({"robot":1,"x":1.0,"y":-0.5,"theta":0,"t":1})"},
      {"invalid utf-8", "{\"robot\":1,\"x\":0.3,\"y\":0.4,\"theta\":0,\"t\":1,\"n\":\"\xff\xfe\"}"},
      {"nul byte", std::string("{\"robot\":1,\0\"x\":0.3}", 20)},
      {"comment", R"({"robot":1,"x":0.3,"y":0.4,"theta":0,"t":1} // hi)"},
      {"single quotes", "{'robot':1,'x':0.3,'y':0.4,'theta':0,'t':1}"},
      {"deep nesting", std::string(500, '[') + std::string(500, ']')},
      {"too long", R"({"robot":1,"x":0.3,"y":0.4,"theta":0,"t":1,"pad":")" + std::string(1100, 'p') + "\"}"},
  };
  for (const Malformed& m : cases) {
    auto p = ParseTrackerLine(m.line, kBounds);
    EXPECT_FALSE(p.ok()) << m.why << ": accepted " << m.line;
    if (!p.ok()) {
      EXPECT_FALSE(p.error().empty()) << m.why;
      EXPECT_EQ(p.error().find('\n'), std::string::npos) << m.why << ": the reason is one line";
    }
  }
}

TEST(TrackerLineTest, ReasonsSayWhatIsWrong) {
  EXPECT_EQ(ParseTrackerLine("hello").error(), "not JSON");
  EXPECT_EQ(ParseTrackerLine(R"({"robot":1,"x":0.3,"y":0.4,"theta":0})").error(), "missing \"t\"");
  EXPECT_NE(ParseTrackerLine(R"({"robot":9,"x":0.3,"y":0.4,"theta":0,"t":1})", kBounds).error().find("unknown robot 9"),
            std::string::npos);
  EXPECT_NE(ParseTrackerLine(R"({"robot":1,"x":0.01,"y":0.4,"theta":0,"t":1})", kBounds).error().find("wall"),
            std::string::npos);
}

TEST(TrackerLineTest, NeverThrowsOnArbitraryBytes) {
  // A cheap stand-in for the fuzzer: every prefix and every single-byte
  // corruption of a good line.
  const std::string good = R"({"robot": 2, "x": 0.3, "y": 0.4, "theta": 1.57, "t": 1234})";
  for (size_t n = 0; n <= good.size(); ++n) (void)ParseTrackerLine(std::string_view(good).substr(0, n), kBounds);
  for (size_t i = 0; i < good.size(); ++i) {
    for (int b : std::initializer_list<int>{0, '"', '{', '}', ',', ':', '-', 'e', '.', '9', 0x80, 0xff}) {
      std::string bad = good;
      bad[i] = static_cast<char>(b);
      auto p = ParseTrackerLine(bad, kBounds);
      if (p.ok()) {
        EXPECT_TRUE(std::isfinite(p->x) && std::isfinite(p->y) && std::isfinite(p->theta) && p->t_ms >= 0);
        EXPECT_GE(p->robot, 1u);
        EXPECT_LE(p->robot, kBounds.robots);
      }
    }
  }
}

TEST(TrackerLineTest, SplitsDatagramsIntoLines) {
  const auto lines = SplitLines("a\n\nb\r\n   \nc");
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_EQ(lines[0], "a");
  EXPECT_EQ(lines[1], "b\r");
  EXPECT_EQ(lines[2], "c");
  EXPECT_TRUE(SplitLines("").empty());
  EXPECT_TRUE(SplitLines("\n\n").empty());
}

TEST(TrackerLineTest, FormatsCommandsAsDocumented) {
  dds::MotionCommand c;
  c.robot = 3;
  c.tick = 17;
  c.v = 0.1;
  c.omega = -0.5;
  c.action = WorldAction::kTake;
  c.colour = "red";
  c.point = {0.25, 1.75};
  const std::string line = FormatCommandLine(c);
  EXPECT_EQ(line, R"({"version":1,"robot":3,"tick":17,"v":0.1,"omega":-0.5,"action":"take","colour":"red","x":0.25,"y":1.75})"
                  "\n");
  for (auto [a, name] : {std::pair{WorldAction::kNone, "none"}, {WorldAction::kRelease, "release"},
                         {WorldAction::kDrop, "drop"}, {WorldAction::kStop, "stop"}}) {
    c.action = a;
    const auto j = nlohmann::json::parse(FormatCommandLine(c));
    EXPECT_EQ(j["action"], name);
  }
  c.colour = "\xff";  // the codec never lets this through; still no throw
  EXPECT_FALSE(FormatCommandLine(c).empty());
}

TEST(HostPortTest, ParsesAndRefuses) {
  auto a = ParseHostPort("127.0.0.1:7900");
  ASSERT_TRUE(a.ok()) << a.error();
  EXPECT_EQ(a->host, "127.0.0.1");
  EXPECT_EQ(a->port, 7900);
  auto b = ParseHostPort("[::1]:0");
  ASSERT_TRUE(b.ok()) << b.error();
  EXPECT_EQ(b->host, "::1");
  EXPECT_EQ(b->port, 0);
  EXPECT_EQ(b->ToString(), "[::1]:0");
  auto c = ParseHostPort("localhost:65535");
  ASSERT_TRUE(c.ok());
  for (const char* bad : {"", "7900", ":7900", "host:", "host:65536", "host:-1", "host:79x", "::1:7900", "[::1]7900",
                          "[::1]", "host: 7900"}) {
    EXPECT_FALSE(ParseHostPort(bad).ok()) << bad;
  }
}

TEST(HostPortTest, BindsToLoopbackAndExchangesADatagram) {
  auto rx = UdpSocket::Bind({"127.0.0.1", 0});
  ASSERT_TRUE(rx.ok()) << rx.error();
  auto where = rx->LocalAddress();
  ASSERT_TRUE(where.ok()) << where.error();
  EXPECT_EQ(where->host, "127.0.0.1");
  EXPECT_NE(where->port, 0);
  auto tx = UdpSocket::SendingTo(*where);
  ASSERT_TRUE(tx.ok()) << tx.error();
  ASSERT_TRUE(tx->Send("hello\n").ok());
  bool truncated = true;
  std::optional<std::string> got;
  for (int i = 0; i < 200 && !got; ++i) {
    auto r = rx->Receive(4, &truncated);
    ASSERT_TRUE(r.ok()) << r.error();
    got = *r;
  }
  ASSERT_TRUE(got);
  EXPECT_TRUE(truncated) << "6 bytes into a 4-byte buffer";
  EXPECT_EQ(*got, "hell");
  auto none = rx->Receive(16, &truncated);
  ASSERT_TRUE(none.ok());
  EXPECT_FALSE(*none);
  EXPECT_FALSE(UdpSocket::SendingTo({"127.0.0.1", 0}).ok());
}

TEST(TaskListTest, ParsesColoursAndCells) {
  auto c = ParseColours(" red, green ,blue");
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_EQ(*c, (std::vector<std::string>{"red", "green", "blue"}));
  EXPECT_TRUE(ParseColours("")->empty());
  const std::string too_long(33, 'c');
  for (const char* bad : {"red,,green", "red,red", "a@b", "x;y", too_long.c_str(), "\xff", "tab\there"}) {
    EXPECT_FALSE(ParseColours(bad).ok()) << bad;
  }
  EXPECT_TRUE(ParseColours(std::string(32, 'c')).ok());

  auto t = ParseTasks("red@1,3; green@4,0;");
  ASSERT_TRUE(t.ok()) << t.error();
  ASSERT_EQ(t->size(), 2u);
  EXPECT_EQ((*t)[0].colour, "red");
  EXPECT_EQ((*t)[0].cell, (world::Cell{1, 3}));
  EXPECT_EQ((*t)[1].colour, "green");
  EXPECT_EQ((*t)[1].cell, (world::Cell{4, 0}));
  for (const char* bad : {"red", "red@1", "red@1,2,3", "red@x,1", "@1,1", "red@1,1;red@2,2", "red@1.5,1"}) {
    EXPECT_FALSE(ParseTasks(bad).ok()) << bad;
  }
}

TEST(RateLimiterTest, LetsABurstThroughPerWindowAndCountsTheRest) {
  RateLimiter limiter(2, 1000);
  uint64_t suppressed = 99;
  EXPECT_TRUE(limiter.Allow(0, &suppressed));
  EXPECT_EQ(suppressed, 0u);
  EXPECT_TRUE(limiter.Allow(10));
  EXPECT_FALSE(limiter.Allow(20));
  EXPECT_FALSE(limiter.Allow(999));
  EXPECT_TRUE(limiter.Allow(1000, &suppressed));
  EXPECT_EQ(suppressed, 2u);
}

}  // namespace
}  // namespace swarmproof::bridge
