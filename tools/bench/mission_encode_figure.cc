#include "tools/bench/mission_encode_figure.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "crypto/hasher.h"
#include "merkle/tree_hasher.h"
#include "mission/mission.h"
#include "mission/mission_tree.h"
#include "mission/operation.h"
#include "mission/tree_file.h"

namespace swarmproof::bench {
namespace {

using Clock = std::chrono::steady_clock;

// A mission file as an operator would write one: every operation distinct,
// a third of them with a location.
std::string LargeMissionText(uint64_t operations) {
  std::string text = "{\"name\": \"large\", \"operations\": [\n";
  text.reserve(operations * 64);
  for (uint64_t i = 0; i < operations; ++i) {
    text += "  {\"sensor\": \"piece " + std::to_string(i) + "\", \"action\": \"place\"";
    if (i % 3 == 0) text += ", \"location\": \"(" + std::to_string(i % 1000) + "," + std::to_string(i / 1000) + ")\"";
    text += i + 1 < operations ? "},\n" : "}\n";
  }
  return text + "]}\n";
}

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// What `swarmctl mission encode` does between reading the file and writing
// the tree file.
size_t Encode(const std::string& text) {
  auto mission = ParseMission(text);
  if (!mission.ok()) {
    std::fprintf(stderr, "the large mission does not parse: %s\n", mission.error().c_str());
    std::abort();
  }
  return EncodeTreeFile(MissionTree::Encode(*mission)).size();
}

// The floor: nlohmann's plain parse and every operation's leaf hash.
size_t ParseAndHash(const std::string& text) {
  const nlohmann::json doc = nlohmann::json::parse(text);
  Hasher hasher(HashAlgorithm::kSha256);
  TreeHasher tree_hasher(TreeScheme::kRfc9162, HashAlgorithm::kSha256);
  size_t hashed = 0;
  for (const auto& o : doc["operations"]) {
    Operation op{o["sensor"].get<std::string>(), o["action"].get<std::string>(), std::nullopt};
    if (auto it = o.find("location"); it != o.end()) op.location = it->get<std::string>();
    hashed += OperationLeafHash(tree_hasher, HashOperation(hasher, op)).size();
  }
  return hashed;
}

}  // namespace

double PrintMissionEncodeFigure(uint64_t operations) {
  const std::string text = LargeMissionText(operations);
  double encode_s = 1e300, floor_s = 1e300;
  size_t sink = 0;
  for (int pass = 0; pass < 3; ++pass) {
    auto t0 = Clock::now();
    sink += ParseAndHash(text);
    floor_s = std::min(floor_s, Seconds(t0));
    t0 = Clock::now();
    sink += Encode(text);
    encode_s = std::min(encode_s, Seconds(t0));
  }
  const double ratio = encode_s / floor_s;
  std::printf("\nLarge mission: %llu operations, %.1f MB of JSON (best of 3; checksum %zu)\n",
              static_cast<unsigned long long>(operations), static_cast<double>(text.size()) / 1e6, sink % 997);
  std::printf("  parse + hash   %8.3f s   (nlohmann parse, every leaf hashed)\n", floor_s);
  std::printf("  encode         %8.3f s   (strict parse, checks, tree, tree file)\n", encode_s);
  std::printf("  ratio          %8.2fx    goal < %.0fx  %s\n", ratio, kGoalEncodeRatio,
              ratio < kGoalEncodeRatio ? "PASS" : "MISS");
  return ratio;
}

}  // namespace swarmproof::bench
