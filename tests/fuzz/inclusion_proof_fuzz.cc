// libFuzzer target: inclusion proof verification (lib/merkle/inclusion_proof.h
// and MissionTree::Verify) against a real tree, with the index, size, path,
// leaf and evidence of a genuine proof edited by the fuzzer.
//
// Each input builds a tree of 1..kMaxLeaves operations (scheme, hash, size
// and which operations have a location chosen by the input), takes the genuine proof of one of them,
// then applies a sequence of edits chosen by the input: another index or
// size (anything up to 2^64 - 1), a sibling dropped, added, flipped,
// replaced by another node of the tree or by bytes of any length, another
// leaf or an interior node as the leaf, evidence altered. Invariants:
//   - nothing crashes; every refusal is one line;
//   - InclusionPathLength agrees with RFC 9162's recursive PATH(m, D[n]);
//   - the genuine proof of every index checked verifies;
//   - a proof that verifies with the tree's own size (what a robot checks)
//     is the genuine proof of the genuine leaf at the claimed index: same
//     leaf, same path, and the evidence matches that operation;
//   - under rfc9162, a proof whose evidence verifies against the root with
//     any claimed size names a real leaf of the tree (domain separation: no
//     interior node passes as an operation; the paper scheme has no such
//     property, see README).
#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include <fuzzer/FuzzedDataProvider.h>

#include "fuzz_check.h"
#include "merkle/inclusion_proof.h"
#include "mission/mission_tree.h"
#include "mission/operation.h"

