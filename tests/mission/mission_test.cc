#include "mission/mission.h"

#include <gtest/gtest.h>

#include "mission/mission_token.h"
#include "mission/mission_tree.h"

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

TEST(MissionTest, PaperForagingMissionIsWhatItsFileParsesTo) {
  for (size_t n = 1; n <= PaperColours().size(); ++n) {
    std::string colours;
    for (size_t k = 0; k < n; ++k) colours += (k ? ",\"" : "\"") + PaperColours()[k] + "\"";
    auto parsed = ParseMission(R"({"name": "foraging-)" + std::to_string(n) + R"(", "foraging": {"colours": [)" +
                               colours + "]}}");
    ASSERT_TRUE(parsed.ok()) << parsed.error();
    const Mission built = PaperForagingMission(n);
    EXPECT_EQ(built.name, parsed->name);
    EXPECT_EQ(built.kind, parsed->kind);
    EXPECT_EQ(built.colours, parsed->colours);
    ASSERT_EQ(built.operations.size(), n);
    for (size_t k = 0; k < n; ++k) {
      EXPECT_EQ(built.operations[k].sensor, parsed->operations[k].sensor);
      EXPECT_EQ(built.operations[k].action, parsed->operations[k].action);
      EXPECT_EQ(built.operations[k].location, parsed->operations[k].location);
    }
  }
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
      // Found by tests/fuzz (mission): nlohmann throws out_of_range, not
      // parse_error, for a number beyond a double, and swarmctl aborted.
      {R"J({"operations": [{"sensor": "s", "action": "a"}], "name": 1e400})J", "number overflow"},
  };
  for (const Case& c : cases) {
    auto m = ParseMission(c.text);
    ASSERT_FALSE(m.ok()) << c.text;
    EXPECT_NE(m.error().find(c.reason), std::string::npos) << c.text << " -> " << m.error();
    EXPECT_EQ(m.error().find('\n'), std::string::npos) << "errors are one line: " << m.error();
    EXPECT_EQ(m.code(), ErrorCode::kInvalidArgument) << c.text;
  }
}

// Two tokens that are canonical 128-bit spellings.
constexpr const char* kTokenA = "x3Nf8WcI2lmdCWCL81kT0g";
constexpr const char* kTokenB = "Jq-7_pTfHq0vLb1yS5wKQA";

TEST(MissionTokenTest, SpellingRoundTripsAndOnlyCanonicalTokensDecode) {
  MissionTokenBytes bytes{};
  for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>(0x11 * i + 7);
  const std::string t = EncodeMissionToken(bytes);
  EXPECT_EQ(t.size(), kMissionTokenChars);
  EXPECT_EQ(DecodeMissionToken(t), bytes);
  EXPECT_EQ(EncodeMissionToken(MissionTokenBytes{}), "AAAAAAAAAAAAAAAAAAAAAA");
  MissionTokenBytes ones;
  ones.fill(0xff);
  EXPECT_EQ(EncodeMissionToken(ones), "_____________________w");
  EXPECT_EQ(DecodeMissionToken(kTokenA).has_value(), true);
  EXPECT_FALSE(DecodeMissionToken("_____________________x")) << "last character with non-zero low bits";
  EXPECT_FALSE(DecodeMissionToken("AAAAAAAAAAAAAAAAAAAAA")) << "21 characters";
  EXPECT_FALSE(DecodeMissionToken("AAAAAAAAAAAAAAAAAAAAAAA")) << "23 characters";
  EXPECT_FALSE(DecodeMissionToken("AAAAAAAAAA+AAAAAAAAAAA")) << "'+' is base64, not base64url";
  EXPECT_FALSE(DecodeMissionToken("AAAAAAAAAA=AAAAAAAAAAA"));
  EXPECT_EQ(TokenReading("green", kTokenA), std::string("green#") + kTokenA);
}

TEST(MissionTest, ForagingTokensBecomeTheReadingsAndTheTaskLabels) {
  auto m = ParseMission(std::string(R"J({"foraging": {"colours": ["green", "magenta"], "tokens": [")J") + kTokenA +
                        R"J(", ")J" + kTokenB + R"J("]}})J");
  ASSERT_TRUE(m.ok()) << m.error();
  ASSERT_EQ(m->operations.size(), 2u);
  EXPECT_EQ(m->operations[0].sensor, std::string("green#") + kTokenA);
  EXPECT_EQ(m->operations[1].sensor, std::string("magenta#") + kTokenB);
  EXPECT_EQ(m->operations[1].action, "carry to target");
  EXPECT_EQ(m->colours, (std::vector<std::string>{m->operations[0].sensor, m->operations[1].sensor}));
  EXPECT_EQ(m->tokens, (std::vector<std::string>{kTokenA, kTokenB}));
  // The longest paper reading fits the wire's 32-byte colour.
  EXPECT_LE(m->operations[1].sensor.size(), 32u);
}

