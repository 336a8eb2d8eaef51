#include "mission/mission.h"

#include <gtest/gtest.h>

namespace swarmproof {
namespace {

TEST(MissionTest, ParsesExplicitOperations) {
  auto m = ParseMission(R"J({"name": "demo", "scheme": "rfc9162", "hash": "sha3-256",
    "operations": [{"sensor": "block (1)", "action": "push"},
                   {"sensor": "block (2)", "action": "lift", "location": "(3,4)"}]})J");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->name, "demo");
  EXPECT_EQ(m->hash, HashAlgorithm::kSha3_256);
  ASSERT_EQ(m->operations.size(), 2u);
  EXPECT_EQ(m->operations[0].sensor, "block (1)");
  EXPECT_EQ(m->operations[1].action, "lift");
  EXPECT_EQ(m->operations[1].location, "(3,4)");
  EXPECT_FALSE(m->operations[0].location);
}

TEST(MissionTest, DefaultsAreRfc9162AndSha256) {
  auto m = ParseMission(R"J({"operations": [{"sensor": "s", "action": "a"}]})J");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->scheme, TreeScheme::kRfc9162);
  EXPECT_EQ(m->hash, HashAlgorithm::kSha256);
}

TEST(MissionTest, ForagingShorthand) {
  auto m = ParseMission(R"J({"scheme": "paper", "foraging": {"colours": ["green", "magenta", "blue"]}})J");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->kind, MissionKind::kForaging);
  EXPECT_EQ(m->scheme, TreeScheme::kPaper);
  ASSERT_EQ(m->operations.size(), 3u);
  EXPECT_EQ(m->operations[2].sensor, "blue");
  EXPECT_EQ(m->operations[2].action, "carry to target");
  auto custom = ParseMission(R"J({"foraging": {"colors": ["red"], "action": "bring home"}})J");
  ASSERT_TRUE(custom.ok()) << custom.error();
  EXPECT_EQ(custom->operations[0].action, "bring home");
}

TEST(MissionTest, MazeShorthandUsesArenaCoordinates) {
  auto m = ParseMission(R"J({"maze": {"matrix": ["1 * 0", "0 1 0", "1 @ 1"], "order": [[1,1], [0,0], [2,0], [0,2]]}})J");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->kind, MissionKind::kMaze);
  ASSERT_EQ(m->operations.size(), 4u);
  // Row 0 of the matrix is the top (y = 2); x counts columns from the left.
  EXPECT_EQ(m->operations[0].sensor, "(1,1)");
  EXPECT_EQ(m->operations[3].sensor, "(0,2)");
  EXPECT_EQ(m->operations[0].action, "stop");
  auto formatted = ParseMission(
      R"J({"maze": {"matrix": [["1", "@"], [0, "*"]], "order": [[0,1]], "sensor": "cell x={x} y={y}", "action": "halt"}})J");
  ASSERT_TRUE(formatted.ok()) << formatted.error();
  EXPECT_EQ(formatted->operations[0].sensor, "cell x=0 y=1");
  EXPECT_EQ(formatted->operations[0].action, "halt");
}

// Each malformed mission must be refused with a message that names the problem.
TEST(MissionTest, MalformedMissionsAreRefusedWithAReason) {
  struct Case {
    const char* text;
    const char* reason;
  };
  const Case cases[] = {
      {"", "not valid JSON"},
      {"{\"operations\": [", "not valid JSON"},
      {"[1, 2]", "must be a JSON object"},
      {R"J({"scheme": "sha1tree", "operations": [{"sensor": "s", "action": "a"}]})J", "unknown scheme"},
      {R"J({"hash": "md5", "operations": [{"sensor": "s", "action": "a"}]})J", "unknown hash"},
      {R"J({"operations": []})J", "no operations"},
      {R"J({"foraging": {"colours": []}})J", "no operations"},
      {R"J({})J", "exactly one of"},
      {R"J({"operations": [{"sensor": "s", "action": "a"}], "foraging": {"colours": ["red"]}})J", "exactly one of"},
      {R"J({"operations": [{"sensor": "s"}]})J", "lacks \"action\""},
      {R"J({"operations": [{"sensor": 3, "action": "a"}]})J", "must be a string"},
      {R"J({"operations": [{"sensor": "s", "action": "a", "colour": "x"}]})J", "unknown field \"colour\""},
      {R"J({"operations": [{"sensor": "s", "action": "a"}], "extra": 1})J", "unknown field \"extra\""},
      {R"J({"operations": [{"sensor": "s", "sensor": "t", "action": "a"}]})J", "appears twice"},
      {R"J({"hash": "sha256", "hash": "sha512", "operations": [{"sensor": "s", "action": "a"}]})J", "appears twice"},
      {R"J({"operations": "s"})J", "must be an array"},
      {R"J({"foraging": {"colours": ["red", 4]}})J", "array of strings"},
      {R"J({"maze": {"matrix": ["1@", "1*1"], "order": [[0,0]]}})J", "has 3 cells"},
      {R"J({"maze": {"matrix": ["1x", "1*"], "order": [[0,0]]}})J", "'x'"},
      {R"J({"maze": {"matrix": ["11", "1*"], "order": [[0,0]]}})J", "entrance"},
      {R"J({"maze": {"matrix": ["1@", "**"], "order": [[0,0]]}})J", "exit"},
      {R"J({"maze": {"matrix": ["0@", "0*"], "order": []}})J", "no wall"},
      {R"J({"maze": {"matrix": ["1@", "1*"]}})J", "needs \"order\""},
      {R"J({"maze": {"matrix": ["1@", "1*"], "order": [[0,0]]}})J", "lists 1 of the matrix's 2"},
      {R"J({"maze": {"matrix": ["1@", "1*"], "order": [[0,0], [0,0]]}})J", "twice"},
      {R"J({"maze": {"matrix": ["1@", "1*"], "order": [[1,1], [0,0]]}})J", "not a wall"},
      {R"J({"maze": {"matrix": ["1@", "1*"], "order": [[0], [0,0]]}})J", "[x, y]"},
      {R"J({"maze": {"matrix": []}})J", "non-empty array"},
  };
  for (const Case& c : cases) {
    auto m = ParseMission(c.text);
    ASSERT_FALSE(m.ok()) << c.text;
    EXPECT_NE(m.error().find(c.reason), std::string::npos) << c.text << " -> " << m.error();
    EXPECT_EQ(m.error().find('\n'), std::string::npos) << "errors are one line: " << m.error();
  }
}

}  // namespace
}  // namespace swarmproof
