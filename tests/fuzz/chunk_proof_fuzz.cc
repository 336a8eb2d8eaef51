// libFuzzer target: chunk proofs (lib/merkle/chunk_proof.h) and the tree
// assembler (lib/merkle/tree_assembler.h) against a real tree, offered
// genuine chunks that the fuzzer edits.
//
// Each input builds a tree of 1..kMaxLeaves leaves (scheme and size from the
// input), picks a width, and makes up to kMaxOffers offers: the genuine chunk
// of some index, then edits chosen by the input: its stated size, width or
// index changed to anything; a leaf byte flipped; the leaves cut or extended;
// path entries dropped, added (tree nodes or bytes of any length), flipped or
// swapped; the same place in another tree of the same size. Invariants:
//   - nothing crashes; every refusal is one line;
//   - CheckChunk accepts a chunk iff it is the genuine chunk of its index;
//   - the assembler keeps exactly the genuine chunks it did not hold,
//     answers kAlreadyHeld only for a well-formed chunk of a held index, and
//     refuses everything else; held() counts what it kept;
//   - offered every genuine chunk after that, it finishes with the tree,
//     node for node: no refused chunk left a trace.
#include <cstdint>
#include <utility>
#include <vector>

#include <fuzzer/FuzzedDataProvider.h>

#include "fuzz_check.h"
#include "merkle/chunk_proof.h"
#include "merkle/tree_assembler.h"

