// libFuzzer target: mission files (lib/mission/mission.h), which the
// operator's tools read. Invariants: nothing crashes or throws; every
// refusal is one line; a mission that parses has operations, as many as its
// colours (foraging) or walls (maze), and encodes to a tree of exactly that
// many operations, each of which matches its own evidence; that tree's file
// decodes to the same root.
#include <cstdint>
#include <string>
#include <string_view>

#include "fuzz_check.h"
#include "mission/mission.h"
#include "mission/mission_tree.h"
#include "mission/tree_file.h"

namespace swarmproof::fuzz {
namespace {

void Run(std::string_view text) {
  Result<Mission> mission = ParseMission(text);
  if (!mission.ok()) return CheckRefusal(mission.error());
  const Mission& m = *mission;
  FUZZ_CHECK(!m.operations.empty(), "a parsed mission without operations");
  if (m.kind == MissionKind::kForaging) FUZZ_CHECK(m.operations.size() == m.colours.size(), "colours != operations");
  if (m.kind == MissionKind::kMaze) FUZZ_CHECK(m.operations.size() == m.wall_order.size(), "walls != operations");

  const MissionTree tree = MissionTree::Encode(m);
  FUZZ_CHECK(tree.size() == m.operations.size(), "the tree's size is not the operation count");
  FUZZ_CHECK(tree.scheme() == m.scheme && tree.algorithm() == m.hash, "the tree has another scheme or hash");
  Hasher hasher(m.hash);
  TreeHasher th(m.scheme, m.hash);
  for (uint64_t i = 0; i < tree.size(); ++i) {
    const OperationHashes evidence = HashOperation(hasher, m.operations[i]);
    FUZZ_CHECK(tree.Matches(th, i, evidence), "operation " + std::to_string(i) + " does not match its own evidence");
  }
  Result<MissionTree> decoded = DecodeTreeFile(EncodeTreeFile(tree));
  FUZZ_CHECK(decoded.ok() && decoded->root() == tree.root(), "the mission's tree file does not round-trip");
}

}  // namespace
}  // namespace swarmproof::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  swarmproof::fuzz::Run(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
