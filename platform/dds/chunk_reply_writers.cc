#include "platform/dds/chunk_reply_writers.h"

#include <algorithm>
#include <iterator>
#include <variant>

#include "platform/dds/contract.h"

namespace swarmproof::dds {

Writer<swarmproof_wire_ChunkReply>* ChunkReplyWriters::For(uint64_t asker) {
  auto it = writers_.find(asker);
  if (it == writers_.end()) {
    if (writers_.size() >= max_askers_) {
      writers_.erase(std::min_element(writers_.begin(), writers_.end(),
                                      [](const auto& a, const auto& b) { return a.second.used < b.second.used; }));
      ++counters_.writers_evicted;
    }
    auto made = ContractWriter(*topic_, Place{.serial = asker});
    if (!made.ok()) return nullptr;
    ++counters_.writers_made;
    it = writers_.emplace(asker, Entry{std::move(made).value(), 0, false}).first;
  }
  Entry& e = it->second;
  e.used = ++uses_;
  if (!e.matched) {
    auto m = e.writer.MatchedCount();
    e.matched = m.ok() && *m > 0;
  }
  return e.matched ? &e.writer : nullptr;
}

void ChunkReplyWriters::Hold(const Opened<ChunkRequest>& request, uint64_t now_ms) {
  if (held_.size() >= kMaxHeld) {
    held_.pop_front();
    ++counters_.overflowed;
  }
  held_.push_back({request, now_ms});
  ++counters_.held;
}

std::vector<Opened<ChunkRequest>> ChunkReplyWriters::TakeReady(uint64_t now_ms) {
  std::vector<Opened<ChunkRequest>> ready;
  std::deque<HeldRequest> still;
  for (HeldRequest& h : held_) {
    if (now_ms - h.at_ms > kHoldMs) {
      ++counters_.expired;
      continue;
    }
    if (For(h.request.sender.serial) != nullptr) {
      ready.push_back(std::move(h.request));
    } else {
      still.push_back(std::move(h));
    }
  }
  held_ = std::move(still);
  return ready;
}

void AnswerChunkRequests(std::vector<Opened<ChunkRequest>> requests, const MerkleTree& tree, ChunkServer& server,
                         ChunkReplyWriters& writers, Sealer& sealer, Keyring& keyring, uint64_t now_ms,
                         const std::function<void(TreeChunk*)>& tamper) {
  std::vector<Opened<ChunkRequest>> all = writers.TakeReady(now_ms);
  all.insert(all.end(), std::make_move_iterator(requests.begin()), std::make_move_iterator(requests.end()));
  const Digest root = tree.root();
  for (const Opened<ChunkRequest>& r : all) {
    if (!(r.message.root == root)) continue;  // another tree: its holders answer
    const Credential* to = keyring.BySerial(r.sender.serial);
    if (to == nullptr) continue;
    Writer<swarmproof_wire_ChunkReply>* w = writers.For(r.sender.serial);
    if (w == nullptr) {
      writers.Hold(r, now_ms);
      continue;
    }
    auto answer = server.Answer(tree, r.sender.serial, r.message.chunk_log2, r.message.index, now_ms);
    auto* chunk = std::get_if<TreeChunk>(&answer);
    if (chunk == nullptr) continue;  // no such chunk, or over budget: the asker asks again, maybe of another
    if (tamper) tamper(chunk);
    const ChunkReply reply{sealer.credential().serial, r.sender.serial, root, std::move(*chunk)};
    (void)WriteSealed(*w, reply, sealer, *to);
  }
}

}  // namespace swarmproof::dds