namespace swarmproof::fuzz {
namespace {

constexpr uint64_t kMaxLeaves = 300;
constexpr int kMaxOffers = 16;
constexpr int kMaxEdits = 6;
constexpr size_t kH = 32;  // SHA-256: the shape is what matters here, not the hash

MerkleTree TreeOf(TreeScheme scheme, uint64_t n, uint8_t salt) {
  TreeHasher th(scheme, HashAlgorithm::kSha256);
  std::vector<uint8_t> leaves(n * kH);
  for (uint64_t i = 0; i < n; ++i) {
    const uint8_t data[3] = {salt, static_cast<uint8_t>(i), static_cast<uint8_t>(i >> 8)};
    th.LeafHash(data, leaves.data() + i * kH);
  }
  return MerkleTree::Build(scheme, HashAlgorithm::kSha256, leaves);
}

bool SameChunk(const TreeChunk& a, const TreeChunk& b) {
  return a.chunk_log2 == b.chunk_log2 && a.index == b.index && a.tree_size == b.tree_size && a.leaves == b.leaves &&
         a.path == b.path;
}

Digest SomeDigest(FuzzedDataProvider& in, const MerkleTree& tree) {
  if (in.ConsumeBool()) {
    const std::vector<uint8_t> bytes = in.ConsumeBytes<uint8_t>(in.ConsumeIntegralInRange<size_t>(0, kMaxDigestSize));
    return Digest(bytes);
  }
  const size_t level = in.ConsumeIntegralInRange<size_t>(0, tree.depth());
  const uint64_t count = ((tree.size() - 1) >> level) + 1;
  return Digest({tree.Node(level, in.ConsumeIntegralInRange<uint64_t>(0, count - 1)), kH});
}

void Edit(FuzzedDataProvider& in, const MerkleTree& tree, const MerkleTree& other, TreeChunk* c) {
  switch (in.ConsumeIntegralInRange<int>(0, 9)) {
    case 0: c->tree_size = in.ConsumeIntegral<uint64_t>(); break;
    case 1: c->chunk_log2 = in.ConsumeIntegralInRange<unsigned>(0, 64); break;
    case 2: c->index = in.ConsumeIntegral<uint64_t>(); break;
    case 3:
      if (!c->leaves.empty()) {
        c->leaves[in.ConsumeIntegralInRange<size_t>(0, c->leaves.size() - 1)] ^= in.ConsumeIntegralInRange<uint8_t>(1, 255);
      }
      break;
    case 4: c->leaves.resize(in.ConsumeIntegralInRange<size_t>(0, c->leaves.size() + 2 * kH)); break;
    case 5:
      if (!c->path.empty()) c->path.erase(c->path.begin() + in.ConsumeIntegralInRange<size_t>(0, c->path.size() - 1));
      break;
    case 6:
      c->path.insert(c->path.begin() + in.ConsumeIntegralInRange<size_t>(0, c->path.size()), SomeDigest(in, tree));
      break;
    case 7:
      if (!c->path.empty()) {
        Digest& d = c->path[in.ConsumeIntegralInRange<size_t>(0, c->path.size() - 1)];
        if (!d.empty()) d.mutable_data()[in.ConsumeIntegralInRange<size_t>(0, d.size() - 1)] ^= in.ConsumeIntegralInRange<uint8_t>(1, 255);
      }
      break;
    case 8:
      if (c->chunk_log2 <= kMaxChunkLog2 && c->tree_size == other.size() && c->index < ChunkCount(other.size(), c->chunk_log2)) {
        *c = ProveChunk(other, c->chunk_log2, c->index);
      }
      break;
    default:
      if (c->path.size() >= 2) std::swap(c->path[0], c->path[in.ConsumeIntegralInRange<size_t>(1, c->path.size() - 1)]);
      break;
  }
}

void CheckNodes(const MerkleTree& a, const MerkleTree& b) {
  FUZZ_CHECK(a.size() == b.size() && a.depth() == b.depth(), "assembled tree has another shape");
  for (size_t level = 0; level <= a.depth(); ++level) {
    const uint64_t count = ((a.size() - 1) >> level) + 1;
    for (uint64_t i = 0; i < count; ++i) {
      FUZZ_CHECK(Digest({a.Node(level, i), kH}) == Digest({b.Node(level, i), kH}), "assembled node differs");
    }
  }
}

}  // namespace
}  // namespace swarmproof::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace swarmproof;
  using namespace swarmproof::fuzz;
  FuzzedDataProvider in(data, size);
  const TreeScheme scheme = in.ConsumeBool() ? TreeScheme::kPaper : TreeScheme::kRfc9162;
  const uint64_t n = in.ConsumeIntegralInRange<uint64_t>(1, kMaxLeaves);
  const unsigned w = in.ConsumeIntegralInRange<unsigned>(0, 9);
  const MerkleTree tree = TreeOf(scheme, n, 0), other = TreeOf(scheme, n, 1);
  const ChunkTarget target{tree.root(), n, w};
  const uint64_t chunks = ChunkCount(n, w);
  TreeHasher th(scheme, HashAlgorithm::kSha256);
  TreeAssembler assembler(scheme, HashAlgorithm::kSha256, target);
  uint64_t kept = 0;
  for (int offer = in.ConsumeIntegralInRange<int>(0, kMaxOffers); offer > 0 && in.remaining_bytes() > 0; --offer) {
    TreeChunk c = ProveChunk(tree, w, in.ConsumeIntegralInRange<uint64_t>(0, chunks - 1));
    for (int e = in.ConsumeIntegralInRange<int>(0, kMaxEdits); e > 0; --e) Edit(in, tree, other, &c);
    const bool genuine = c.chunk_log2 == w && c.index < chunks && SameChunk(c, ProveChunk(tree, w, c.index));
    const auto error = CheckChunk(th, c, target);
    FUZZ_CHECK(!error == genuine, error ? error->message : "an edited chunk was accepted");
    if (error) CheckRefusal(error->message);
    const bool well_formed = !CheckChunkShape(c, target, kH);
    const bool held = c.index < chunks && assembler.Holds(c.index);
    const TreeAssembler::Verdict v = assembler.Offer(c);
    if (held && well_formed) {
      FUZZ_CHECK(v.kind == TreeAssembler::Verdict::Kind::kAlreadyHeld, "a held chunk was checked again");
    } else if (genuine) {
      FUZZ_CHECK(v.kind == TreeAssembler::Verdict::Kind::kKept, "a genuine chunk was not kept");
      ++kept;
    } else {
      FUZZ_CHECK(v.kind == TreeAssembler::Verdict::Kind::kRefused && v.error, "a bad chunk was not refused");
      CheckRefusal(v.error->message);
    }
    FUZZ_CHECK(assembler.held() == kept, "held() is not what was kept");
  }
  for (uint64_t k = 0; k < chunks; ++k) (void)assembler.Offer(ProveChunk(tree, w, k));
  FUZZ_CHECK(assembler.complete(), "every genuine chunk offered, yet not complete");
  auto assembled = assembler.Finish();
  FUZZ_CHECK(assembled.ok(), assembled.ok() ? "" : assembled.error());
  CheckNodes(*assembled, tree);
  return 0;
}
