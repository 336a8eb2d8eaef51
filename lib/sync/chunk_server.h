// ChunkServer: a holder's side of tree distribution (sync/tree_fetch.h is
// the asker's): which requests for chunks of its tree it answers, so that no
// asker, and no crowd of askers, can make it send more than its budget.
//
// A request names the width and the chunk (merkle/chunk_proof.h) and comes
// from an asker the shell has authenticated (a credential serial). It is
// answered only if the chunk exists in the held tree, the width is at most
// kMaxChunkLog2, and both budgets have room for the chunk's bytes: a token
// bucket per asker (chunks_per_second_per_asker chunks, whatever their size,
// so a robot fetching a 10^6-operation tree in 1024-leaf chunks is served
// at full rate) and one over all askers in bytes (bytes_per_second_total,
// the most this robot sends of its tree per second). Each bucket holds at
// most one second's worth. The asker table is bounded (max_askers; the
// asker heard longest ago goes first), so a flood of made-up askers costs a
// table entry each, within the bound, and still shares the total budget.
//
// Thread-safety: none; one owner. Time is an input (ms, monotonic).
#ifndef SWARMPROOF_SYNC_CHUNK_SERVER_H_
#define SWARMPROOF_SYNC_CHUNK_SERVER_H_

#include <cstdint>
#include <map>
#include <string_view>
#include <variant>

#include "merkle/chunk_proof.h"
#include "merkle/merkle_tree.h"

namespace swarmproof {

struct ChunkServeConfig {
  double chunks_per_second_per_asker = 20;
  double bytes_per_second_total = 4.0 * 1024 * 1024;
  size_t max_askers = 256;
};

class ChunkServer {
 public:
  explicit ChunkServer(ChunkServeConfig config = {}) : config_(config) {}

  enum class Refusal : uint8_t {
    kNoSuchChunk,  // a width above kMaxChunkLog2, or an index past the tree
    kOverBudget,   // the asker's or the total budget has no room now
  };
  static std::string_view RefusalName(Refusal r);

  // The chunk to send `asker`, or why none is sent. A refused request
  // spends nothing.
  std::variant<TreeChunk, Refusal> Answer(const MerkleTree& tree, uint64_t asker, unsigned chunk_log2, uint64_t index,
                                          uint64_t now_ms);

  struct Counters {
    uint64_t answered = 0;
    uint64_t bytes = 0;  // leaves and path sent
    uint64_t no_such_chunk = 0;
    uint64_t over_budget = 0;
  };
  const Counters& counters() const { return counters_; }
  size_t askers() const { return askers_.size(); }

 private:
  struct Bucket {
    double tokens = 0;
    uint64_t at_ms = 0;
  };
  // Refills `b` to now at `rate` a second, at most one second's worth.
  static void Refill(Bucket* b, double rate, uint64_t now_ms);

  ChunkServeConfig config_;
  Bucket total_;
  bool total_started_ = false;
  std::map<uint64_t, Bucket> askers_;
  Counters counters_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_CHUNK_SERVER_H_
