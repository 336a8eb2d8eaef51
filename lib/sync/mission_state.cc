#include "sync/mission_state.h"

#include <algorithm>
#include <string>

#include "crypto/framed_file.h"
#include "util/byte_codec.h"

namespace swarmproof {
namespace {

constexpr FrameFormat kFrame{.magic = "SWPSTATE",
                             .version_field = FrameVersion::kU8,
                             .version = 1,
                             .oldest_version = 1,
                             .kind = "swarmproof state file",
                             .name = "state file"};
constexpr size_t kReservedBytes = 6;

}  // namespace

Status MissionState::Complete(TreeHasher& hasher, const OperationHashes& evidence, Origin origin, RobotId from) {
  if (done()) return Error::InvalidArgument("the mission is already complete");
  if (!tree_->Matches(hasher, index(), evidence)) {
    return Error::Mismatch("evidence is not operation " + std::to_string(index()));
  }
  records_.push_back({evidence, origin, from});
  if (origin == Origin::kPerformed) ++performed_;
  return OkStatus();
}

Result<MissionState> MissionState::Carry(std::shared_ptr<const MissionTree> tree, const MissionState& from, uint64_t keep) {
  MissionState next(tree);
  TreeHasher th(tree->scheme(), tree->algorithm());
  const uint64_t n = std::min(keep, from.index());
  for (uint64_t k = 0; k < n; ++k) {
    const OperationRecord& r = from.records()[k];
    if (auto s = next.Complete(th, r.evidence, r.origin, r.from); !s.ok()) {
      return Error::Mismatch("operation " + std::to_string(k) + " held does not carry over: " + s.error());
    }
  }
  return next;
}

std::vector<uint8_t> EncodeMissionState(const MissionState& state) {
  ByteWriter out = BeginFrame(kFrame);
  out.U8(static_cast<uint8_t>(state.tree().algorithm()));
  for (size_t i = 0; i < kReservedBytes; ++i) out.U8(0);
  out.Bytes(state.tree().root().span());
  out.U64(state.index());
  for (const OperationRecord& r : state.records()) {
    out.U8(static_cast<uint8_t>(r.origin));
    out.U32(r.from);
    out.U8(r.evidence.h_l ? 1 : 0);
    out.Bytes(r.evidence.h_s.span());
    out.Bytes(r.evidence.h_a.span());
    if (r.evidence.h_l) out.Bytes(r.evidence.h_l->span());
  }
  return EndFrame(kFrame, std::move(out));
}

Result<MissionState> DecodeMissionState(std::shared_ptr<const MissionTree> tree, std::span<const uint8_t> bytes) {
  const size_t h = DigestSize(tree->algorithm());
  // The algorithm, the reserved bytes, the root and the count.
  const auto frame = Unframe(kFrame, bytes, 1 + kReservedBytes + h + 8);
  if (!frame.ok()) return frame.failure();
  ByteReader r(frame->payload);
  if (r.U8() != static_cast<uint8_t>(tree->algorithm())) return Error::Corruption("state file uses another hash algorithm than the mission");
  // Zero as the format says, so that one state has exactly one file.
  for (size_t i = 0; i < kReservedBytes; ++i) {
    if (r.U8() != 0) return Error::Corruption("state file has a non-zero reserved header byte");
  }
  if (!(Digest(r.Bytes(h)) == tree->root())) {
    return Error::Corruption("state file belongs to another mission (root differs)");
  }
  const uint64_t count = r.U64();
  if (count > tree->size()) return Error::Corruption("state file claims more operations than the mission has");
  MissionState state(tree);
  TreeHasher th(tree->scheme(), tree->algorithm());
  for (uint64_t k = 0; k < count; ++k) {
    if (!r.Has(6)) return Error::Corruption("state file ends inside record " + std::to_string(k));
    const uint8_t origin = r.U8();
    const RobotId from = r.U32();
    const uint8_t has_l = r.U8();
    if (origin != 1 && origin != 2) return Error::Corruption("state file record " + std::to_string(k) + " has a bad origin");
    if (has_l > 1) return Error::Corruption("state file record " + std::to_string(k) + " is malformed");
    if (!r.Has(h * (2 + has_l))) return Error::Corruption("state file ends inside record " + std::to_string(k));
    OperationHashes e;
    e.h_s = Digest(r.Bytes(h));
    e.h_a = Digest(r.Bytes(h));
    if (has_l) e.h_l = Digest(r.Bytes(h));
    if (auto s = state.Complete(th, e, static_cast<Origin>(origin), from); !s.ok()) {
      return Error::Corruption("state file record " + std::to_string(k) + " does not match the mission: " + s.error());
    }
  }
  if (r.Has(1)) return Error::Corruption("state file has trailing bytes");
  return state;
}

}  // namespace swarmproof
