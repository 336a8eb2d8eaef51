#include "daemon/swarmd/state_store.h"

#include "platform/file_io.h"

namespace swarmproof {
namespace {

constexpr char kAnnouncement[] = "mission.ann";
constexpr char kHead[] = "mission.head";
constexpr char kRevocation[] = "revoked.bin";
constexpr char kState[] = "state.bin";
constexpr char kRecords[] = "records.bin";
constexpr size_t kMaxFile = size_t{64} << 20;

}  // namespace

Result<StateStore> StateStore::Open(const std::string& dir, FileSystem* fs) {
  if (dir.empty()) return StateStore("", fs);
  if (Status s = CreateDirDurably(*fs, dir); !s.ok()) {
    return s.failure().Wrapped(dir + ": cannot create the state directory: ");
  }
  return StateStore(dir, fs);
}

void StateStore::Quarantine(const std::string& name) {
  // Best effort: a file left in place is refused again on the next start.
  (void)fs_->Rename(Path(name), Path(name) + ".corrupt");
}

Result<std::optional<std::vector<uint8_t>>> StateStore::Read(const std::string& name) {
  if (!enabled()) return std::optional<std::vector<uint8_t>>();
  auto bytes = fs_->ReadFile(Path(name), kMaxFile);
  if (bytes.Is(ErrorCode::kNotFound)) return std::optional<std::vector<uint8_t>>();
  if (!bytes.ok()) {
    // Too large to be a file this store wrote: as corrupt as a bad checksum.
    if (bytes.Is(ErrorCode::kCorruption)) Quarantine(name);
    return bytes.failure().Wrapped(Path(name) + ": ", bytes.Is(ErrorCode::kCorruption) ? " (moved aside)" : "");
  }
  return std::optional<std::vector<uint8_t>>(std::move(bytes).value());
}

Result<std::optional<MissionAnnouncement>> StateStore::LoadAnnouncement() {
  auto bytes = Read(kAnnouncement);
  if (!bytes.ok()) return bytes.failure();
  if (!bytes->has_value()) return std::optional<MissionAnnouncement>();
  auto a = DecodeAnnouncement(**bytes);
  if (!a.ok()) {
    Quarantine(kAnnouncement);
    return a.failure().Wrapped(Path(kAnnouncement) + ": ", " (moved aside)");
  }
  return std::optional<MissionAnnouncement>(std::move(a).value());
}

Result<std::optional<StateStore::HeldHeadFile>> StateStore::LoadHead() {
  auto bytes = Read(kHead);
  if (!bytes.ok()) return bytes.failure();
  if (!bytes->has_value()) return std::optional<HeldHeadFile>();
  HeldHeadFile f;
  f.bytes = std::move(**bytes);
  auto a = DecodeHeldHead(f.bytes, &f.leaves);
  if (!a.ok()) {
    Quarantine(kHead);
    return a.failure().Wrapped(Path(kHead) + ": ", " (moved aside)");
  }
  f.head = std::move(a).value();
  // The span points into the vector's heap buffer, which moves with it.
  return std::optional<HeldHeadFile>(std::move(f));
}

Result<std::optional<Revocation>> StateStore::LoadRevocation() {
  auto bytes = Read(kRevocation);
  if (!bytes.ok()) return bytes.failure();
  if (!bytes->has_value()) return std::optional<Revocation>();
  auto r = DecodeRevocation(**bytes);
  if (!r.ok()) {
    Quarantine(kRevocation);
    return r.failure().Wrapped(Path(kRevocation) + ": ", " (moved aside)");
  }
  return std::optional<Revocation>(std::move(r).value());
}

Status StateStore::SaveRevocation(const Revocation& r) {
  if (!enabled()) return OkStatus();
  return WriteFileAtomic(*fs_, Path(kRevocation), EncodeRevocation(r));
}

Result<std::optional<MissionState>> StateStore::LoadState(std::shared_ptr<const MissionTree> tree) {
  auto bytes = Read(kState);
  if (!bytes.ok()) return bytes.failure();
  if (!bytes->has_value()) return std::optional<MissionState>();
  auto s = DecodeMissionState(std::move(tree), **bytes);
  if (!s.ok()) {
    Quarantine(kState);
    return s.failure().Wrapped(Path(kState) + ": ", " (moved aside)");
  }
  return std::optional<MissionState>(std::move(s).value());
}

Result<std::vector<SignedRecord>> StateStore::LoadRecords() {
  auto bytes = Read(kRecords);
  if (!bytes.ok()) return bytes.failure();
  if (!bytes->has_value()) return std::vector<SignedRecord>();
  auto r = DecodeRecordFile(**bytes);
  if (!r.ok()) {
    Quarantine(kRecords);
    return r.failure().Wrapped(Path(kRecords) + ": ", " (moved aside)");
  }
  return r;
}

Status StateStore::SaveRecords(std::span<const SignedRecord> records) {
  if (!enabled()) return OkStatus();
  return WriteFileAtomic(*fs_, Path(kRecords), EncodeRecordFile(records));
}

Status StateStore::SaveAnnouncement(const MissionAnnouncement& a) {
  if (!enabled()) return OkStatus();
  if (Status s = WriteFileAtomic(*fs_, Path(kAnnouncement), EncodeAnnouncement(a)); !s.ok()) return s;
  return RemoveOwn(kHead);
}

Status StateStore::SaveHead(const HeadAnnouncement& a, const MissionTree& tree) {
  if (!enabled()) return OkStatus();
  // The leaves are the tree's first n stored nodes: written from there.
  const std::span<const uint8_t> leaves(tree.tree().Node(0, 0), tree.size() * tree.tree().digest_size());
  const std::vector<uint8_t> prefix = EncodeHeldHeadPrefix(a, leaves.size());
  if (Status s = WriteFileAtomic(*fs_, Path(kHead), {prefix, leaves}); !s.ok()) return s;
  return RemoveOwn(kAnnouncement);
}

Status StateStore::RemoveOwn(const std::string& name) {
  // Written after the new mission's file, so a crash between the two leaves
  // both, and Restore takes the head (the newer form) first.
  auto exists = fs_->Exists(Path(name));
  if (!exists.ok()) return exists.failure();
  if (!*exists) return OkStatus();
  if (Status s = fs_->Remove(Path(name)); !s.ok()) return s;
  return fs_->SyncDir(dir_);
}

Status StateStore::SaveState(const MissionState& s) {
  if (!enabled()) return OkStatus();
  return WriteFileAtomic(*fs_, Path(kState), EncodeMissionState(s));
}

}  // namespace swarmproof
