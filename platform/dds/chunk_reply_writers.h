// ChunkReplyWriters: a holder's writers of chunk replies, one per asker
// (partition kAsker, AskerPartition of the asker's serial), so that a chunk
// travels to the robot that asked for it and to no other: with one shared
// partition every robot would receive every robot's chunks, R^2 x the tree
// on the wire (docs/scale.md, "Tree distribution").
//
// A writer is made on an asker's first request; a reply written before it
// has matched the asker's reader would be lost (the topic is volatile), so
// until then the request waits here (Hold) and comes back once the writer
// has matched (TakeReady), or is dropped after kHoldMs (the asker asks again,
// sync/tree_fetch.h). At most max_askers writers are kept, the one used
// longest ago dropped first; at most kMaxHeld requests wait, the oldest
// dropped first, so a flood of askers costs a bounded table.
//
// Thread-safety: none; one owner.
#ifndef SWARMPROOF_PLATFORM_DDS_CHUNK_REPLY_WRITERS_H_
#define SWARMPROOF_PLATFORM_DDS_CHUNK_REPLY_WRITERS_H_

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <vector>

#include "platform/dds/entities.h"
#include "platform/dds/sealed_codec.h"
#include "platform/dds/topics.h"
#include "sync/chunk_server.h"

namespace swarmproof::dds {

class ChunkReplyWriters {
 public:
  // REQUIRES: topic outlives this; max_askers >= 1
  explicit ChunkReplyWriters(const Topic<swarmproof_wire_ChunkReply>& topic, size_t max_askers = 256)
      : topic_(&topic), max_askers_(max_askers) {}

  // The writer to `asker`, made if need be; null while it has not matched
  // the asker's reader (or could not be made).
  Writer<swarmproof_wire_ChunkReply>* For(uint64_t asker);

  void Hold(const Opened<ChunkRequest>& request, uint64_t now_ms);
  // The held requests whose writer has matched now, oldest first; those
  // held longer than kHoldMs are dropped.
  std::vector<Opened<ChunkRequest>> TakeReady(uint64_t now_ms);

  struct Counters {
    uint64_t writers_made = 0;
    uint64_t writers_evicted = 0;  // the table was full: the one used longest ago went
    uint64_t held = 0;             // requests that waited for a writer to match
    uint64_t expired = 0;          // dropped after kHoldMs without a match
    uint64_t overflowed = 0;       // dropped because kMaxHeld were waiting
  };
  const Counters& counters() const { return counters_; }

  // About as long as an asker waits for an answer (TreeFetchConfig: 3 s,
  // 5 s for a source's first): a writer that matches later is no use to it.
  static constexpr uint64_t kHoldMs = 3000;
  // Above the swarm's size, as max_askers, so that a whole swarm asking at
  // once fits. (At 100 robots no request was held: a new writer matches an
  // asker's reader it already knows at once, on this side; it is the asker
  // that discovers the writer later; docs/scale.md.)
  static constexpr size_t kMaxHeld = 512;

 private:
  struct Entry {
    Writer<swarmproof_wire_ChunkReply> writer;
    uint64_t used = 0;
    bool matched = false;
  };
  struct HeldRequest {
    Opened<ChunkRequest> request;
    uint64_t at_ms = 0;
  };
  const Topic<swarmproof_wire_ChunkReply>* topic_;
  size_t max_askers_;
  std::map<uint64_t, Entry> writers_;  // by asker serial
  uint64_t uses_ = 0;
  std::deque<HeldRequest> held_;
  Counters counters_;
};

// A holder's answers: the held requests that became ready and `requests`,
// those for `tree` from an admitted asker answered within `server`'s
// budgets, each reply sealed to its asker and written to its partition
// (held while that writer has not matched). `tamper`, for tests only, may
// change a chunk before it is sealed.
void AnswerChunkRequests(std::vector<Opened<ChunkRequest>> requests, const MerkleTree& tree, ChunkServer& server,
                         ChunkReplyWriters& writers, Sealer& sealer, Keyring& keyring, uint64_t now_ms,
                         const std::function<void(TreeChunk*)>& tamper = nullptr);

}  // namespace swarmproof::dds

#endif  // SWARMPROOF_PLATFORM_DDS_CHUNK_REPLY_WRITERS_H_
