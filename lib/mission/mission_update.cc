#include "mission/mission_update.h"

#include <algorithm>
#include <string>

namespace swarmproof {
namespace {

void PutU64(std::vector<uint8_t>* out, uint64_t v) {
  for (int i = 7; i >= 0; --i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

std::string Short(const Digest& d) { return d.hex().substr(0, 12); }

}  // namespace

std::string_view UpdateKindName(UpdateKind k) {
  switch (k) {
    case UpdateKind::kAppend: return "append";
    case UpdateKind::kEdit: return "edit";
  }
  return "unknown";
}

std::string_view TreeDiffKindName(TreeDiff::Kind k) {
  switch (k) {
    case TreeDiff::Kind::kIdentical: return "identical";
    case TreeDiff::Kind::kAppend: return "append";
    case TreeDiff::Kind::kEdit: return "edit";
  }
  return "unknown";
}

TreeDiff DiffTrees(const MissionTree& old_tree, const MissionTree& new_tree) {
  TreeDiff d;
  d.old_size = old_tree.size();
  d.new_size = new_tree.size();
  // Leaves of another scheme or hash are other bytes even for the same
  // operations: nothing carries over between encodings.
  d.same_encoding = old_tree.scheme() == new_tree.scheme() && old_tree.algorithm() == new_tree.algorithm();
  if (d.same_encoding) {
    const uint64_t shorter = std::min(d.old_size, d.new_size);
    while (d.common_prefix < shorter && old_tree.tree().leaf(d.common_prefix) == new_tree.tree().leaf(d.common_prefix)) ++d.common_prefix;
  }
  if (d.same_encoding && d.common_prefix == d.old_size && d.old_size == d.new_size) {
    d.kind = TreeDiff::Kind::kIdentical;
  } else if (d.same_encoding && d.common_prefix == d.old_size) {
    d.kind = TreeDiff::Kind::kAppend;
  } else {
    d.kind = TreeDiff::Kind::kEdit;
  }
  return d;
}

Result<MissionUpdate> MakeUpdate(const MissionTree& old_tree, const MissionTree& new_tree, uint64_t from_version,
                                 std::optional<uint64_t> carry) {
  const TreeDiff d = DiffTrees(old_tree, new_tree);
  if (!d.same_encoding) {
    return Error::InvalidArgument("the trees use different schemes or hashes: push the new one as a new mission");
  }
  if (d.kind == TreeDiff::Kind::kIdentical) return Error::InvalidArgument("the trees are identical: there is nothing to update");
  MissionUpdate u;
  u.from_version = from_version;
  u.old_size = old_tree.size();
  u.old_root = old_tree.root();
  if (d.kind == TreeDiff::Kind::kAppend) {
    if (carry && *carry != d.old_size) {
      return Error::InvalidArgument("an append carries over every old operation (" + std::to_string(d.old_size) + "), not " +
                                    std::to_string(*carry));
    }
    u.kind = UpdateKind::kAppend;
    u.carried = d.old_size;
    u.consistency = ProveConsistency(new_tree.tree(), d.old_size).path;
    return u;
  }
  u.kind = UpdateKind::kEdit;
  u.carried = carry.value_or(d.common_prefix);
  if (u.carried > d.common_prefix) {
    return Error::InvalidArgument("cannot carry " + std::to_string(u.carried) + " operations over: the trees share only the first " +
                                  std::to_string(d.common_prefix));
  }
  return u;
}

Status CheckUpdate(const MissionUpdate& u, uint64_t held_version, const MissionTree& held_tree,
                   const MissionTree& new_tree) {
  if (u.from_version != held_version) {
    return Error::Mismatch("the update is from version " + std::to_string(u.from_version) + ", this robot holds version " +
                           std::to_string(held_version));
  }
  if (!(u.old_root == held_tree.root()) || u.old_size != held_tree.size()) {
    return Error::Mismatch("the update starts from root " + Short(u.old_root) + "... (" + std::to_string(u.old_size) +
                           " operations), this robot holds " + Short(held_tree.root()) + "... (" +
                           std::to_string(held_tree.size()) + ") at that version");
  }
  if (held_tree.scheme() != new_tree.scheme() || held_tree.algorithm() != new_tree.algorithm()) {
    return Error::Mismatch("the new tree uses another scheme or hash than the held one");
  }
  switch (u.kind) {
    case UpdateKind::kAppend: {
      if (new_tree.size() <= u.old_size) {
        return Error::Mismatch("an append to " + std::to_string(u.old_size) + " operations announces a tree of " +
                               std::to_string(new_tree.size()) + ", not a longer one");
      }
      if (u.carried != u.old_size) return Error::InvalidArgument("an append must carry over every old operation");
      TreeHasher th(new_tree.scheme(), new_tree.algorithm());
      return VerifyConsistency(th, ConsistencyProof{u.old_size, new_tree.size(), u.consistency}, held_tree.root(),
                               new_tree.root());
    }
    case UpdateKind::kEdit: {
      if (!u.consistency.empty()) return Error::InvalidArgument("an edit carries no consistency proof");
      if (u.carried > u.old_size || u.carried > new_tree.size()) {
        return Error::InvalidArgument("an edit carries " + std::to_string(u.carried) + " operations over, more than the trees have");
      }
      for (uint64_t k = 0; k < u.carried; ++k) {
        if (!(held_tree.tree().leaf(k) == new_tree.tree().leaf(k))) {
          return Error::Mismatch("the edit carries " + std::to_string(u.carried) + " operations over, but operation " +
                                 std::to_string(k) + " of the new tree is not the held one");
        }
      }
      return OkStatus();
    }
  }
  return Error::InvalidArgument("unknown update kind");
}

std::vector<uint8_t> EncodeUpdate(const MissionUpdate& u) {
  std::vector<uint8_t> out;
  out.push_back(static_cast<uint8_t>(u.kind));
  PutU64(&out, u.from_version);
  PutU64(&out, u.old_size);
  out.push_back(static_cast<uint8_t>(u.old_root.size()));
  out.insert(out.end(), u.old_root.data(), u.old_root.data() + u.old_root.size());
  PutU64(&out, u.carried);
  out.push_back(static_cast<uint8_t>(u.consistency.size()));
  for (const Digest& d : u.consistency) out.insert(out.end(), d.data(), d.data() + d.size());
  return out;
}

Result<MissionUpdate> DecodeUpdate(std::span<const uint8_t> b) {
  size_t pos = 0;
  auto need = [&](size_t n) { return b.size() - pos >= n; };
  auto get64 = [&] {
    uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v = (v << 8) | b[pos++];
    return v;
  };
  if (!need(1 + 8 + 8 + 1)) return Error::Corruption("mission update is truncated");
  MissionUpdate u;
  const uint8_t kind = b[pos++];
  if (kind != 1 && kind != 2) return Error::Corruption("mission update has unknown kind " + std::to_string(kind));
  u.kind = static_cast<UpdateKind>(kind);
  u.from_version = get64();
  u.old_size = get64();
  const size_t h = b[pos++];
  if (h == 0 || h > kMaxDigestSize || !need(h + 8 + 1)) return Error::Corruption("mission update is truncated or malformed");
  u.old_root = Digest(b.subspan(pos, h));
  pos += h;
  u.carried = get64();
  const size_t count = b[pos++];
  if (count > 64 || b.size() - pos != count * h) return Error::Corruption("mission update's proof is truncated or padded");
  for (size_t i = 0; i < count; ++i, pos += h) u.consistency.push_back(Digest(b.subspan(pos, h)));
  return u;
}

}  // namespace swarmproof
