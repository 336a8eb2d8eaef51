// The messages robots exchange, as the core sees them. The daemon maps them
// to and from DDS samples (idl/swarmproof.idl); the in-process runner passes
// them directly. Everything in them is a claim by the sender: the core checks
// all of it before acting.
//
// Every message carries the sender's position so that the receiver can drop
// what comes from beyond C_range, whatever the transport delivered.
#ifndef SWARMPROOF_SYNC_MESSAGES_H_
#define SWARMPROOF_SYNC_MESSAGES_H_

#include <cstdint>
#include <variant>
#include <vector>

#include "crypto/digest.h"
#include "mission/mission_tree.h"

namespace swarmproof {

using RobotId = uint32_t;

// Bounds on what a peer may send, shared by the core and the wire types.
// A tree holds at most kMaxTreeFileOperations = 2^24 operations, so no path
// is longer than 24 hashes.
inline constexpr size_t kMaxPathLength = 24;
inline constexpr uint32_t kMaxProofsPerQuery = 32;

struct Position {
  double x = 0;
  double y = 0;
  friend bool operator==(const Position&, const Position&) = default;
};

// "I am here, on this mission, and have completed operations [0, index)."
struct Beacon {
  RobotId from = 0;
  Digest root;
  uint64_t index = 0;
  Position position;
};

// "Send me proofs of operations [start, start + count)." Addressed to one
// prover; others in range ignore it. A verifier that holds the whole tree
// needs only the evidence (h_s, h_a [, h_l]) of each operation: it compares
// the leaf hash with its own copy. One that holds only a root (or the
// authors' `paper` scheme, as the paper has it) sets `want_paths` and gets
// every inclusion path as well.
struct ProofQuery {
  RobotId from = 0;
  RobotId to = 0;
  Digest root;
  uint32_t query_id = 0;
  uint64_t start = 0;
  uint32_t count = 0;
  Position position;
  bool want_paths = false;
};

// What a reply says. The numeric values travel on the wire: never reuse one.
enum class ReplyKind : uint8_t {
  kProof = 0,     // `proof` is one operation's proof (its path empty unless asked for)
  kBusy = 1,      // the query is beyond the prover's budget: ask again after retry_after_ms
  kAnswered = 2,  // these operations were proved moments ago where the asker could hear
                  // them: ask again after retry_after_ms if still needed
  kNothing = 3,   // the prover holds none of the operations asked for
};
inline constexpr uint8_t kMaxReplyKind = 3;

// One proof, answering query `query_id`, or a notice (any other kind) that
// no proof is coming for it. A notice carries no evidence and no path; its
// proof.inclusion holds the prover's own index and the tree's size.
struct ProofReply {
  RobotId from = 0;
  RobotId to = 0;
  Digest root;
  uint32_t query_id = 0;
  OperationProof proof;
  Position position;
  ReplyKind kind = ReplyKind::kProof;
  uint32_t retry_after_ms = 0;  // notices only
};

using PeerMessage = std::variant<Beacon, ProofQuery, ProofReply>;

RobotId SenderOf(const PeerMessage& m);
const Position& PositionOf(const PeerMessage& m);

// Bytes the message occupies on the wire without its seal (its XCDR1
// encoding as the IDL types define it, the 4-byte encapsulation header and
// the payload, with an empty Seal left out): what the in-process runner,
// which models a trusted bus, counts, and what the paper's messages weigh.
size_t WireSize(const PeerMessage& m);

// The same with its Seal (lib/trust/seal.h) of `tag_bytes` (64 signed, 16
// MACed): what swarmd really writes. tests/platform/dds/wire_size_test.cc
// checks both against Cyclone's serialiser.
size_t SealedWireSize(const PeerMessage& m, size_t tag_bytes);

// The proof bytes a reply carries: its evidence and its path (what AC_sent
// counts), 0 for a notice.
size_t ProofBytes(const ProofReply& r);

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_MESSAGES_H_