// Existing missions encode exactly as before tokens existed: the same leaves
// as the explicit operations they stand for.
TEST(MissionTest, MissionsWithoutTokensEncodeAsBefore) {
  auto plain = ParseMission(R"J({"foraging": {"colours": ["green", "magenta"]}})J");
  auto explicit_ops = ParseMission(R"J({"operations": [{"sensor": "green", "action": "carry to target"},
      {"sensor": "magenta", "action": "carry to target"}]})J");
  ASSERT_TRUE(plain.ok() && explicit_ops.ok());
  EXPECT_TRUE(plain->tokens.empty());
  EXPECT_EQ(plain->colours, (std::vector<std::string>{"green", "magenta"}));
  EXPECT_EQ(MissionTree::Encode(*plain).root(), MissionTree::Encode(*explicit_ops).root());
  auto tokens = ParseMission(std::string(R"J({"foraging": {"colours": ["green", "magenta"], "tokens": [")J") +
                             kTokenA + R"J(", ")J" + kTokenB + R"J("]}})J");
  ASSERT_TRUE(tokens.ok());
  EXPECT_FALSE(MissionTree::Encode(*tokens).root() == MissionTree::Encode(*plain).root());
}

TEST(MissionTest, MazeKeepsItsCellFormat) {
  auto m = ParseMission(R"J({"maze": {"matrix": ["1@", "0*"], "order": [[0,1]], "sensor": "cell {x}/{y}"}})J");
  ASSERT_TRUE(m.ok()) << m.error();
  EXPECT_EQ(m->cell_reading, "cell {x}/{y}");
  auto d = ParseMission(R"J({"maze": {"matrix": ["1@", "0*"], "order": [[0,1]]}})J");
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d->cell_reading, "({x},{y})");
}

TEST(MissionTest, BadTokensAreRefusedWithAReason) {
  const std::string a = kTokenA, b = kTokenB;
  struct Case {
    std::string text;
    const char* reason;
  };
  const Case cases[] = {
      {R"J({"foraging": {"colours": ["red"], "tokens": true}})J", "must be a list of tokens"},
      {R"J({"foraging": {"colours": ["red"], "tokens": "abc"}})J", "must be a list of tokens"},
      {R"J({"foraging": {"colours": ["red", "blue"], "tokens": [")J" + a + R"J("]}})J", "has 1 entries for 2 colours"},
      {R"J({"foraging": {"colours": ["red"], "tokens": [")J" + a + R"J(", ")J" + b + R"J("]}})J",
       "has 2 entries for 1 colours"},
      {R"J({"foraging": {"colours": ["red"], "tokens": [7]}})J", "token 0 must be a string"},
      {R"J({"foraging": {"colours": ["red"], "tokens": ["short"]}})J", "is not a 128-bit token"},
      {R"J({"foraging": {"colours": ["red"], "tokens": ["_____________________x"]}})J", "is not a 128-bit token"},
      {R"J({"foraging": {"colours": ["red"], "tokens": ["AAAAAAAAAAA#AAAAAAAAAA"]}})J", "is not a 128-bit token"},
      {R"J({"foraging": {"colours": ["red", "blue"], "tokens": [")J" + a + R"J(", ")J" + a + R"J("]}})J",
       "token 1 repeats"},
      {R"J({"foraging": {"colours": ["re#d"], "tokens": [")J" + a + R"J("]}})J", "holds '#'"},
      {R"J({"foraging": {"colours": ["red"], "token": [")J" + a + R"J("]}})J", "unknown field \"token\""},
      {R"J({"foraging": {"colours": ["red"], "tokens": [")J" + a + R"J("], "tokens": []}})J", "appears twice"},
  };
  for (const Case& c : cases) {
    auto m = ParseMission(c.text);
    ASSERT_FALSE(m.ok()) << c.text;
    EXPECT_NE(m.error().find(c.reason), std::string::npos) << c.text << " -> " << m.error();
    EXPECT_EQ(m.error().find('\n'), std::string::npos) << "errors are one line: " << m.error();
    EXPECT_EQ(m.code(), ErrorCode::kInvalidArgument) << c.text;
  }
}

// MazePrefix is exactly the maze an operator would write with fewer walls.
TEST(MissionTest, MazePrefixIsTheMazeWithItsFirstWalls) {
  auto whole = ParseMission(R"J({"maze": {"matrix": ["1 * 1", "1 0 1", "1 @ 1"],
    "order": [[0,0],[2,0],[0,1],[2,1],[0,2],[2,2]]}})J");
  ASSERT_TRUE(whole.ok()) << whole.error();
  auto written = ParseMission(R"J({"maze": {"matrix": ["0 * 0", "1 0 1", "1 @ 1"],
    "order": [[0,0],[2,0],[0,1],[2,1]]}})J");
  ASSERT_TRUE(written.ok()) << written.error();
  const Mission prefix = MazePrefix(*whole, 4);
  EXPECT_EQ(prefix.maze_rows, written->maze_rows);
  EXPECT_EQ(prefix.wall_order, written->wall_order);
  EXPECT_EQ(MissionTree::Encode(prefix).root(), MissionTree::Encode(*written).root());
}

}  // namespace
}  // namespace swarmproof
