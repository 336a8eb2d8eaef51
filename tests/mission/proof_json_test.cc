#include "mission/proof_json.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace swarmproof {
namespace {

struct Fixture {
  Fixture() {
    for (int i = 0; i < 6; ++i) mission.operations.push_back({"s" + std::to_string(i), "a", std::nullopt});
    tree = std::make_unique<MissionTree>(MissionTree::Encode(mission));
    Hasher h(mission.hash);
    doc = MakeProofDocument(*tree, 3, HashOperation(h, mission.operations[3]));
  }
  Mission mission;
  std::unique_ptr<MissionTree> tree;
  ProofDocument doc;
};

TEST(ProofJsonTest, HasTheDocumentedFieldsAndRoundTrips) {
  Fixture f;
  const std::string text = ProofDocumentToJson(f.doc);
  const auto j = nlohmann::json::parse(text);
  for (const char* key : {"scheme", "hash", "root", "size", "index", "h_s", "h_a", "leaf", "path"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["index"], 3);
  EXPECT_EQ(j["size"], 6);
  EXPECT_EQ(j["leaf"], f.tree->tree().leaf(3).hex());
  auto back = ParseProofDocument(text);
  ASSERT_TRUE(back.ok()) << back.error();
  EXPECT_EQ(back->proof.inclusion.path, f.doc.proof.inclusion.path);
  EXPECT_EQ(back->proof.evidence, f.doc.proof.evidence);
  TreeHasher th(back->scheme, back->hash);
  EXPECT_TRUE(VerifyOperationProof(th, back->proof, f.tree->root()).ok());
}

// Found by tests/fuzz (proof_json): a document parsed without "leaf" printed
// "leaf": "", which the parser then refused.
TEST(ProofJsonTest, ADocumentWithoutLeafPrintsWithoutItAndParsesBack) {
  Fixture f;
  auto j = nlohmann::json::parse(ProofDocumentToJson(f.doc));
  j.erase("leaf");
  auto parsed = ParseProofDocument(j.dump());
  ASSERT_TRUE(parsed.ok()) << parsed.error();
  const std::string printed = ProofDocumentToJson(*parsed);
  EXPECT_FALSE(nlohmann::json::parse(printed).contains("leaf")) << printed;
  auto again = ParseProofDocument(printed);
  ASSERT_TRUE(again.ok()) << again.error();
  EXPECT_EQ(again->proof.inclusion.path, f.doc.proof.inclusion.path);
}

TEST(ProofJsonTest, MalformedDocumentsAreRefused) {
  Fixture f;
  const auto good = nlohmann::json::parse(ProofDocumentToJson(f.doc));
  auto with = [&](const char* key, nlohmann::json value) {
    auto j = good;
    j[key] = value;
    return j.dump();
  };
  auto without = [&](const char* key) {
    auto j = good;
    j.erase(key);
    return j.dump();
  };
  const std::vector<std::string> bad = {
      "", "[]", "{", with("scheme", "x"), with("hash", "md5"), with("size", -1), with("index", "3"),
      with("h_s", "00"), with("h_a", "zz"), with("root", 5), with("path", "abc"), with("path", {"00"}),
      with("path", nlohmann::json::array({good["path"][0], 7})), without("path"), without("h_s"), without("size"),
      with("path", std::vector<std::string>(65, good["path"][0].get<std::string>()))};
  for (const auto& text : bad) EXPECT_TRUE(ParseProofDocument(text).Is(ErrorCode::kInvalidArgument)) << text;
}

TEST(ProofJsonTest, AnUnknownFieldIsRefusedByName) {
  Fixture f;
  auto j = nlohmann::json::parse(ProofDocumentToJson(f.doc));
  j["inde"] = 3;
  auto parsed = ParseProofDocument(j.dump());
  ASSERT_FALSE(parsed.ok());
  EXPECT_NE(parsed.error().find("unknown field \"inde\""), std::string::npos) << parsed.error();
}

}  // namespace
}  // namespace swarmproof
