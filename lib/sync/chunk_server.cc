#include "sync/chunk_server.h"

#include <algorithm>

namespace swarmproof {

std::string_view ChunkServer::RefusalName(Refusal r) {
  switch (r) {
    case Refusal::kNoSuchChunk: return "no such chunk";
    case Refusal::kOverBudget: return "over budget";
  }
  return "unknown";
}

void ChunkServer::Refill(Bucket* b, double rate, uint64_t now_ms) {
  if (now_ms > b->at_ms) b->tokens = std::min(rate, b->tokens + rate * static_cast<double>(now_ms - b->at_ms) / 1000.0);
  b->at_ms = std::max(b->at_ms, now_ms);
}

std::variant<TreeChunk, ChunkServer::Refusal> ChunkServer::Answer(const MerkleTree& tree, uint64_t asker,
                                                                  unsigned chunk_log2, uint64_t index, uint64_t now_ms) {
  if (chunk_log2 > kMaxChunkLog2 || index >= ChunkCount(tree.size(), chunk_log2)) {
    ++counters_.no_such_chunk;
    return Refusal::kNoSuchChunk;
  }
  const uint64_t bytes = (ChunkLeafCount(tree.size(), chunk_log2, index) + ChunkPathLength(tree.size(), chunk_log2, index)) *
                         tree.digest_size();
  if (!total_started_) {
    total_ = {config_.bytes_per_second_total, now_ms};
    total_started_ = true;
  }
  Refill(&total_, config_.bytes_per_second_total, now_ms);
  auto it = askers_.find(asker);
  if (it == askers_.end()) {
    if (askers_.size() >= config_.max_askers) {
      // The asker heard from longest ago makes room.
      askers_.erase(std::min_element(askers_.begin(), askers_.end(),
                                     [](const auto& a, const auto& b) { return a.second.at_ms < b.second.at_ms; }));
    }
    it = askers_.emplace(asker, Bucket{config_.chunks_per_second_per_asker, now_ms}).first;
  }
  Bucket& mine = it->second;
  Refill(&mine, config_.chunks_per_second_per_asker, now_ms);
  if (mine.tokens < 1.0 || total_.tokens < static_cast<double>(bytes)) {
    ++counters_.over_budget;
    return Refusal::kOverBudget;
  }
  mine.tokens -= 1.0;
  total_.tokens -= static_cast<double>(bytes);
  ++counters_.answered;
  counters_.bytes += bytes;
  return ProveChunk(tree, chunk_log2, index);
}

}  // namespace swarmproof
