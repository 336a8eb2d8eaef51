// Which robots relay a performance record they did not sign.
//
// A record travels on an all-to-all, transient-local topic, so every robot
// hears it from its performer, and a collector that joins later gets it
// from the performer's history while the performer lives. Others relay it
// so that it outlives its performer (a receipt still comes whole after the
// robot that did the work is gone). When every robot relayed every record,
// one record cost the swarm N x (N - 1) samples: at 100 robots in lockstep
// those relays were half of all user DATA (docs/scale.md).
//
// The relayers of a record are chosen by rendezvous hashing: each robot
// scores SHA-256("swarmproof-record-relay-v1" 0x00 | root | robot (u32 BE) |
// index (u64 BE) | candidate serial (u64 BE)), first 8 bytes, for every
// robot it believes but the performer, and relays iff its own score is among
// the `relayers` highest (ties by the lower serial). Robots that believe the
// same set agree without a word, so a record is relayed `relayers` times
// whatever the swarm's size; a swarm of relayers + 1 robots or fewer relays
// it from every robot but the performer.
//
// Thread-safety: pure functions.
#ifndef SWARMPROOF_RECEIPT_RECORD_RELAY_H_
#define SWARMPROOF_RECEIPT_RECORD_RELAY_H_

#include <cstddef>
#include <cstdint>
#include <span>

#include "receipt/performance_record.h"

namespace swarmproof {

inline constexpr size_t kRecordRelayers = 2;

// Whether the robot with credential serial `self` relays `r`. `robots`: the
// serials of the robot credentials it believes (self and the performer may
// be among them; both are skipped as candidates of others).
bool IsRecordRelayer(const PerformanceRecord& r, uint64_t self, std::span<const uint64_t> robots,
                     size_t relayers = kRecordRelayers);

}  // namespace swarmproof

#endif  // SWARMPROOF_RECEIPT_RECORD_RELAY_H_
