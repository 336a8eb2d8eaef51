// libFuzzer target: the accepted announcement swarmd keeps in its state
// directory (lib/mission/announcement.h, EncodeAnnouncement's format), read
// back on restart and checked again with the operator's key
// (CheckAnnouncement, here with the fixtures' key, holding nothing, and
// holding the announced version). Invariants: nothing crashes; every
// refusal is one line; a file that decodes is exactly the encoding of what
// it decodes to; an announcement that is accepted as new carries a tree
// file that decodes to a tree with the announced root, and one accepted as
// already held has the held version and root.
#include <algorithm>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "fixtures.h"
#include "fuzz_check.h"
#include "mission/announcement.h"
#include "mission/tree_file.h"

namespace swarmproof::fuzz {
namespace {

void Check(const MissionAnnouncement& a, const std::optional<HeldMission>& held) {
  Result<AnnouncementVerdict> verdict = CheckAnnouncement(a, FixtureOperatorPublicKey(), held);
  if (!verdict.ok()) return CheckRefusal(verdict.error());
  if (verdict->kind == AnnouncementVerdict::Kind::kAlreadyHeld) {
    FUZZ_CHECK(held && held->version == a.version && held->root == a.root, "accepted as held, but not the held one");
    return;
  }
  FUZZ_CHECK(!held || held->version < a.version, "accepted as new with a version not above the held one");
  FUZZ_CHECK(verdict->tree != nullptr && verdict->tree->root() == a.root, "accepted a tree of another root");
  Result<MissionTree> tree = DecodeTreeFile(a.tree_file);
  FUZZ_CHECK(tree.ok() && tree->root() == a.root, "accepted a tree file that does not decode to the root");
}

void Run(std::span<const uint8_t> input) {
  Result<MissionAnnouncement> a = DecodeAnnouncement(input);
  if (!a.ok()) return CheckRefusal(a.error());
  const std::vector<uint8_t> again = EncodeAnnouncement(*a);
  FUZZ_CHECK(std::equal(again.begin(), again.end(), input.begin(), input.end()),
             "a decoded announcement file is not the encoding of its announcement");
  Check(*a, std::nullopt);
  Check(*a, HeldMission{a->version, a->root, nullptr});
  if (a->version > 0) Check(*a, HeldMission{a->version - 1, a->root, nullptr});
}

}  // namespace
}  // namespace swarmproof::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  swarmproof::fuzz::Run({data, size});
  return 0;
}
