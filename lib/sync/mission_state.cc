#include "sync/mission_state.h"

#include <algorithm>
#include <cstring>
#include <string>

namespace swarmproof {
namespace {

constexpr char kMagic[8] = {'S', 'W', 'P', 'S', 'T', 'A', 'T', 'E'};
constexpr uint8_t kVersion = 1;
constexpr size_t kChecksum = 32;

void PutU64(std::vector<uint8_t>* out, uint64_t v) {
  for (int i = 0; i < 8; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void PutU32(std::vector<uint8_t>* out, uint32_t v) {
  for (int i = 0; i < 4; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}
void PutDigest(std::vector<uint8_t>* out, const Digest& d) { out->insert(out->end(), d.data(), d.data() + d.size()); }

// Reads fixed-size fields from a byte span, remembering whether it ran out.
class Reader {
 public:
  explicit Reader(std::span<const uint8_t> b) : b_(b) {}
  bool Has(size_t n) const { return b_.size() - pos_ >= n; }
  uint8_t U8() { return b_[pos_++]; }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t{b_[pos_++]} << (8 * i);
    return v;
  }
  uint64_t U64() {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t{b_[pos_++]} << (8 * i);
    return v;
  }
  Digest Take(size_t n) {
    Digest d(b_.subspan(pos_, n));
    pos_ += n;
    return d;
  }
  size_t pos() const { return pos_; }

 private:
  std::span<const uint8_t> b_;
  size_t pos_ = 0;
};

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
  std::vector<uint8_t> out(kMagic, kMagic + sizeof kMagic);
  out.push_back(kVersion);
  out.push_back(static_cast<uint8_t>(state.tree().algorithm()));
  out.insert(out.end(), 6, 0);
  PutDigest(&out, state.tree().root());
  PutU64(&out, state.index());
  for (const OperationRecord& r : state.records()) {
    out.push_back(static_cast<uint8_t>(r.origin));
    PutU32(&out, r.from);
    out.push_back(r.evidence.h_l ? 1 : 0);
    PutDigest(&out, r.evidence.h_s);
    PutDigest(&out, r.evidence.h_a);
    if (r.evidence.h_l) PutDigest(&out, *r.evidence.h_l);
  }
  out.resize(out.size() + kChecksum);
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({std::span<const uint8_t>(out.data(), out.size() - kChecksum)}, out.data() + out.size() - kChecksum);
  return out;
}

Result<MissionState> DecodeMissionState(std::shared_ptr<const MissionTree> tree, std::span<const uint8_t> bytes) {
  const size_t h = DigestSize(tree->algorithm());
  if (bytes.size() < 16 + h + 8 + kChecksum || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    return Error::Corruption("not a swarmproof state file (bad magic or too short)");
  }
  uint8_t sum[32];
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({bytes.first(bytes.size() - kChecksum)}, sum);
  if (std::memcmp(sum, bytes.data() + bytes.size() - kChecksum, kChecksum) != 0) {
    return Error::Corruption("state file checksum does not match: truncated or corrupt");
  }
  Reader r(bytes.first(bytes.size() - kChecksum));
  r.Take(8);
  if (r.U8() != kVersion) return Error::Corruption("state file format version is not supported");
  if (r.U8() != static_cast<uint8_t>(tree->algorithm())) return Error::Corruption("state file uses another hash algorithm than the mission");
  // Zero as the format says, so that one state has exactly one file.
  for (int i = 0; i < 6; ++i) {
    if (r.U8() != 0) return Error::Corruption("state file has a non-zero reserved header byte");
  }
  if (!(r.Take(h) == tree->root())) return Error::Corruption("state file belongs to another mission (root differs)");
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
    e.h_s = r.Take(h);
    e.h_a = r.Take(h);
    if (has_l) e.h_l = r.Take(h);
    if (auto s = state.Complete(th, e, static_cast<Origin>(origin), from); !s.ok()) {
      return Error::Corruption("state file record " + std::to_string(k) + " does not match the mission: " + s.error());
    }
  }
  if (r.Has(1)) return Error::Corruption("state file has trailing bytes");
  return state;
}

}  // namespace swarmproof
