#include "audit/alphabet.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "mission/mission.h"

namespace swarmproof {
namespace {

bool Has(const std::vector<std::string>& v, const std::string& s) { return std::find(v.begin(), v.end(), s) != v.end(); }

TEST(AlphabetTest, DefaultHoldsColoursCellsAndActionsOnce) {
  const std::vector<std::string> robot = {"stop", "weld"};
  const CandidateAlphabet a = DefaultAlphabet(robot, "({x},{y})", 5, 5);
  ASSERT_EQ(a.sensors.size(), 8u + 25u);
  EXPECT_EQ(a.sensors[0], "green");
  EXPECT_EQ(a.sensors[8], "(0,0)");
  EXPECT_EQ(a.sensors[9], "(1,0)");
  EXPECT_EQ(a.sensors.back(), "(4,4)");
  EXPECT_TRUE(Has(a.actions, "carry to target"));
  EXPECT_TRUE(Has(a.actions, "weld"));
  EXPECT_EQ(a.actions.size(), CommonActionNames().size() + 1) << "\"stop\" is common already: no repeat";
  const CandidateAlphabet f = DefaultAlphabet({}, "cell {x}/{y}", 2, 1);
  EXPECT_EQ(f.sensors.size(), 10u);
  EXPECT_EQ(f.sensors[9], "cell 1/0");
}

TEST(AlphabetTest, ParsesAFile) {
  auto a = ParseAlphabet(R"J({"sensors": ["block (1)", "block (2)", "block (1)"], "actions": ["push", "lift"],
                             "grid": {"width": 3, "height": 2, "format": "[{x}:{y}]"}})J");
  ASSERT_TRUE(a.ok()) << a.error();
  EXPECT_EQ(a->sensors.size(), 2u + 6u);
  EXPECT_EQ(a->sensors[2], "[0:0]");
  EXPECT_EQ(a->actions, (std::vector<std::string>{"push", "lift"}));
  auto grid_only = ParseAlphabet(R"J({"grid": {"width": 2, "height": 2}, "actions": ["stop"]})J");
  ASSERT_TRUE(grid_only.ok()) << grid_only.error();
  EXPECT_EQ(grid_only->sensors[3], "(1,1)");
}

TEST(AlphabetTest, BadFilesAreRefusedWithAReason) {
  const std::pair<const char*, const char*> cases[] = {
      {"{", "not valid JSON"},
      {"[]", "must be a JSON object"},
      {R"J({"sensors": ["a"]})J", "lacks \"actions\""},
      {R"J({"sensors": [], "actions": ["a"]})J", "no sensor readings"},
      {R"J({"sensors": ["a"], "actions": []})J", "no actions"},
      {R"J({"sensors": ["a", 1], "actions": ["a"]})J", "array of strings"},
      {R"J({"sensors": ["a"], "actions": ["a"], "colours": []})J", "unknown field \"colours\""},
      {R"J({"grid": {"width": 0, "height": 2}, "actions": ["a"]})J", "at least 1 x 1"},
      {R"J({"grid": {"width": 100000, "height": 100000}, "actions": ["a"]})J", "at most"},
      {R"J({"grid": {"width": 2}, "actions": ["a"]})J", "integer \"width\" and \"height\""},
      {R"J({"grid": {"width": 2, "height": 2, "fmt": "x"}, "actions": ["a"]})J", "unknown field \"fmt\""},
      // Found by fuzzing the mission parser: a number beyond any double throws
      // out_of_range, not parse_error.
      {R"J({"sensors": ["a"], "actions": ["a"], "n": 1e400})J", "not valid JSON"},
      // Neither may wrap nor overflow on the way to the size check.
      {R"J({"grid": {"width": 18446744073709551615, "height": 2}, "actions": ["a"]})J", "at most"},
      {R"J({"grid": {"width": 9223372036854775807, "height": 9223372036854775807}, "actions": ["a"]})J", "at most"},
  };
  for (const auto& [text, reason] : cases) {
    auto a = ParseAlphabet(text);
    ASSERT_FALSE(a.ok()) << text;
    EXPECT_NE(a.error().find(reason), std::string::npos) << text << " -> " << a.error();
    EXPECT_EQ(a.error().find('\n'), std::string::npos);
  }
}

}  // namespace
}  // namespace swarmproof
