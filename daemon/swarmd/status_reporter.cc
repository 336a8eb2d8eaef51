#include "daemon/swarmd/status_reporter.h"

#include <spdlog/spdlog.h>

#include "platform/dds/contract.h"
#include "platform/dds/sealed_codec.h"

namespace swarmproof {

Result<StatusReporter> StatusReporter::Open(const dds::Participant& participant, Config config) {
  StatusReporter r(config);
  for (Status s : {dds::Emplace(r.topic_, dds::Topic<swarmproof_wire_RobotStatus>::Create(participant), "status topic"),
                   dds::Emplace(r.writer_, dds::ContractWriter(*r.topic_), "status writer")}) {
    if (!s.ok()) return s.failure();
  }
  return r;
}

void StatusReporter::NoteStep(const Robot& robot, const RobotOutput& out, uint64_t now_ms) {
  for (uint64_t k : out.performed) {
    if (k + 1 == robot.state().size()) finished_ms_ = now_ms;
  }
  // One time per proof accepted (each kLearned is one proofs_accepted), so
  // that swarmctl run can count AC at F_t on the bridge's clock; past the
  // wire's bound only the count goes on (codec.h, StatusReport).
  for (const SyncEvent& e : out.sync.events) {
    if (e.kind == SyncEvent::Kind::kLearned && accepted_at_ms_.size() < dds::kMaxAcceptedTimes) {
      accepted_at_ms_.push_back(now_ms);
    }
    NoteExchange(e, now_ms);
  }
  // And one time and size per proof the core sent, for AC_sent at F_t (a
  // tampered daemon's seam may add replies of its own: not the core's).
  uint64_t unrecorded = robot.counters().proofs_sent - sent_recorded_;
  for (const PeerMessage& m : out.sync.messages) {
    const auto* reply = std::get_if<ProofReply>(&m);
    if (reply == nullptr || reply->kind != ReplyKind::kProof || unrecorded == 0) continue;
    --unrecorded;
    ++sent_recorded_;
    if (sent_at_ms_.size() >= dds::kMaxAcceptedTimes) continue;
    sent_at_ms_.push_back(now_ms);
    sent_bytes_.push_back(static_cast<uint32_t>(ProofBytes(*reply)));
  }
}

void StatusReporter::NoteExchange(const SyncEvent& e, uint64_t now_ms) {
  if (e.kind == SyncEvent::Kind::kPeerSuspended) ++suspensions_;
  // A proof judged: accepted, or a reply refused (not a beacon or a query
  // dropped for range, mission or rate).
  const bool judged = e.kind == SyncEvent::Kind::kLearned ||
                      (e.kind == SyncEvent::Kind::kRejected && e.reason != Rejection::kOutOfRange &&
                       e.reason != Rejection::kForeignMission && e.reason != Rejection::kRateLimited);
  if (!judged) return;
  ++exchanges_total_;
  exchanges_.push_back({e.peer, e.index, now_ms, e.kind == SyncEvent::Kind::kLearned});
  if (exchanges_.size() > dds::kMaxStatusExchanges) exchanges_.pop_front();
}

bool StatusReporter::NoteRefusal(uint64_t version, const Digest& root, const std::string& why, uint64_t wall_ms) {
  refused_version_ = version;
  refused_root_ = root;
  refused_reason_ = why;
  return refusal_now_.Allow(wall_ms);
}

bool StatusReporter::Due(uint64_t wall_ms, std::optional<uint64_t> sim_ms) const {
  const bool sim_due = sim_ms && config_.every_sim_ms > 0 && *sim_ms >= last_sim_ms_ + config_.every_sim_ms;
  return sim_due || wall_ms - last_ms_ >= config_.every_ms;
}

void StatusReporter::Publish(const Robot& robot, const Shell& shell, RobotId id, Sealer& sealer, uint64_t wall_ms) {
  last_ms_ = wall_ms;
  last_sim_ms_ = shell.sim_ms;
  dds::StatusReport r;
  r.robot = id;
  r.position = shell.position;
  r.refused_version = refused_version_;
  r.refused_root = refused_root_;
  r.refused_reason = refused_reason_;
  if (robot.has_mission()) {
    const auto& st = robot.state();
    const auto& c = robot.counters();
    r.mission_version = shell.mission_version;
    r.root = st.tree().root();
    r.index = st.index();
    r.size = st.size();
    r.proofs_sent = c.proofs_sent;
    r.proofs_received = c.proofs_accepted;
    r.proofs_rejected = c.proofs_rejected;
    r.paper_bytes_sent = c.paper_bytes_sent;
    r.bytes_sent = c.wire_bytes_sent + shell.seal_bytes_sent;
    r.operations_performed = st.performed();
    r.messages_received = c.messages_received;
    r.finished_ms = finished_ms_;
    r.accepted_at_ms = accepted_at_ms_;
    r.proof_bytes_sent = c.proof_bytes_sent;
    r.overheard_accepted = c.overheard_accepted;
    r.notices_sent = c.notices_sent;
    r.sent_at_ms = sent_at_ms_;
    r.sent_bytes = sent_bytes_;
  }
  r.samples_refused = shell.samples_refused;
  r.theta = shell.theta;
  if (auto cs = robot.controller_state()) r.controller_state = static_cast<uint32_t>(*cs) + 1;
  r.time_ms = shell.sim_ms;
  r.suspensions = suspensions_;
  r.exchanges_total = exchanges_total_;
  r.exchanges.assign(exchanges_.begin(), exchanges_.end());
  if (auto s = dds::WriteSealed(*writer_, r, sealer); !s.ok()) spdlog::warn("cannot publish status: {}", s.error());
}

}  // namespace swarmproof
