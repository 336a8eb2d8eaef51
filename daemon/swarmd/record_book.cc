#include "daemon/swarmd/record_book.h"

#include <spdlog/spdlog.h>

#include "platform/dds/contract.h"
#include "receipt/receipt.h"
#include "receipt/record_relay.h"

namespace swarmproof {

Result<RecordBook> RecordBook::Open(const dds::Participant& participant, const Identity& identity, StateStore* store,
                                    Keyring* keyring, DropCounter* drops) {
  RecordBook b(identity, store, keyring, drops);
  for (Status s :
       {dds::Emplace(b.topic_, dds::Topic<swarmproof_wire_PerformanceRecord>::Create(participant), "record topic"),
        dds::Emplace(b.writer_, dds::ContractWriter(*b.topic_), "record writer"),
        dds::Emplace(b.reader_, dds::ContractReader(*b.topic_), "record reader")}) {
    if (!s.ok()) return s.failure();
  }
  return b;
}

Status RecordBook::Restore(uint64_t now_unix_ms) {
  auto recs = store_->LoadRecords();
  if (!recs.ok()) {
    if (!recs.Is(ErrorCode::kCorruption)) return recs.failure();
    spdlog::error("{}; the records other robots relay come back when republished", recs.error());
    return OkStatus();
  }
  for (const SignedRecord& r : *recs) {
    auto signer = dds::CheckRecordSigner(r, *keyring_, now_unix_ms);
    if (!signer.ok()) {
      spdlog::warn("held record of operation {} by robot {} not kept: {}", r.record.index, r.record.robot,
                   signer.error());
      continue;
    }
    if (!keys_.insert({r.record.root.hex(), r.record.robot, r.record.index}).second) continue;
    records_.push_back(r);
    if (auto s = dds::WritePerformanceRecord(*writer_, r.record, r.signer); !s.ok()) {
      spdlog::warn("republishing: {}", s.error());
    }
  }
  if (!records_.empty()) spdlog::info("{} performance record(s) held and republished", records_.size());
  return OkStatus();
}

void RecordBook::RecordPerformance(const MissionState& st, uint64_t k, uint64_t now_ms) {
  if (k >= st.index()) return;  // REQUIRES of the state: only completed ones
  PerformanceRecord r;
  r.root = st.tree().root();
  r.size = st.size();
  r.index = k;
  r.robot = identity_->credential.id;
  r.serial = identity_->credential.serial;
  r.at_ms = now_ms;
  r.evidence = st.records()[k].evidence;
  auto signed_record = SignPerformanceRecord(std::move(r), identity_->signing_key);
  if (!signed_record.ok()) {
    spdlog::error("cannot sign the record of operation {}: {}", k, signed_record.error());
    return;
  }
  Keep({std::move(signed_record).value(), identity_->credential}, true);
}

void RecordBook::Keep(const SignedRecord& sr, bool own) {
  const PerformanceRecord& r = sr.record;
  if (!keys_.insert({r.root.hex(), r.robot, r.index}).second) return;
  records_.push_back(sr);
  // On disk before on the wire, as the state: a record the swarm heard of
  // is one this robot still has after a crash.
  if (auto s = store_->SaveRecords(records_); !s.ok()) spdlog::error("cannot persist the records: {}", s.error());
  // Another's record is relayed by a few robots only, the same few for
  // every robot that believes the same swarm (receipt/record_relay.h).
  if (!own && !IsRecordRelayer(r, identity_->credential.serial, keyring_->Serials(Role::kRobot))) {
    spdlog::debug("keeping robot {}'s record of operation {} (relayed by others)", r.robot, r.index);
    return;
  }
  if (auto s = dds::WritePerformanceRecord(*writer_, r, sr.signer); !s.ok()) {
    spdlog::warn("cannot publish the record of operation {}: {}", r.index, s.error());
  }
  if (own) spdlog::debug("signed the record of operation {}", r.index);
  else spdlog::debug("relaying robot {}'s record of operation {}", r.robot, r.index);
}

void RecordBook::Take(const MissionState* held, uint64_t now_unix_ms, uint64_t wall_ms) {
  std::deque<SignedRecord> candidates;
  candidates.swap(pending_);
  auto taken = reader_->TakeEach(64, [&](const swarmproof_wire_PerformanceRecord& s) {
    auto r = dds::Decode(s);
    if (!r.ok()) {
      drops_->Garbled(1, "performance record", r.error(), wall_ms);
      return;
    }
    candidates.push_back(std::move(r).value());
  });
  if (!taken.ok()) spdlog::warn("{}", taken.error());
  for (SignedRecord& sr : candidates) {
    const PerformanceRecord& r = sr.record;
    // Only the mission held is relayed: a record of another is not this
    // swarm's work now, and an outsider's flood of them costs nothing kept.
    // Before the mission or the signer's credential arrives, held for a
    // while (a joiner hears the transient-local records first).
    if (held != nullptr && !(r.root == held->tree().root())) continue;
    if (keys_.contains({r.root.hex(), r.robot, r.index})) continue;
    // Checked once there is a mission to check the record against, and then
    // once: a record carries its signer's credential, so one whose signer is
    // not believed then (forged, revoked, expired) never will be.
    if (held == nullptr) {
      if (pending_.size() >= kMaxPending) pending_.pop_front();
      pending_.push_back(std::move(sr));
      continue;
    }
    auto signer = dds::CheckRecordSigner(sr, *keyring_, now_unix_ms);
    Status fits = signer.ok() ? CheckRecordForTree(r, held->tree(), **signer) : signer.failure();
    if (!fits.ok()) {
      drops_->Refused(1, "performance record",
                      "said to be robot " + std::to_string(r.robot) + "'s, of operation " + std::to_string(r.index) +
                          ": " + fits.error(),
                      wall_ms);
      continue;
    }
    Keep({r, **signer}, false);
  }
}

}  // namespace swarmproof
