#include "mission/announcement.h"

#include <algorithm>
#include <string_view>

#include "util/byte_codec.h"

#include <cstring>
#include <string>

#include "mission/tree_file.h"

namespace swarmproof {
namespace {

constexpr char kDomainTagV1[] = "swarmproof-mission-announcement-v1";  // sizeof includes the 0x00
constexpr char kDomainTagV2[] = "swarmproof-mission-announcement-v2";
constexpr char kDomainTagV3[] = "swarmproof-mission-announcement-v3";  // the tree's head, not its file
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

// 0x00, or 0x01 | length (u16 BE) | EncodeUpdate(update): the signed forms' tail.
void AppendUpdate(const std::optional<MissionUpdate>& update, std::vector<uint8_t>* out) {
  out->push_back(update ? 1 : 0);
  if (!update) return;
  const std::vector<uint8_t> u = EncodeUpdate(*update);
  out->push_back(static_cast<uint8_t>(u.size() >> 8));
  out->push_back(static_cast<uint8_t>(u.size()));
  out->insert(out->end(), u.begin(), u.end());
}

Status SignInto(const Ed25519PrivateKey& key, const std::vector<uint8_t>& signed_bytes, std::vector<uint8_t>* signature) {
  auto sig = Ed25519Sign(key, signed_bytes);
  if (!sig.ok()) return sig.failure();
  *signature = std::move(sig).value();
  return OkStatus();
}

bool SignatureHolds(const MissionAnnouncement& a, const Ed25519PublicKey& key) {
  return TreeFileSignatureHolds(a.version, a.root, a.tree_file, a.update, a.signature, key);
}

std::string Short(const Digest& d) { return d.hex().substr(0, 12) + "..."; }

}  // namespace

bool TreeFileSignatureHolds(uint64_t version, const Digest& root, std::span<const uint8_t> tree_file,
                            const std::optional<MissionUpdate>& update, std::span<const uint8_t> signature,
                            const Ed25519PublicKey& key) {
  if (Ed25519Verify(key, AnnouncementSignedBytes(version, root, tree_file, update), signature)) return true;
  // The v1 form says nothing of updates, so it can vouch only for none.
  return !update && Ed25519Verify(key, AnnouncementSignedBytesV1(version, root, tree_file), signature);
}

bool HeadSignatureHolds(const HeadAnnouncement& a, const Ed25519PublicKey& key) {
  return Ed25519Verify(key, AnnouncementSignedBytesV3(a.version, a.head, a.update), a.signature);
}

std::vector<uint8_t> AnnouncementSignedBytesV1(uint64_t version, const Digest& root, std::span<const uint8_t> tree_file) {
  return SignedBytes(kDomainTagV1, sizeof kDomainTagV1, version, root, tree_file);
}

std::vector<uint8_t> AnnouncementSignedBytes(uint64_t version, const Digest& root, std::span<const uint8_t> tree_file,
                                             const std::optional<MissionUpdate>& update) {
  std::vector<uint8_t> out = SignedBytes(kDomainTagV2, sizeof kDomainTagV2, version, root, tree_file);
  AppendUpdate(update, &out);
  return out;
}

Result<MissionAnnouncement> SignAnnouncement(uint64_t version, const MissionTree& tree, const Ed25519PrivateKey& key,
                                             std::optional<MissionUpdate> update) {
  MissionAnnouncement a{version, tree.root(), EncodeTreeFile(tree), std::move(update), {}};
  if (auto s = SignInto(key, AnnouncementSignedBytes(version, a.root, a.tree_file, a.update), &a.signature); !s.ok()) {
    return s.failure();
  }
  return a;
}

namespace {

// The version rules both forms share: nullopt to go on checking, the
// verdict when the mission is already held, or why the version is refused.
Result<std::optional<AnnouncementVerdict>> CheckVersion(uint64_t version, const Digest& root,
                                                        const std::optional<HeldMission>& held) {
  if (version > kMaxAnnouncementVersion) {
    return Error::InvalidArgument("version " + std::to_string(version) + " is above the bound " +
                                  std::to_string(kMaxAnnouncementVersion));
  }
  if (held && held->version <= kMaxAnnouncementVersion) {
    if (version < held->version) {
      return Error::InvalidArgument("version " + std::to_string(version) + " is older than the held version " +
                                    std::to_string(held->version));
    }
    if (version == held->version) {
      if (root == held->root) {
        return std::optional<AnnouncementVerdict>(
            AnnouncementVerdict{AnnouncementVerdict::Kind::kAlreadyHeld, nullptr, 0, "already held"});
      }
      return Error::Mismatch("version " + std::to_string(version) +
                             " is held with another root; a new mission needs a new version");
    }
  }
  return std::optional<AnnouncementVerdict>();
}

// What a robot keeps of `held` when it takes `tree` (checked to be the
// announced one) with `update`: the rules at the top of the header.
Result<AnnouncementVerdict> Carry(const std::optional<MissionUpdate>& update, std::shared_ptr<const MissionTree> tree,
                                  const std::optional<HeldMission>& held) {
  AnnouncementVerdict v{AnnouncementVerdict::Kind::kNew, std::move(tree), 0, "a new mission"};
  if (!update || !held || !held->tree) {
    if (update) v.how = "an update, but no mission is held: starting afresh";
    return v;
  }
  const MissionUpdate& u = *update;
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

}  // namespace

Result<AnnouncementVerdict> CheckAnnouncement(const MissionAnnouncement& a, const Ed25519PublicKey& operator_key,
                                              const std::optional<HeldMission>& held) {
  if (!SignatureHolds(a, operator_key)) {
    return Error::Mismatch("signature is not the operator's (unsigned, wrongly signed, or altered in transit)");
  }
  auto version = CheckVersion(a.version, a.root, held);
  if (!version.ok()) return version.failure();
  if (*version) return std::move(**version);
  auto tree = DecodeTreeFile(a.tree_file);
  if (!tree.ok()) return tree.failure().Wrapped("tree: ");
  if (!(tree->root() == a.root)) return Error::Mismatch("tree does not hash to the announced root");
  return Carry(a.update, std::make_shared<const MissionTree>(std::move(tree).value()), held);
}

TreeHead HeadOf(const MissionTree& tree) { return {tree.scheme(), tree.algorithm(), tree.size(), tree.root()}; }

std::vector<uint8_t> AnnouncementSignedBytesV3(uint64_t version, const TreeHead& head,
                                               const std::optional<MissionUpdate>& update) {
  std::vector<uint8_t> out(kDomainTagV3, kDomainTagV3 + sizeof kDomainTagV3);
  auto put64 = [&out](uint64_t v) {
    for (int i = 7; i >= 0; --i) out.push_back(static_cast<uint8_t>(v >> (8 * i)));
  };
  put64(version);
  out.push_back(static_cast<uint8_t>(head.scheme));
  out.push_back(static_cast<uint8_t>(head.algorithm));
  put64(head.size);
  out.push_back(static_cast<uint8_t>(head.root.size()));
  out.insert(out.end(), head.root.data(), head.root.data() + head.root.size());
  AppendUpdate(update, &out);
  return out;
}

Result<HeadAnnouncement> SignHeadAnnouncement(uint64_t version, const MissionTree& tree, const Ed25519PrivateKey& key,
                                              std::optional<MissionUpdate> update) {
  HeadAnnouncement a{version, HeadOf(tree), std::move(update), {}};
  if (auto s = SignInto(key, AnnouncementSignedBytesV3(version, a.head, a.update), &a.signature); !s.ok()) {
    return s.failure();
  }
  return a;
}

Result<AnnouncementVerdict::Kind> CheckHeadAnnouncement(const HeadAnnouncement& a, const Ed25519PublicKey& operator_key,
                                                        const std::optional<HeldMission>& held) {
  if (!HeadSignatureHolds(a, operator_key)) {
    return Error::Mismatch("signature is not the operator's (unsigned, wrongly signed, or altered in transit)");
  }
  // The operator's word, but bounded as a tree file is: what a robot will
  // allocate for the tree follows from n.
  if (a.head.size == 0 || a.head.size > kMaxTreeFileOperations) {
    return Error::InvalidArgument("the head names a tree of " + std::to_string(a.head.size) + " operations, outside 1.." +
                                  std::to_string(kMaxTreeFileOperations));
  }
  if (a.head.root.size() != DigestSize(a.head.algorithm)) {
    return Error::InvalidArgument("the head's root is " + std::to_string(a.head.root.size()) + " bytes, not a " +
                                  std::string(HashAlgorithmName(a.head.algorithm)) + " digest");
  }
  auto version = CheckVersion(a.version, a.head.root, held);
  if (!version.ok()) return version.failure();
  return *version ? AnnouncementVerdict::Kind::kAlreadyHeld : AnnouncementVerdict::Kind::kNew;
}

Result<AnnouncementVerdict> AcceptFetchedTree(const HeadAnnouncement& a, std::shared_ptr<const MissionTree> tree,
                                              const std::optional<HeldMission>& held) {
  if (!(HeadOf(*tree) == a.head)) return Error::Mismatch("the fetched tree is not the one the head names");
  return Carry(a.update, std::move(tree), held);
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

namespace {
constexpr std::string_view kHeadFileMagic = "SWPHEAD1";
}  // namespace

std::vector<uint8_t> EncodeHeldHeadPrefix(const HeadAnnouncement& a, uint64_t leaf_bytes) {
  ByteWriter w;
  w.Raw(kHeadFileMagic);
  w.U64(a.version);
  w.U8(static_cast<uint8_t>(a.head.scheme));
  w.U8(static_cast<uint8_t>(a.head.algorithm));
  w.U64(a.head.size);
  w.U8(static_cast<uint8_t>(a.head.root.size()));
  w.Bytes(std::span<const uint8_t>(a.head.root.data(), a.head.root.size()));
  w.U8(static_cast<uint8_t>(a.signature.size()));
  w.Bytes(a.signature);
  w.Blob(a.update ? EncodeUpdate(*a.update) : std::vector<uint8_t>());
  w.U64(leaf_bytes);
  return std::move(w).Finish();
}

Result<HeadAnnouncement> DecodeHeldHead(std::span<const uint8_t> b, std::span<const uint8_t>* leaves) {
  ByteReader r(b);
  const auto magic = r.Bytes(kHeadFileMagic.size());
  if (!r.ok() || !std::equal(magic.begin(), magic.end(), kHeadFileMagic.begin())) {
    return Error::Corruption("not a swarmproof held head file");
  }
  HeadAnnouncement a;
  a.version = r.U64();
  const auto scheme = TreeSchemeFromByte(r.U8());
  const auto algorithm = HashAlgorithmFromByte(r.U8());
  if (r.ok() && (!scheme || !algorithm)) return Error::Corruption("held head file names an unknown scheme or hash");
  a.head.size = r.U64();
  const size_t root_len = r.U8();
  const auto root = r.Bytes(root_len);
  const size_t sig_len = r.U8();
  const auto signature = r.Bytes(sig_len);
  const auto update = r.Blob();
  *leaves = r.Blob();
  if (!r.ok() || root_len > kMaxDigestSize || update.size() > kMaxEncodedUpdateBytes) {
    return Error::Corruption("held head file is truncated or malformed");
  }
  if (r.remaining() != 0) return Error::Corruption("held head file is padded");
  if (a.head.size == 0 || a.head.size > kMaxTreeFileOperations ||
      leaves->size() != a.head.size * DigestSize(*algorithm)) {
    return Error::Corruption("held head file's leaves are not its n digests");
  }
  a.head.scheme = *scheme;
  a.head.algorithm = *algorithm;
  a.head.root = Digest(root);
  a.signature.assign(signature.begin(), signature.end());
  if (!update.empty()) {
    auto u = DecodeUpdate(update);
    if (!u.ok()) return u.failure().Wrapped("held head file: ");
    a.update = std::move(u).value();
  }
  return a;
}

}  // namespace swarmproof