namespace swarmproof::fuzz {
namespace {

constexpr uint64_t kMaxLeaves = 70;  // depth 7, and every odd-count shape on the way
constexpr int kMaxEdits = 8;

// RFC 9162 section 2.1.3.1: PATH(m, D[n]) has one element per level of the
// recursion that splits n at k, the largest power of two below n.
size_t ReferencePathLength(uint64_t index, uint64_t size) {
  size_t length = 0;
  while (size > 1) {
    const uint64_t k = std::bit_floor(size - 1);
    if (index < k) {
      size = k;
    } else {
      index -= k;
      size -= k;
    }
    ++length;
  }
  return length;
}

Digest DigestFromBytes(FuzzedDataProvider& in, size_t max) {
  const std::vector<uint8_t> bytes = in.ConsumeBytes<uint8_t>(in.ConsumeIntegralInRange<size_t>(0, max));
  return Digest(bytes);
}

// Any node of the tree, leaves included.
Digest SomeNode(FuzzedDataProvider& in, const MerkleTree& tree) {
  const size_t level = in.ConsumeIntegralInRange<size_t>(0, tree.depth());
  uint64_t count = tree.size();
  for (size_t l = 0; l < level; ++l) count = count / 2 + (count & 1);
  return Digest({tree.Node(level, in.ConsumeIntegralInRange<uint64_t>(0, count - 1)), tree.digest_size()});
}

// Operation i ("s<i>"/"a", with location "l<i>" or not) hashed under
// `algorithm`, hashed once per process: the shape of the tree matters to
// the verifier, not which strings its leaves came from.
const OperationHashes& CachedOperation(HashAlgorithm algorithm, uint64_t i, bool with_location) {
  static std::map<std::tuple<HashAlgorithm, uint64_t, bool>, OperationHashes> cache;
  auto [it, added] = cache.try_emplace({algorithm, i, with_location});
  if (added) {
    Hasher hasher(algorithm);
    Operation op{"s" + std::to_string(i), "a", std::nullopt};
    if (with_location) op.location = "l" + std::to_string(i);
    it->second = HashOperation(hasher, op);
  }
  return it->second;
}

bool IsLeafOf(const MerkleTree& tree, const Digest& leaf) {
  for (uint64_t i = 0; i < tree.size(); ++i) {
    if (tree.leaf(i) == leaf) return true;
  }
  return false;
}

void EditProof(FuzzedDataProvider& in, const MerkleTree& tree, const std::vector<OperationHashes>& ops,
               OperationProof* claim, Digest* leaf) {
  std::vector<Digest>& path = claim->inclusion.path;
  for (int edit = 0; edit < kMaxEdits && in.remaining_bytes() > 0; ++edit) {
    switch (in.ConsumeIntegralInRange<int>(0, 12)) {
      case 0: claim->inclusion.index = in.ConsumeIntegral<uint64_t>(); break;
      case 1: claim->inclusion.size = in.ConsumeIntegral<uint64_t>(); break;
      case 2: claim->inclusion.index += in.ConsumeIntegralInRange<int64_t>(-3, 3); break;
      case 3: claim->inclusion.size += in.ConsumeIntegralInRange<int64_t>(-3, 3); break;
      case 4:
        if (!path.empty()) path.erase(path.begin() + in.ConsumeIntegralInRange<size_t>(0, path.size() - 1));
        break;
      case 5:
        path.insert(path.begin() + in.ConsumeIntegralInRange<size_t>(0, path.size()), SomeNode(in, tree));
        break;
      case 6:
        if (!path.empty()) {
          Digest& d = path[in.ConsumeIntegralInRange<size_t>(0, path.size() - 1)];
          if (!d.empty()) d.mutable_data()[in.ConsumeIntegralInRange<size_t>(0, d.size() - 1)] ^= uint8_t{1} << in.ConsumeIntegralInRange(0, 7);
        }
        break;
      case 7:
        if (!path.empty()) path[in.ConsumeIntegralInRange<size_t>(0, path.size() - 1)] = DigestFromBytes(in, kMaxDigestSize);
        break;
      case 8: *leaf = SomeNode(in, tree); break;
      case 9: *leaf = DigestFromBytes(in, kMaxDigestSize); break;
      case 10: claim->evidence = ops[in.ConsumeIntegralInRange<size_t>(0, ops.size() - 1)]; break;
      case 11: {
        OperationHashes& e = claim->evidence;
        Digest& d = in.ConsumeBool() ? e.h_s : e.h_a;
        if (!d.empty()) d.mutable_data()[in.ConsumeIntegralInRange<size_t>(0, d.size() - 1)] ^= 0x80;
        break;
      }
      case 12:
        if (claim->evidence.h_l) {
          claim->evidence.h_l.reset();
        } else {
          claim->evidence.h_l = DigestFromBytes(in, kMaxDigestSize);
        }
        break;
    }
  }
}

void Run(FuzzedDataProvider& in) {
  const TreeScheme scheme = in.ConsumeBool() ? TreeScheme::kRfc9162 : TreeScheme::kPaper;
  const HashAlgorithm algorithm =
      std::array{HashAlgorithm::kSha256, HashAlgorithm::kSha3_256, HashAlgorithm::kSha512}[in.ConsumeIntegralInRange(0, 2)];
  const uint64_t n = in.ConsumeIntegralInRange<uint64_t>(1, kMaxLeaves);
  const uint8_t with_location = in.ConsumeIntegral<uint8_t>();
  std::vector<OperationHashes> ops;
  for (uint64_t i = 0; i < n; ++i) ops.push_back(CachedOperation(algorithm, i, (with_location >> (i % 8)) & 1));
  const MissionTree tree = MissionTree::FromOperations(scheme, algorithm, ops);
  TreeHasher th(scheme, algorithm);
  const Digest root = tree.root();

  // Path lengths against the RFC's definition, at any index and size.
  const uint64_t any_size = in.ConsumeIntegral<uint64_t>();
  const uint64_t any_index = in.ConsumeIntegral<uint64_t>();
  if (any_index < any_size) {
    FUZZ_CHECK(InclusionPathLength(any_index, any_size) == ReferencePathLength(any_index, any_size),
               "path length of index " + std::to_string(any_index) + " in a tree of " + std::to_string(any_size));
  }

  const uint64_t index = in.ConsumeIntegralInRange<uint64_t>(0, n - 1);
  const OperationProof genuine = tree.Prove(index, ops[index]);
  FUZZ_CHECK(genuine.inclusion.path.size() == ReferencePathLength(index, n), "genuine path length");
  FUZZ_CHECK(tree.Verify(th, genuine).ok(), "the genuine proof of operation " + std::to_string(index) + " fails");

  OperationProof claim = genuine;
  Digest leaf = tree.tree().leaf(index);
  EditProof(in, tree.tree(), ops, &claim, &leaf);
  const InclusionProof& c = claim.inclusion;

  // The inclusion level: a bare leaf hash and path.
  Result<Digest> computed = RootFromInclusionProof(th, leaf, c);
  if (!computed.ok()) {
    CheckRefusal(computed.error());
  } else {
    FUZZ_CHECK(computed->size() == th.digest_size(), "computed root of the wrong size");
  }
  const Status bare = VerifyInclusion(th, leaf, c, root);
  if (!bare.ok()) CheckRefusal(bare.error());
  if (bare.ok() && c.size == n) {
    FUZZ_CHECK(c.index < n && leaf == tree.tree().leaf(c.index) && c.path == tree.Prove(c.index, {}).inclusion.path,
               "a proof verified with the tree's size but is not the genuine proof of index " +
                   std::to_string(c.index));
  }

  // The operation level: evidence hashed into the leaf, as robots check.
  const Status bound = tree.Verify(th, claim);
  if (!bound.ok()) {
    CheckRefusal(bound.error());
  } else {
    FUZZ_CHECK(c.size == n && c.index < n && tree.Matches(th, c.index, claim.evidence) &&
                   c.path == tree.Prove(c.index, {}).inclusion.path,
               "MissionTree::Verify accepted evidence that is not operation " + std::to_string(c.index));
  }
  const Status unbound = VerifyOperationProof(th, claim, root);
  if (!unbound.ok()) {
    CheckRefusal(unbound.error());
  } else if (scheme == TreeScheme::kRfc9162) {
    FUZZ_CHECK(IsLeafOf(tree.tree(), OperationLeafHash(th, claim.evidence)),
               "under rfc9162 a proof verified for evidence that is no operation of the tree");
  }
}

}  // namespace
}  // namespace swarmproof::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  FuzzedDataProvider in(data, size);
  swarmproof::fuzz::Run(in);
  return 0;
}
