// RecordBook: swarmd's performance records (receipt/performance_record.h).
// For each operation the robot performs it signs a record with its
// credential key, persists it (records.bin) and publishes it; it keeps
// every other robot's record it can check against the mission it holds,
// and relays the ones it is a relayer of (receipt/record_relay.h), so that
// `swarmctl receipt collect` finds a record while any robot that heard it
// lives. A restart republishes them all.
//
// Owns: the PerformanceRecord topic, its writer and reader; the records
// held (own and relayed, one per (root, robot, operation)) and those heard
// before any mission was (checked once one is; at most kMaxPending, the
// oldest dropped).
// May touch: the state store (records.bin), the keyring (signers and
// relayers, read only but for its refusal counts), the drop counter.
// It is handed the mission state it checks against; it never changes it.
#ifndef SWARMPROOF_DAEMON_SWARMD_RECORD_BOOK_H_
#define SWARMPROOF_DAEMON_SWARMD_RECORD_BOOK_H_

#include <cstdint>
#include <deque>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "daemon/swarmd/drop_counter.h"
#include "daemon/swarmd/state_store.h"
#include "platform/dds/entities.h"
#include "platform/dds/sealed_codec.h"
#include "sync/mission_state.h"
#include "trust/seal.h"

namespace swarmproof {

class RecordBook {
 public:
  // REQUIRES: `store`, `keyring`, `drops` and `participant` outlive the book.
  static Result<RecordBook> Open(const dds::Participant& participant, const Identity& identity, StateStore* store,
                                 Keyring* keyring, DropCounter* drops);

  // Takes back records.bin: each record checked again (the file's checksum
  // is no signature), kept and republished. A corrupt file is reported and
  // the records come back when republished; an unreadable one is the error.
  Status Restore(uint64_t now_unix_ms);

  // Signs and keeps the record of operation k of `state`, performed at
  // `now_ms`. REQUIRES: k < state.index().
  void RecordPerformance(const MissionState& state, uint64_t k, uint64_t now_ms);

  // Checks, keeps and relays the records that arrived. `held`: the mission
  // state held, or null while there is none.
  void Take(const MissionState* held, uint64_t now_unix_ms, uint64_t wall_ms);

  size_t size() const { return records_.size(); }

 private:
  RecordBook(const Identity& identity, StateStore* store, Keyring* keyring, DropCounter* drops)
      : identity_(&identity), store_(store), keyring_(keyring), drops_(drops) {}
  // Keeps `r` (persisted, then published if ours or ours to relay) if it is
  // not held yet.
  void Keep(const SignedRecord& r, bool own);

  static constexpr size_t kMaxPending = 256;
  const Identity* identity_;
  StateStore* store_;
  Keyring* keyring_;
  DropCounter* drops_;
  std::vector<SignedRecord> records_;
  std::set<std::tuple<std::string, uint32_t, uint64_t>> keys_;  // (root hex, robot, operation)
  std::deque<SignedRecord> pending_;
  // Declared last: the endpoints go before the state they serve.
  std::optional<dds::Topic<swarmproof_wire_PerformanceRecord>> topic_;
  std::optional<dds::Writer<swarmproof_wire_PerformanceRecord>> writer_;
  std::optional<dds::Reader<swarmproof_wire_PerformanceRecord>> reader_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_DAEMON_SWARMD_RECORD_BOOK_H_
