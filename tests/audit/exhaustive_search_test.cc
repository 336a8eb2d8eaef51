#include "audit/exhaustive_search.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "audit/input_space.h"
#include "mission/mission_token.h"

namespace swarmproof {
namespace {

Mission Load(const std::string& name) {
  std::ifstream in(std::string(SWARMPROOF_MISSIONS_DIR) + "/" + name);
  std::stringstream text;
  text << in.rdbuf();
  auto m = ParseMission(text.str());
  EXPECT_TRUE(m.ok()) << name << ": " << m.error();
  return m.ok() ? *m : Mission{};
}

CandidateAlphabet PaperAlphabet() { return DefaultAlphabet({}, "({x},{y})", 5, 5); }

// Runs to the end and checks each leaf against the plaintext, which only the
// test (never the search) reads.
void ExpectFullRecovery(const Mission& m) {
  const MissionTree tree = MissionTree::Encode(m);
  ExhaustiveSearch search(tree, SearchSpace{PaperAlphabet(), false});
  EXPECT_TRUE(search.Run(UINT64_MAX));
  EXPECT_TRUE(search.complete());
  ASSERT_EQ(search.recovered().size(), m.operations.size());
  for (size_t i = 0; i < m.operations.size(); ++i) {
    ASSERT_TRUE(search.recovered()[i]) << "operation " << i;
    EXPECT_EQ(search.recovered()[i]->sensor, m.operations[i].sensor) << "operation " << i;
    EXPECT_EQ(search.recovered()[i]->action, m.operations[i].action) << "operation " << i;
  }
}

TEST(ExhaustiveSearchTest, RecoversThePaperForagingMission) { ExpectFullRecovery(Load("foraging-8.json")); }
TEST(ExhaustiveSearchTest, RecoversTheMaze) { ExpectFullRecovery(Load("maze.json")); }
TEST(ExhaustiveSearchTest, RecoversTheMazeUnderThePaperScheme) {
  const Mission m = Load("maze-paper.json");
  ASSERT_EQ(m.scheme, TreeScheme::kPaper);
  ExpectFullRecovery(m);
}
TEST(ExhaustiveSearchTest, RecoversSha512AndSha3Missions) {
  for (const char* hash : {"sha512", "sha3-256"}) {
    auto m = ParseMission(std::string(R"J({"hash": ")J") + hash + R"J(", "foraging": {"colours": ["lime", "red"]}})J");
    ASSERT_TRUE(m.ok()) << m.error();
    ExpectFullRecovery(*m);
  }
}

// Whole plain search: |A| action hashes, then 1 + |A| per reading.
TEST(ExhaustiveSearchTest, CountsEveryHashOfAnExhaustedSearch) {
  auto m = ParseMission(R"J({"operations": [{"sensor": "not in the alphabet", "action": "push"}]})J");
  ASSERT_TRUE(m.ok());
  const MissionTree tree = MissionTree::Encode(*m);
  const CandidateAlphabet a{{"s1", "s2", "s3", "s4", "s5"}, {"push", "pull", "lift"}};
  ExhaustiveSearch search(tree, SearchSpace{a, false});
  EXPECT_TRUE(search.Run(UINT64_MAX));
  EXPECT_TRUE(search.exhausted());
  EXPECT_FALSE(search.complete());
  EXPECT_EQ(search.hashes(), 3u + 5u * (1u + 3u));
  EXPECT_EQ(search.readings_tried(), 5u);
  EXPECT_EQ(search.recovered_count(), 0u);
  EXPECT_NEAR(search.log2_candidates(), std::log2(15.0), 1e-12);
  EXPECT_NEAR(search.log2_space_hashes(), std::log2(23.0), 1e-12);
  // Done is done: more budget spends nothing.
  EXPECT_TRUE(search.Run(1000));
  EXPECT_EQ(search.hashes(), 23u);
}

// The attacker knows n, so it stops at the reading that completes the tree.
TEST(ExhaustiveSearchTest, StopsOnceEveryLeafIsFound) {
  auto m = ParseMission(R"J({"operations": [{"sensor": "s2", "action": "lift"}, {"sensor": "s1", "action": "push"}]})J");
  ASSERT_TRUE(m.ok());
  const MissionTree tree = MissionTree::Encode(*m);
  ExhaustiveSearch search(tree, SearchSpace{{{"s1", "s2", "s3", "s4"}, {"push", "lift"}}, false});
  EXPECT_TRUE(search.Run(UINT64_MAX));
  EXPECT_TRUE(search.complete());
  EXPECT_FALSE(search.exhausted());
  EXPECT_EQ(search.readings_tried(), 2u);
  EXPECT_EQ(search.hashes(), 2u + 2u * 3u);
  EXPECT_EQ(search.recovered()[0], (RecoveredOperation{"s2", "lift"}));
  EXPECT_EQ(search.recovered()[1], (RecoveredOperation{"s1", "push"}));
  // Actions (2), s1 (1 + push), then s2 (1 + push + lift).
  EXPECT_EQ(search.found_at()[1], 4u);
  EXPECT_EQ(search.found_at()[0], 8u);
}

TEST(ExhaustiveSearchTest, RepeatedOperationsAreAllRecovered) {
  auto m = ParseMission(R"J({"operations": [{"sensor": "s1", "action": "push"}, {"sensor": "s1", "action": "push"}]})J");
  ASSERT_TRUE(m.ok());
  const MissionTree tree = MissionTree::Encode(*m);
  ExhaustiveSearch search(tree, SearchSpace{{{"s1"}, {"push"}}, false});
  EXPECT_TRUE(search.Run(UINT64_MAX));
  EXPECT_EQ(search.recovered_count(), 2u);
}

// A budget is spent in whole readings: at least the budget, at most |A| past.
TEST(ExhaustiveSearchTest, BudgetsAreKeptAndTheSearchResumes) {
  const Mission m = Load("maze.json");
  const MissionTree tree = MissionTree::Encode(m);
  const CandidateAlphabet a = PaperAlphabet();
  const uint64_t per_reading = 1 + a.actions.size();
  ExhaustiveSearch stepped(tree, SearchSpace{a, false});
  uint64_t last = 0;
  while (!stepped.Run(7)) {
    EXPECT_GE(stepped.hashes(), last + 7);
    EXPECT_LE(stepped.hashes(), last + 7 + a.actions.size());
    last = stepped.hashes();
  }
  ExhaustiveSearch at_once(tree, SearchSpace{a, false});
  EXPECT_TRUE(at_once.Run(UINT64_MAX));
  EXPECT_EQ(stepped.hashes(), at_once.hashes());
  EXPECT_EQ(stepped.recovered(), at_once.recovered());
  // The maze's last wall to turn up is the last cell of the 8 + 25 readings
  // tried in order, (4,4): the search stops right there.
  EXPECT_EQ(at_once.readings_tried(), 8u + 25u);
  EXPECT_EQ(at_once.hashes(), a.actions.size() + (8 + 25) * per_reading);
}

Mission TokenMission() {
  auto m = ParseMission(R"J({"foraging": {"colours": ["green", "magenta"],
      "tokens": ["x3Nf8WcI2lmdCWCL81kT0g", "Jq-7_pTfHq0vLb1yS5wKQA"]}})J");
  EXPECT_TRUE(m.ok()) << m.error();
  return *m;
}

// The plain alphabet holds no token reading; the token search gets nowhere
// within a budget of a hundred thousand hashes.
TEST(ExhaustiveSearchTest, RecoversNothingOfATokenMission) {
  const Mission m = TokenMission();
  const MissionTree tree = MissionTree::Encode(m);
  ExhaustiveSearch plain(tree, SearchSpace{PaperAlphabet(), false});
  EXPECT_TRUE(plain.Run(UINT64_MAX));
  EXPECT_TRUE(plain.exhausted());
  EXPECT_EQ(plain.recovered_count(), 0u);

  ExhaustiveSearch tokens(tree, SearchSpace{PaperAlphabet(), true});
  EXPECT_FALSE(tokens.Run(100000));
  EXPECT_GE(tokens.hashes(), 100000u);
  EXPECT_EQ(tokens.recovered_count(), 0u);
  EXPECT_FALSE(tokens.exhausted());
  const double expected = std::log2(33.0) + std::log2(static_cast<double>(PaperAlphabet().actions.size())) + 128;
  EXPECT_NEAR(tokens.log2_candidates(), expected, 1e-9);
  EXPECT_GT(tokens.log2_space_hashes(), 128 + 5);
}

// What protects a token is only the size of its space: a token that the
// enumeration reaches early (counter 3) is found, with its colour.
TEST(ExhaustiveSearchTest, FindsATokenWithinTheHashesSpent) {
  MissionTokenBytes three{};
  three[kMissionTokenBytes - 1] = 3;
  const std::string weak = EncodeMissionToken(three);
  auto m = ParseMission(R"J({"foraging": {"colours": ["blue"], "tokens": [")J" + weak + R"J("]}})J");
  ASSERT_TRUE(m.ok()) << m.error();
  const MissionTree tree = MissionTree::Encode(*m);
  const CandidateAlphabet a = PaperAlphabet();
  ExhaustiveSearch search(tree, SearchSpace{a, true});
  EXPECT_TRUE(search.Run(UINT64_MAX));
  ASSERT_TRUE(search.complete());
  EXPECT_EQ(search.recovered()[0], (RecoveredOperation{"blue#" + weak, "carry to target"}));
  // Tokens 0, 1, 2 for every reading, then token 3 up to "blue", the third.
  EXPECT_EQ(search.readings_tried(), 3 * a.sensors.size() + 3);
}

// What the leak costs integrity: a proof shows knowledge of (h_s, h_a), and
// with a small alphabet the attacker knows them without doing anything. A
// tampered robot that ran the search proves every operation of the paper's
// foraging mission, none of which it performed, and an honest robot's tree
// accepts each proof. Against a token mission it has nothing to prove with.
TEST(ExhaustiveSearchTest, RecoveredInputsProveOperationsNobodyPerformed) {
  const Mission m = Load("foraging-8.json");
  const MissionTree honest_tree = MissionTree::Encode(m);
  const MissionTree captured = MissionTree::Encode(m);  // the tampered robot's copy
  ExhaustiveSearch search(captured, SearchSpace{PaperAlphabet(), false});
  ASSERT_TRUE(search.Run(UINT64_MAX) && search.complete());
  TreeHasher verifier(honest_tree.scheme(), honest_tree.algorithm());
  Hasher h(captured.algorithm());
  for (uint64_t i = 0; i < captured.size(); ++i) {
    const RecoveredOperation& r = *search.recovered()[i];
    const OperationHashes forged{h.Hash(r.sensor), h.Hash(r.action), std::nullopt};
    const OperationProof proof = captured.Prove(i, forged);
    EXPECT_TRUE(honest_tree.Verify(verifier, proof).ok()) << "operation " << i;
  }

  const Mission tokens = TokenMission();
  const MissionTree token_tree = MissionTree::Encode(tokens);
  ExhaustiveSearch token_search(token_tree, SearchSpace{PaperAlphabet(), true});
  token_search.Run(100000);
  EXPECT_EQ(token_search.recovered_count(), 0u);
  // Its best guess, the bare colour, is refused.
  const OperationHashes guess{h.Hash("green"), h.Hash("carry to target"), std::nullopt};
  TreeHasher token_verifier(token_tree.scheme(), token_tree.algorithm());
  EXPECT_FALSE(token_tree.Verify(token_verifier, token_tree.Prove(0, guess)).ok());
}

TEST(InputSpaceTest, PlainAndTokenOperations) {
  const CandidateAlphabet a = PaperAlphabet();
  const double plain = std::log2(33.0 * static_cast<double>(a.actions.size()));
  const Mission foraging = Load("foraging-8.json");
  for (size_t i = 0; i < foraging.operations.size(); ++i) {
    const OperationInputSpace s = InputSpaceOf(foraging, i, a);
    EXPECT_FALSE(s.token);
    EXPECT_TRUE(s.in_alphabet);
    EXPECT_NEAR(s.log2_candidates, plain, 1e-9);
  }
  const Mission tokens = TokenMission();
  EXPECT_TRUE(HasTokens(tokens));
  EXPECT_FALSE(HasTokens(foraging));
  const OperationInputSpace t = InputSpaceOf(tokens, 1, a);
  EXPECT_TRUE(t.token);
  EXPECT_TRUE(t.in_alphabet) << "magenta and carry to target are in the alphabet; the token is what is not";
  EXPECT_NEAR(t.log2_candidates, plain + 128, 1e-9);

  auto generic = ParseMission(R"J({"operations": [{"sensor": "block (1)", "action": "push"},
      {"sensor": "(1,1)", "action": "push", "location": "(2,2)"}, {"sensor": "red", "action": "juggle"}]})J");
  ASSERT_TRUE(generic.ok());
  EXPECT_FALSE(InputSpaceOf(*generic, 0, a).in_alphabet);
  EXPECT_FALSE(InputSpaceOf(*generic, 1, a).in_alphabet) << "a location is not among the candidates";
  EXPECT_FALSE(InputSpaceOf(*generic, 2, a).in_alphabet);
}

}  // namespace
}  // namespace swarmproof
