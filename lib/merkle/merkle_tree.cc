#include "merkle/merkle_tree.h"

#include <algorithm>
#include <atomic>
#include <cstring>
#include <exception>
#include <thread>
#include <utility>

namespace swarmproof {
namespace {

// Below this many leaves a tree is built on one thread: starting a thread
// costs tens of microseconds, about as much as hashing a few hundred nodes.
constexpr uint64_t kParallelLeaves = 8192;
// No build uses more threads than this.
constexpr unsigned kMaxThreads = 16;
// A parallel build cuts the leaves into between kChunks and 2 x kChunks
// chunks: enough that the threads finish within about one chunk of each
// other, few enough that the calling thread's share of the top levels (one
// node per chunk) stays around ten microseconds.
constexpr uint64_t kChunks = 64;

}  // namespace

MerkleTree::MerkleTree(TreeScheme scheme, HashAlgorithm algorithm, uint64_t n)
    : scheme_(scheme), algorithm_(algorithm), digest_size_(DigestSize(algorithm)) {
  level_size_.push_back(n);
  level_stored_.push_back(n);
  level_offset_.push_back(0);
  uint64_t next_offset = n;
  for (uint64_t count = n; count > 1;) {
    const uint64_t pairs = count / 2;
    count -= pairs;  // the pairs' parents, plus an unpaired last node, promoted
    level_size_.push_back(count);
    level_stored_.push_back(pairs);
    level_offset_.push_back(next_offset);
    next_offset += pairs;
  }
  // Exactly 2n - 1 digests, left uninitialised: Build writes every one.
  nodes_.resize(next_offset * digest_size_);
}

MerkleTree MerkleTree::Build(TreeScheme scheme, HashAlgorithm algorithm, std::span<const uint8_t> leaf_hashes,
                             unsigned threads) {
  const size_t h = DigestSize(algorithm);
  // Copying chunk by chunk lets each thread first-touch the pages it hashes.
  const LeafFiller copy = [leaf_hashes, h](TreeHasher&, uint64_t begin, uint64_t end, uint8_t* out) {
    std::memcpy(out, leaf_hashes.data() + begin * h, (end - begin) * h);
  };
  return Build(scheme, algorithm, leaf_hashes.size() / h, copy, threads);
}

MerkleTree MerkleTree::Build(TreeScheme scheme, HashAlgorithm algorithm, uint64_t n, const LeafFiller& fill,
                             unsigned threads) {
  MerkleTree t(scheme, algorithm, n);
  const size_t h = t.digest_size_;
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  const unsigned workers = n >= kParallelLeaves ? std::min(threads, kMaxThreads) : 1;

  // The leaves are cut into chunks of 2^split. At every level below `split`
  // the nodes over one chunk's leaves then form a range that starts at an
  // even index, so no pair straddles two chunks: a chunk's leaves and the
  // levels above them up to `split` (its subtree) can be hashed by any thread
  // with no synchronisation but the claim of the chunk and the final join.
  // The promoted last node of a level, and everything below it, belong to the
  // last chunk, so whoever hashes that chunk also reads them. The threads
  // claim chunks in turn, so a helper that starts late or is preempted on a
  // busy machine just takes fewer. (RFC 9162's own split, at the largest
  // power of two below n, is a cut of this kind, but would tie each thread to
  // one fixed and, unless n is near a power of two, lopsided share.) One
  // thread takes the whole tree as one chunk.
  size_t split = t.depth();
  if (workers > 1) {
    split = 0;
    while ((n >> (split + 1)) >= kChunks) ++split;
  }
  const uint64_t chunks = ((n - 1) >> split) + 1;
  auto hash_chunk = [&t, &fill, n, h, split](TreeHasher& hasher, uint64_t c) {
    const uint64_t begin = c << split, end = std::min(n, (c + 1) << split);
    fill(hasher, begin, end, t.nodes_.data() + begin * h);
    t.HashSubtree(hasher, split, begin, end);
  };
  std::atomic<uint64_t> next_chunk{0};
  auto work = [&hash_chunk, &next_chunk, chunks](TreeHasher& hasher) {
    for (uint64_t c; (c = next_chunk.fetch_add(1, std::memory_order_relaxed)) < chunks;) hash_chunk(hasher, c);
  };

  TreeHasher th(scheme, algorithm);
  std::vector<std::exception_ptr> errors(workers);
  {
    // Declared after t, so on any exit the helpers are joined before t dies.
    std::vector<std::jthread> helpers;
    helpers.reserve(workers - 1);
    for (unsigned w = 1; w < workers; ++w) {
      helpers.emplace_back([&work, &errors, scheme, algorithm, w] {
        try {
          TreeHasher helper_hasher(scheme, algorithm);
          work(helper_hasher);
        } catch (...) {
          errors[w] = std::current_exception();
        }
      });
    }
    work(th);
  }  // joins the helpers
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  // The top levels, one node per chunk, on the calling thread.
  for (size_t level = split; level < t.depth(); ++level) t.HashPairs(th, level, 0, t.Pairs(level));
  return t;
}

void MerkleTree::HashPairs(TreeHasher& hasher, size_t level, uint64_t begin, uint64_t end) {
  const size_t h = digest_size_;
  const uint8_t* in = nodes_.data() + level_offset_[level] * h;
  uint8_t* out = nodes_.data() + level_offset_[level + 1] * h;
  const uint64_t stored = level_stored_[level];
  for (uint64_t k = begin; k < end; ++k) {
    // Children are adjacent and stored, except that the right child of a
    // level's last pair may be a promoted node, which Node() resolves.
    const uint64_t right = 2 * k + 1;
    hasher.NodeHash(in + 2 * k * h, right < stored ? in + right * h : Node(level, right), out + k * h);
  }
}

void MerkleTree::HashSubtree(TreeHasher& hasher, size_t levels, uint64_t begin, uint64_t end) {
  const bool last = end == size();
  for (size_t level = 0; level < levels; ++level) {
    const uint64_t stop = last ? Pairs(level) : end >> (level + 1);
    HashPairs(hasher, level, begin >> (level + 1), stop);
  }
}

const uint8_t* MerkleTree::Node(size_t level, uint64_t index) const {
  // A node past the stored ones is the promoted last node of the level below.
  while (index >= level_stored_[level]) {
    --level;
    index *= 2;
  }
  return nodes_.data() + (level_offset_[level] + index) * digest_size_;
}

void MerkleTree::InclusionPath(uint64_t index, std::vector<Digest>* path) const {
  // On a large tree the siblings on the lower levels are cache misses (the
  // leaf level alone is 32 MiB at 2^20 leaves). Their addresses depend only on
  // the level tables, so resolve them all first and prefetch them: the misses
  // then overlap instead of queuing level by level. A digest at a multiple of
  // its size in the 64-byte-aligned storage sits in one cache line.
  const uint8_t* siblings[64];  // depth() <= 64
  size_t count = 0;
  for (size_t level = 0; level < depth(); ++level, index >>= 1) {
    const uint64_t sibling = index ^ 1;
    if (sibling < level_size_[level]) {
      siblings[count] = Node(level, sibling);
      __builtin_prefetch(siblings[count]);
      ++count;
    }
  }
  // Copied top-down: the upper levels are cache hits and copy while the lower
  // levels' lines are still arriving, and the copy that waits longest comes
  // last instead of stalling every copy behind it (measured at 2^20 leaves:
  // about 160 ns top-down against 255 ns bottom-up). Every element is
  // overwritten, so resize() constructs only elements the vector lacks.
  path->resize(count);
  for (size_t i = count; i-- > 0;) (*path)[i] = Digest(std::span<const uint8_t>(siblings[i], digest_size_));
}

}  // namespace swarmproof
