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
// prover; others in range ignore it.
struct ProofQuery {
  RobotId from = 0;
  RobotId to = 0;
  Digest root;
  uint32_t query_id = 0;
  uint64_t start = 0;
  uint32_t count = 0;
  Position position;
};

// One proof, answering query `query_id`.
struct ProofReply {
  RobotId from = 0;
  RobotId to = 0;
  Digest root;
  uint32_t query_id = 0;
  OperationProof proof;
  Position position;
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

}  // namespace swarmproof

#endif  // SWARMPROOF_SYNC_MESSAGES_H_
