#include "mission/announcement.h"

#include <cstring>
#include <string>

#include "mission/tree_file.h"

namespace swarmproof {
namespace {

constexpr char kDomainTagV1[] = "swarmproof-mission-announcement-v1";  // sizeof includes the 0x00
constexpr char kDomainTagV2[] = "swarmproof-mission-announcement-v2";
constexpr char kFileMagic[8] = {'S', 'W', 'P', 'A', 'N', 'N', 'C', '\n'};   // without an update
constexpr char kFileMagicV2[8] = {'S', 'W', 'P', 'A', 'N', 'N', '2', '\n'};  // with one

std::vector<uint8_t> SignedBytes(const char* tag, size_t tag_size, uint64_t version, const Digest& root,
                                 std::span<const uint8_t> tree_file) {
  std::vector<uint8_t> out(tag, tag + tag_size);
  for (int i = 7; i >= 0; --i) out.push_back(static_cast<uint8_t>(version >> (8 * i)));
  out.push_back(static_cast<uint8_t>(root.size()));
  out.insert(out.end(), root.data(), root.data() + root.size());
  uint8_t digest[32];
  Hasher sha(HashAlgorithm::kSha256);
  sha.Hash({tree_file}, digest);
  out.insert(out.end(), digest, digest + sizeof digest);
  return out;
}

bool SignatureHolds(const MissionAnnouncement& a, const Ed25519PublicKey& key) {
  if (Ed25519Verify(key, AnnouncementSignedBytes(a.version, a.root, a.tree_file, a.update), a.signature)) return true;
  // The v1 form says nothing of updates, so it can vouch only for none.
  return !a.update && Ed25519Verify(key, AnnouncementSignedBytesV1(a.version, a.root, a.tree_file), a.signature);
}

std::string Short(const Digest& d) { return d.hex().substr(0, 12) + "..."; }

}  // namespace

std::vector<uint8_t> AnnouncementSignedBytesV1(uint64_t version, const Digest& root, std::span<const uint8_t> tree_file) {
  return SignedBytes(kDomainTagV1, sizeof kDomainTagV1, version, root, tree_file);
}

std::vector<uint8_t> AnnouncementSignedBytes(uint64_t version, const Digest& root, std::span<const uint8_t> tree_file,
                                             const std::optional<MissionUpdate>& update) {
  std::vector<uint8_t> out = SignedBytes(kDomainTagV2, sizeof kDomainTagV2, version, root, tree_file);
  out.push_back(update ? 1 : 0);
  if (update) {
    const std::vector<uint8_t> u = EncodeUpdate(*update);
    out.push_back(static_cast<uint8_t>(u.size() >> 8));
    out.push_back(static_cast<uint8_t>(u.size()));
    out.insert(out.end(), u.begin(), u.end());
  }
  return out;
}

Result<MissionAnnouncement> SignAnnouncement(uint64_t version, const MissionTree& tree, const Ed25519PrivateKey& key,
                                             std::optional<MissionUpdate> update) {
  MissionAnnouncement a;
  a.version = version;
  a.root = tree.root();
  a.tree_file = EncodeTreeFile(tree);
  a.update = std::move(update);
  auto sig = Ed25519Sign(key, AnnouncementSignedBytes(version, a.root, a.tree_file, a.update));
  if (!sig.ok()) return sig.failure();
  a.signature = std::move(sig).value();
  return a;
}

Result<AnnouncementVerdict> CheckAnnouncement(const MissionAnnouncement& a, const Ed25519PublicKey& operator_key,
                                              const std::optional<HeldMission>& held) {
  if (!SignatureHolds(a, operator_key)) {
    return Error::Mismatch("signature is not the operator's (unsigned, wrongly signed, or altered in transit)");
  }
  if (a.version > kMaxAnnouncementVersion) {
    return Error::InvalidArgument("version " + std::to_string(a.version) + " is above the bound " +
                                  std::to_string(kMaxAnnouncementVersion));
  }
  if (held && held->version <= kMaxAnnouncementVersion) {
    if (a.version < held->version) {
      return Error::InvalidArgument("version " + std::to_string(a.version) + " is older than the held version " +
                                    std::to_string(held->version));
    }
    if (a.version == held->version) {
      if (a.root == held->root) return AnnouncementVerdict{AnnouncementVerdict::Kind::kAlreadyHeld, nullptr, 0, "already held"};
      return Error::Mismatch("version " + std::to_string(a.version) + " is held with another root; a new mission needs a new version");
    }
  }
  auto tree = DecodeTreeFile(a.tree_file);
  if (!tree.ok()) return tree.failure().Wrapped("tree: ");
  if (!(tree->root() == a.root)) return Error::Mismatch("tree does not hash to the announced root");
  AnnouncementVerdict v{AnnouncementVerdict::Kind::kNew, std::make_shared<const MissionTree>(std::move(tree).value()), 0,
                        "a new mission"};
  if (!a.update || !held || !held->tree) {
    if (a.update) v.how = "an update, but no mission is held: starting afresh";
    return v;
  }
  const MissionUpdate& u = *a.update;
  if (u.from_version != held->version) {
    v.how = std::string(UpdateKindName(u.kind)) + " from version " + std::to_string(u.from_version) + ", this robot holds " +
            std::to_string(held->version) + ": starting afresh, peers prove back what it held";
    return v;
  }
  if (auto s = CheckUpdate(u, held->version, *held->tree, *v.tree); !s.ok()) {
    return s.failure().Wrapped(std::string(UpdateKindName(u.kind)) + " refused: ");
  }
  v.carried = u.carried;
  v.how = std::string(UpdateKindName(u.kind)) + " of version " + std::to_string(u.from_version) + " (" + Short(u.old_root) +
          ", " + std::to_string(u.old_size) + " operations): " + std::to_string(u.carried) + " carried over";
  return v;
}

std::vector<uint8_t> EncodeAnnouncement(const MissionAnnouncement& a) {
  // Without an update, the file is byte for byte what it was before updates
  // existed; with one, the update follows the signature.
  const char* magic = a.update ? kFileMagicV2 : kFileMagic;
  std::vector<uint8_t> out(magic, magic + sizeof kFileMagic);
  auto put64 = [&](uint64_t v) {
    for (int i = 0; i < 8; ++i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  put64(a.version);
  out.push_back(static_cast<uint8_t>(a.root.size()));
  out.insert(out.end(), a.root.data(), a.root.data() + a.root.size());
  out.push_back(static_cast<uint8_t>(a.signature.size()));
  out.insert(out.end(), a.signature.begin(), a.signature.end());
  if (a.update) {
    const std::vector<uint8_t> u = EncodeUpdate(*a.update);
    put64(u.size());
    out.insert(out.end(), u.begin(), u.end());
  }
  put64(a.tree_file.size());
  out.insert(out.end(), a.tree_file.begin(), a.tree_file.end());
  return out;
}

Result<MissionAnnouncement> DecodeAnnouncement(std::span<const uint8_t> b) {
  // Integrity is the signature's job: a damaged file fails CheckAnnouncement.
  size_t pos = 0;
  auto need = [&](size_t n) { return b.size() - pos >= n; };
  auto get64 = [&] {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= uint64_t{b[pos++]} << (8 * i);
    return v;
  };
  if (!need(sizeof kFileMagic)) return Error::Corruption("not a swarmproof announcement file");
  const bool with_update = std::memcmp(b.data(), kFileMagicV2, sizeof kFileMagicV2) == 0;
  if (!with_update && std::memcmp(b.data(), kFileMagic, sizeof kFileMagic) != 0) {
    return Error::Corruption("not a swarmproof announcement file");
  }
  pos = sizeof kFileMagic;
  MissionAnnouncement a;
  if (!need(9)) return Error::Corruption("announcement file is truncated");
  a.version = get64();
  const size_t root_len = b[pos++];
  if (root_len > kMaxDigestSize || !need(root_len + 1)) return Error::Corruption("announcement file is truncated or malformed");
  a.root = Digest(b.subspan(pos, root_len));
  pos += root_len;
  const size_t sig_len = b[pos++];
  if (!need(sig_len + 8)) return Error::Corruption("announcement file is truncated");
  a.signature.assign(b.begin() + pos, b.begin() + pos + sig_len);
  pos += sig_len;
  if (with_update) {
    const uint64_t update_len = get64();
    if (update_len > kMaxEncodedUpdateBytes || !need(update_len + 8)) return Error::Corruption("announcement file is truncated");
    auto u = DecodeUpdate(b.subspan(pos, update_len));
    if (!u.ok()) return u.failure().Wrapped("announcement file: ");
    a.update = std::move(u).value();
    pos += update_len;
  }
  const uint64_t tree_len = get64();
  if (tree_len != b.size() - pos) return Error::Corruption("announcement file is truncated or padded");
  a.tree_file.assign(b.begin() + pos, b.end());
  return a;
}

}  // namespace swarmproof
