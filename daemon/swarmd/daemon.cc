#include "daemon/swarmd/daemon.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <thread>

#include "platform/credentials.h"
#include "platform/dds/contract.h"
#include "receipt/receipt.h"
#include "receipt/record_relay.h"

namespace swarmproof {
namespace {

std::string Short(const Digest& d) { return d.empty() ? "-" : d.hex().substr(0, 12); }

}  // namespace

Daemon::Daemon(DaemonOptions options, dds::Domain domain, StateStore store)
    : options_(std::move(options)),
      domain_(std::move(domain)),
      store_(std::move(store)),
      robot_(options_.robot),
      position_(options_.start_position),
      cell_(CellOf(position_, options_.cell_size_m)),
      start_(std::chrono::steady_clock::now()),
      loss_rng_((options_.robot.seed * 1000003 + options_.id) ^ 0x6c6f73735f726e67ULL),
      sealer_(options_.identity, options_.domain, NewSession()),
      keyring_(options_.operator_key, options_.domain, options_.identity) {}

Result<std::unique_ptr<Daemon>> Daemon::Create(DaemonOptions options) {
  if (options.cell_size_m < options.robot.sync.comm_range_m) {
    return Error{"cell size " + std::to_string(options.cell_size_m) + " m is smaller than the communication range " +
                 std::to_string(options.robot.sync.comm_range_m) + " m: robots in range could miss each other"};
  }
  if (auto s = CheckLinkFaultConfig(options.link_faults); !s.ok()) return Error{"injected link faults: " + s.error()};
  if (options.tampering) options.robot = options.tampering->Configure(std::move(options.robot));
  if (auto s = CheckIdentity(options.identity); !s.ok()) return s.failure();
  if (options.identity.credential.role != Role::kRobot || options.identity.credential.id != options.id) {
    return Error{"the credential is " + options.identity.credential.Describe() + ", not robot " +
                 std::to_string(options.id) + "'s"};
  }
  auto domain = dds::Domain::Create(options.domain, options.network);
  if (!domain.ok()) return Error{"DDS domain " + std::to_string(options.domain) + ": " + domain.error()};
  auto store = StateStore::Open(options.state_dir, options.fs);
  if (!store.ok()) return store.failure();
  std::unique_ptr<Daemon> d(new Daemon(std::move(options), std::move(domain).value(), std::move(store).value()));
  if (auto s = d->Init(); !s.ok()) return s.failure();
  return d;
}

Status Daemon::Init() {
  const auto& p = domain_.participant();
  auto mk = [&](auto& slot, auto&& result, const char* what) -> Status {
    if (!result.ok()) return Error{std::string(what) + ": " + result.error()};
    slot.emplace(std::move(result).value());
    return OkStatus();
  };
  Status s = OkStatus();
#define SWARMD_TRY(expr) \
  if (s = (expr); !s.ok()) return s
  SWARMD_TRY(mk(beacon_topic_, dds::Topic<swarmproof_wire_Beacon>::Create(p), "beacon topic"));
  SWARMD_TRY(mk(query_topic_, dds::Topic<swarmproof_wire_ProofQuery>::Create(p), "query topic"));
  SWARMD_TRY(mk(reply_topic_, dds::Topic<swarmproof_wire_ProofReply>::Create(p), "reply topic"));
  SWARMD_TRY(mk(mission_topic_, dds::Topic<swarmproof_wire_MissionAnnouncement>::Create(p), "mission topic"));
  SWARMD_TRY(mk(pose_topic_, dds::Topic<swarmproof_wire_Pose>::Create(p), "pose topic"));
  SWARMD_TRY(mk(sensor_topic_, dds::Topic<swarmproof_wire_SensorEvent>::Create(p), "sensor topic"));
  SWARMD_TRY(mk(status_topic_, dds::Topic<swarmproof_wire_RobotStatus>::Create(p), "status topic"));
  SWARMD_TRY(mk(perception_topic_, dds::Topic<swarmproof_wire_Perception>::Create(p), "perception topic"));
  SWARMD_TRY(mk(command_topic_, dds::Topic<swarmproof_wire_MotionCommand>::Create(p), "command topic"));
  SWARMD_TRY(mk(record_topic_, dds::Topic<swarmproof_wire_PerformanceRecord>::Create(p), "record topic"));

  // Partitions and QoS by contract (platform/dds/topics.h): cell types in
  // our cell (writers) and the 3 x 3 around it (readers), the bridge's and
  // swarmctl's inputs in our robot partition.
  const dds::Place here{cell_.x, cell_.y, options_.id};
  using dds::ContractReader;
  using dds::ContractWriter;
  // By the bridge's radio, peer messages need no endpoints: six fewer for
  // every participant of the swarm to discover and match, and no reliable
  // query and reply writers heartbeating to every robot of the swarm.
  if (!options_.beacons_via_bridge) {
    SWARMD_TRY(mk(beacon_writer_, ContractWriter(*beacon_topic_, here), "beacon writer"));
    }
  if (!options_.beacons_via_bridge) {
    SWARMD_TRY(mk(query_writer_, ContractWriter(*query_topic_, here), "query writer"));
    SWARMD_TRY(mk(reply_writer_, ContractWriter(*reply_topic_, here), "reply writer"));
    SWARMD_TRY(mk(query_reader_, ContractReader(*query_topic_, here), "query reader"));
    SWARMD_TRY(mk(reply_reader_, ContractReader(*reply_topic_, here), "reply reader"));
  }
  SWARMD_TRY(mk(mission_writer_, ContractWriter(*mission_topic_, here), "mission writer"));
  SWARMD_TRY(mk(status_writer_, ContractWriter(*status_topic_, here), "status writer"));
  SWARMD_TRY(mk(beacon_reader_, ContractReader(*beacon_topic_, here), "beacon reader"));
  SWARMD_TRY(mk(mission_reader_, ContractReader(*mission_topic_, here), "mission reader"));
  SWARMD_TRY(mk(pose_reader_, ContractReader(*pose_topic_, here), "pose reader"));
  SWARMD_TRY(mk(sensor_reader_, ContractReader(*sensor_topic_, here), "sensor reader"));
  SWARMD_TRY(mk(perception_reader_, ContractReader(*perception_topic_, here), "perception reader"));
  SWARMD_TRY(mk(command_writer_, ContractWriter(*command_topic_, here), "command writer"));
  // Our own credential, for every participant that will hear from us (kept
  // by the transient-local writer for late joiners), and believed by us.
  SWARMD_TRY(mk(trust_,
                dds::TrustLink::Open(p, keyring_, {options_.identity.credential, true, true}, UnixNowMs()),
                "trust link"));
  SWARMD_TRY(mk(record_writer_, ContractWriter(*record_topic_, here), "record writer"));
  SWARMD_TRY(mk(record_reader_, ContractReader(*record_topic_, here), "record reader"));
  SWARMD_TRY(mk(waitset_, dds::WaitSet::Create(p), "wait set"));
  // Beacons do not wake the loop: they are only stepped on, and a step comes
  // with each perception (lockstep) or each tick_ms. Woken by every beacon, a
  // daemon that hears a whole swarm (one cell) stepped once per beacon too
  // (docs/scale.md).
  SWARMD_TRY(waitset_->Attach(*perception_reader_));
  // By the bridge's radio, queries and replies come with the Perceptions.
  if (!options_.beacons_via_bridge) {
    SWARMD_TRY(waitset_->Attach(*query_reader_));
    SWARMD_TRY(waitset_->Attach(*reply_reader_));
  }
  SWARMD_TRY(waitset_->Attach(*mission_reader_));
  SWARMD_TRY(waitset_->Attach(*pose_reader_));
  SWARMD_TRY(waitset_->Attach(*sensor_reader_));
  SWARMD_TRY(trust_->AttachTo(*waitset_));
  SWARMD_TRY(InitTreeDistribution(here));
  auto believed = keyring_.AdmitRoster(options_.roster, UnixNowMs());
  if (!believed.ok()) return believed.failure();
  if (!options_.roster.empty()) spdlog::info("believing {} participant(s) of the roster from the start", *believed);
#undef SWARMD_TRY
  if (options_.link_faults.any()) link_faults_.emplace(options_.link_faults);
  return Restore();
}

Status Daemon::Restore() {
  // Only a file that failed its checks was moved aside and may be rebuilt;
  // anything else (an I/O error) leaves the directory as it is, for a later
  // start to read.
  auto unreadable = [](const Error& e) {
    return e.Wrapped("", " (" + std::string(ErrorCodeName(e.code)) +
                             "): not starting, so as to overwrite nothing in the state directory");
  };
  // The revocations first: whom the operator revoked stays revoked across a
  // restart. The list is checked again (the operator's signature).
  if (auto rev = store_.LoadRevocation(); !rev.ok()) {
    if (!rev.Is(ErrorCode::kCorruption)) return unreadable(rev.failure());
    spdlog::error("{}; the operator's revocations come back when republished", rev.error());
  } else if (rev->has_value()) {
    if (auto applied = keyring_.Revoke(**rev); !applied.ok()) {
      spdlog::error("held revocation list refused on restart: {}", applied.error());
      store_.Quarantine("revoked.bin");
    } else {
      spdlog::info("operator's revocation version {} held: {} serial(s) not believed", (*rev)->version,
                   (*rev)->serials.size());
      if (auto s = trust_->Republish(**rev); !s.ok()) spdlog::warn("republishing: {}", s.error());
    }
  }
  // The records next: they are signed statements that stand on their own,
  // whichever mission is held now.
  if (auto recs = store_.LoadRecords(); !recs.ok()) {
    if (!recs.Is(ErrorCode::kCorruption)) return unreadable(recs.failure());
    spdlog::error("{}; the records other robots relay come back when republished", recs.error());
  } else {
    // Checked again: the file's checksum is no signature.
    for (const SignedRecord& r : *recs) {
      auto signer = dds::CheckRecordSigner(r, keyring_, UnixNowMs());
      if (!signer.ok()) {
        spdlog::warn("held record of operation {} by robot {} not kept: {}", r.record.index, r.record.robot,
                     signer.error());
        continue;
      }
      if (!record_keys_.insert({r.record.root.hex(), r.record.robot, r.record.index}).second) continue;
      records_.push_back(r);
      if (auto s = dds::WritePerformanceRecord(*record_writer_, r.record, r.signer); !s.ok()) {
        spdlog::warn("republishing: {}", s.error());
      }
    }
    if (!records_.empty()) spdlog::info("{} performance record(s) held and republished", records_.size());
  }
  // A fetched mission (mission.head) first; RestoreHead leaves no mission
  // held when there is none or it is refused, and the announcement is tried.
  if (auto s = RestoreHead(); !s.ok()) return unreadable(s.failure());
  if (robot_.has_mission()) return OkStatus();
  auto ann = store_.LoadAnnouncement();
  if (!ann.ok() && !ann.Is(ErrorCode::kCorruption)) return unreadable(ann.failure());
  if (!ann.ok()) {
    spdlog::error("{}; starting without a mission", ann.error());
    return OkStatus();
  }
  if (!ann->has_value()) {
    spdlog::info("no mission held yet; waiting for the operator's announcement");
    return OkStatus();
  }
  auto verdict = CheckAnnouncement(**ann, options_.operator_key, std::nullopt);
  if (!verdict.ok()) {
    spdlog::error("held announcement refused on restart: {}; starting without a mission", verdict.error());
    store_.Quarantine("mission.ann");
    return OkStatus();
  }
  std::optional<MissionState> state;
  auto loaded = store_.LoadState(verdict->tree);
  if (!loaded.ok() && !loaded.Is(ErrorCode::kCorruption)) return unreadable(loaded.failure());
  if (!loaded.ok()) {
    spdlog::error("{}; starting the mission clean, peers will prove what was lost", loaded.error());
  } else if (loaded->has_value()) {
    state = std::move(**loaded);
  }
  held_ = **ann;
  robot_.SetMission(verdict->tree, std::move(state));
  spdlog::info("resumed mission {} version {}: i = {}/{}", Short(held_->root), held_->version, robot_.state().index(),
               robot_.state().size());
  if (auto s = dds::EncodeAndWrite(*mission_writer_, *held_); !s.ok()) spdlog::warn("republishing mission: {}", s.error());
  return OkStatus();
}

uint64_t Daemon::NowMs() const {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - start_).count());
}

void Daemon::Stop() {
  stop_ = true;
  if (waitset_) (void)waitset_->Wake();
}

int Daemon::Run() {
  spdlog::info("swarmd robot {} on DDS domain {} ({}), at ({:.2f}, {:.2f}), C_range {} m", options_.id, options_.domain,
               options_.network.interface, position_.x, position_.y, options_.robot.sync.comm_range_m);
  if (options_.tampering) spdlog::warn("TAMPERED ROBOT (testing only): {}", options_.tampering->Describe());
  uint64_t next_tick = 0;
  while (!stop_) {
    const uint64_t now = NowMs();
    uint64_t wait = next_tick > now ? next_tick - now : 0;
    // Held peer messages are sent when due, not at the next tick.
    const auto due = link_faults_ ? link_faults_->NextDueMs() : std::nullopt;
    if (due) wait = std::min(wait, *due > now ? *due - now : 0);
    if (held_command_) wait = std::min<uint64_t>(wait, 5);  // matching raises no condition we wait on
    auto woke = waitset_->Wait(std::chrono::milliseconds(wait));
    if (!woke.ok()) spdlog::warn("wait: {}", woke.error());
    if (stop_) break;
    const uint64_t t = NowMs();
    Iterate(t);
    ++steps_;
    if (t >= next_tick) next_tick = t + options_.tick_ms;
  }
  if (link_faults_) {
    const auto& c = link_faults_->counters();
    spdlog::info("injected link faults: {} peer messages, {} dropped, {} sent after {:.1f} ms on average (at most {} ms), "
                 "{} still held", c.submitted, c.dropped, c.released,
                 c.released > 0 ? static_cast<double>(c.total_delay_ms) / static_cast<double>(c.released) : 0.0,
                 c.max_delay_ms, link_faults_->queued());
  }
  if (options_.receive_loss > 0) {
    spdlog::info("profile loss: {} received {} lost", lost_, options_.receive_loss_beacons_only ? "beacons" : "messages");
  }
  if (options_.tampering) spdlog::warn("TAMPERED ROBOT: {}", options_.tampering->Summary());
  if (chunk_reply_writers_ && chunk_reply_writers_->counters().writers_made > 0) {
    const auto& w = chunk_reply_writers_->counters();
    const auto& served = chunk_server_.counters();
    spdlog::info("served {} chunk(s) ({} over budget); {} reply writer(s) made, {} evicted; {} request(s) waited for "
                 "one, {} expired, {} overflowed",
                 served.answered, served.over_budget, w.writers_made, w.writers_evicted, w.held, w.expired,
                 w.overflowed);
  }
  const SyncCounters& c = robot_.counters();
  spdlog::info("stopping after {} steps and {} cell changes; {} peer messages received, {} beacons and {} queries "
               "sent, {} proofs sent and {} accepted",
               steps_, cell_changes_, c.messages_received, c.beacons_sent, c.queries_sent, c.proofs_sent,
               c.proofs_accepted);
  if (options_.beacons_via_bridge) {
    spdlog::info("by the bridge's radio: {} messages sent, {} heard, {} dropped unsent", radio_sent_, radio_heard_,
                 radio_dropped_);
  }
  return 0;
}

void Daemon::AcceptMission(const MissionAnnouncement& a, const AnnouncementVerdict& verdict) {
  if (auto s = store_.SaveAnnouncement(a); !s.ok()) spdlog::error("cannot persist the announcement: {}", s.error());
  held_ = a;
  held_head_.reset();
  AdoptTree(a.version, verdict);
  // Every robot holding the mission republishes it, so late joiners get it
  // while any robot lives, not only while the operator's tool does.
  Republish();
}

std::optional<HeldMission> Daemon::Held() const {
  if (!held_ && !held_head_) return std::nullopt;
  return HeldMission{HeldVersion(), held_ ? held_->root : held_head_->head.root,
                     robot_.has_mission() ? robot_.state().shared_tree() : nullptr};
}

uint64_t Daemon::HeldVersion() const { return held_ ? held_->version : held_head_ ? held_head_->version : 0; }

void Daemon::Republish() {
  if (held_) {
    if (auto s = dds::EncodeAndWrite(*mission_writer_, *held_); !s.ok()) spdlog::warn("republishing mission: {}", s.error());
  }
  if (held_head_) {
    if (auto s = dds::EncodeAndWrite(*head_writer_, *held_head_); !s.ok()) spdlog::warn("republishing head: {}", s.error());
  }
}

void Daemon::AdoptTree(uint64_t version, const AnnouncementVerdict& verdict) {
  const std::shared_ptr<const MissionTree>& tree = verdict.tree;
  // CheckAnnouncement checked that the carried operations are the new
  // tree's; Carry checks each record again, and on any doubt the robot
  // starts afresh rather than hold what the tree does not prove.
  if (auto s = robot_.UpdateMission(tree, verdict.carried); !s.ok()) {
    spdlog::error("cannot carry the held operations over ({}); starting the new version afresh", s.error());
    robot_.SetMission(tree);
  } else if (verdict.carried > 0) {
    spdlog::info("version {} is {}; i = {}/{}", version, verdict.how, robot_.state().index(), tree->size());
  }
  if (auto s = store_.SaveState(robot_.state()); !s.ok()) spdlog::error("cannot persist the state: {}", s.error());
  spdlog::info("accepted mission {} version {} ({} operations, {})", Short(tree->root()), version, tree->size(),
               TreeSchemeName(tree->scheme()));
}

void Daemon::Refused(uint64_t version, const Digest& root, const std::string& why) {
  refused_version_ = version;
  refused_root_ = root;
  refused_reason_ = why;
  // The operator's push is waiting for this answer. A flood of refused
  // forgeries gets one signed status per 100 ms; the periodic status
  // carries the last refusal anyway.
  ++rejected_;
  if (refusal_status_.Allow(NowMs())) PublishStatus();
}

void Daemon::TakeAnnouncements() {
  auto batch = dds::TakeDecoded(*mission_reader_, 4);
  if (!batch.ok()) {
    spdlog::warn("{}", batch.error());
    return;
  }
  if (batch->refused > 0) {
    garbled_ += batch->refused;
    if (garbled_log_.Allow(NowMs())) {
      spdlog::warn("refused {} garbled mission announcement(s) ({} garbled samples so far): {}", batch->refused,
                   garbled_, batch->last_refusal);
    }
  }
  for (const auto& w : batch->messages) {
    const MissionAnnouncement& a = w;
    const std::optional<HeldMission> held = Held();
    auto verdict = CheckAnnouncement(a, options_.operator_key, held);
    if (!verdict.ok()) {
      if (rejected_log_.Allow(NowMs())) {
        spdlog::warn("mission announcement {} version {} rejected ({} announcements and heads so far): {}",
                     Short(a.root), a.version, rejected_ + 1, verdict.error());
      }
      Refused(a.version, a.root, verdict.error());
      continue;
    }
    if (verdict->kind == AnnouncementVerdict::Kind::kAlreadyHeld) continue;
    AcceptMission(a, *verdict);
  }
}

void Daemon::RecordPerformance(uint64_t k, uint64_t now_ms) {
  const MissionState& st = robot_.state();
  if (k >= st.index()) return;  // REQUIRES of the state: only completed ones
  PerformanceRecord r;
  r.root = st.tree().root();
  r.size = st.size();
  r.index = k;
  r.robot = options_.id;
  r.serial = options_.identity.credential.serial;
  r.at_ms = now_ms;
  r.evidence = st.records()[k].evidence;
  auto signed_record = SignPerformanceRecord(std::move(r), options_.identity.signing_key);
  if (!signed_record.ok()) {
    spdlog::error("cannot sign the record of operation {}: {}", k, signed_record.error());
    return;
  }
  KeepRecord({std::move(signed_record).value(), options_.identity.credential}, true);
}

void Daemon::KeepRecord(const SignedRecord& sr, bool own) {
  const PerformanceRecord& r = sr.record;
  if (!record_keys_.insert({r.root.hex(), r.robot, r.index}).second) return;
  records_.push_back(sr);
  // On disk before on the wire, as the state: a record the swarm heard of
  // is one this robot still has after a crash.
  if (auto s = store_.SaveRecords(records_); !s.ok()) spdlog::error("cannot persist the records: {}", s.error());
  // Another's record is relayed by a few robots only, the same few for
  // every robot that believes the same swarm (receipt/record_relay.h).
  if (!own && !IsRecordRelayer(r, options_.identity.credential.serial, keyring_.Serials(Role::kRobot))) {
    spdlog::debug("keeping robot {}'s record of operation {} (relayed by others)", r.robot, r.index);
    return;
  }
  if (auto s = dds::WritePerformanceRecord(*record_writer_, r, sr.signer); !s.ok()) {
    spdlog::warn("cannot publish the record of operation {}: {}", r.index, s.error());
  }
  if (own) spdlog::debug("signed the record of operation {}", r.index);
  else spdlog::debug("relaying robot {}'s record of operation {}", r.robot, r.index);
}

void Daemon::TakeRecords() {
  std::deque<SignedRecord> candidates;
  candidates.swap(pending_records_);
  auto taken = record_reader_->TakeEach(64, [&](const swarmproof_wire_PerformanceRecord& s) {
    auto r = dds::Decode(s);
    if (!r.ok()) {
      ++garbled_;
      spdlog::warn("dropped a garbled performance record: {}", r.error());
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
    if (robot_.has_mission() && !(r.root == robot_.state().tree().root())) continue;
    if (record_keys_.contains({r.root.hex(), r.robot, r.index})) continue;
    // Checked once there is a mission to check the record against, and then
    // once: a record carries its signer's credential, so one whose signer is
    // not believed then (forged, revoked, expired) never will be.
    if (!robot_.has_mission()) {
      if (pending_records_.size() >= kMaxPendingRecords) pending_records_.pop_front();
      pending_records_.push_back(std::move(sr));
      continue;
    }
    auto signer = dds::CheckRecordSigner(sr, keyring_, UnixNowMs());
    Status fits = signer.ok() ? CheckRecordForTree(r, robot_.state().tree(), **signer) : signer.failure();
    if (!fits.ok()) {
      // Logged as CountDropped logs: a flood of forgeries is not a flood of lines.
      ++refused_;
      if (refused_log_.Allow(NowMs())) {
        spdlog::warn("refused a record said to be robot {}'s, of operation {} ({} samples refused so far): {}",
                     r.robot, r.index, refused_, fits.error());
      }
      continue;
    }
    KeepRecord({r, **signer}, false);
  }
}

dds::Receiver Daemon::Me() const {
  dds::Receiver me{options_.id, options_.identity.credential.serial, UnixNowMs()};
  // With the tree held, what comes from beyond C_range is of no use (the
  // sync engine drops it by distance): dropped before its signature is
  // checked, which was most of a daemon's own CPU in a large swarm
  // (docs/scale.md). While fetching, every beacon names a possible source.
  if (robot_.has_mission() && !fetching_) {
    me.hearing_at = position_;
    me.hearing_range_m = options_.robot.sync.comm_range_m;
  }
  return me;
}

template <typename Batch>
void Daemon::CountDropped(const Batch& batch, const char* what) {
  if (batch.garbled > 0) {
    garbled_ += batch.garbled;
    if (garbled_logs_[what].Allow(NowMs())) {
      spdlog::warn("dropped {} garbled {} sample(s) ({} garbled so far): {}", batch.garbled, what, garbled_,
                   batch.last_garbled);
    }
  }
  if (batch.refused > 0) {
    // A flood of forgeries does not become a flood of log lines.
    refused_ += batch.refused;
    if (refused_log_.Allow(NowMs())) {
      spdlog::warn("dropped {} unauthenticated {} sample(s) ({} in all so far): {}", batch.refused, what, refused_,
                   batch.last_refusal);
    }
  }
}

void Daemon::TakeTrust() {
  const dds::TrustUpdates u = trust_->Take(keyring_, UnixNowMs());
  for (const Revocation& r : u.revocations) {
    std::string serials;
    for (uint64_t s : r.serials) serials += (serials.empty() ? "" : ", ") + std::to_string(s);
    spdlog::warn("operator's revocation version {}: no longer believing serial(s) {}", r.version,
                 serials.empty() ? "none" : serials);
    // Kept, and republished as missions are, so that it outlives the
    // operator's tool and this process.
    if (auto s = store_.SaveRevocation(r); !s.ok()) spdlog::error("cannot persist the revocation: {}", s.error());
    if (auto s = trust_->Republish(r); !s.ok()) spdlog::warn("republishing: {}", s.error());
  }
  for (const Credential& c : u.admitted) spdlog::info("believing {} from now on", c.Describe());
  if (u.garbled + u.refused > 0) {
    garbled_ += u.garbled;
    refused_ += u.refused;
    if (refused_log_.Allow(NowMs())) {
      spdlog::warn("refused {} credential or revocation sample(s) ({} samples refused so far): {}",
                   u.garbled + u.refused, refused_, u.last_refusal);
    }
  }
}

void Daemon::TakeInputs(RobotInput* in, std::vector<PeerMessage>* received, const dds::Radio& heard) {
  const dds::Receiver me = Me();
  if (auto poses = dds::TakeOpened(*pose_reader_, 16, keyring_, me); poses.ok()) {
    CountDropped(*poses, "pose");
    for (const auto& p : poses->messages) MoveTo(p.message.position);
  }
  in->position = position_;
  if (auto events = dds::TakeOpened(*sensor_reader_, 256, keyring_, me); events.ok()) {
    CountDropped(*events, "sensor event");
    for (auto& e : events->messages) in->sensed.push_back(std::move(e.message.sensor));
  }
  auto take_beacons = [&](dds::OpenedBatch<Beacon>& b) {
    CountDropped(b, "beacon");
    for (auto& m : b.messages) {
      OfferSource(m.sender.serial, m.message.root);
      if (!Lost(true)) received->emplace_back(std::move(m.message));
    }
  };
  if (beacon_reader_) {
    if (auto b = dds::TakeOpened(*beacon_reader_, 256, keyring_, me); b.ok()) take_beacons(*b);
  }
  auto take_queries = [&](dds::OpenedBatch<ProofQuery>& q) {
    CountDropped(q, "query");
    for (auto& m : q.messages) {
      if (!Lost(false)) received->emplace_back(std::move(m.message));
    }
  };
  auto take_replies = [&](dds::ReplyBatch& r) {
    CountDropped(r, "proof reply");
    for (auto& m : r.messages) {
      if (!Lost(false)) received->emplace_back(std::move(m.message));
    }
    // Unauthenticated: the core checks each against the tree, nothing more.
    for (auto& m : r.overheard) {
      if (!Lost(false)) received->emplace_back(std::move(m));
    }
  };
  if (query_reader_) {
    if (auto q = dds::TakeOpened(*query_reader_, 256, keyring_, me); q.ok()) take_queries(*q);
  }
  if (reply_reader_) {
    if (auto r = dds::TakeReplies(*reply_reader_, 1024, keyring_, me); r.ok()) take_replies(*r);
  }
  if (heard.size() > 0) {
    dds::OpenedBatch<Beacon> b;
    for (const dds::SealedBeacon& h : heard.beacons) dds::AddOpened(b, dds::Open(h, keyring_, me));
    dds::OpenedBatch<ProofQuery> q;
    for (const dds::SealedQuery& h : heard.queries) dds::AddOpened(q, dds::Open(h, keyring_, me));
    dds::ReplyBatch r;
    for (const dds::SealedReply& h : heard.replies) dds::AddReply(r, h, keyring_, me);
    radio_heard_ += b.messages.size() + q.messages.size() + r.messages.size() + r.overheard.size();
    take_beacons(b);
    take_queries(q);
    take_replies(r);
  }
  for (const PeerMessage& m : *received) in->received.push_back(&m);
}

bool Daemon::Lost(bool beacon) {
  if (!(options_.receive_loss > 0) || (options_.receive_loss_beacons_only && !beacon)) return false;
  if (loss_rng_.UniformDouble() >= options_.receive_loss) return false;
  ++lost_;
  return true;
}

void Daemon::MoveTo(const Position& p) {
  position_ = p;
  const Cell c = FollowCell(cell_, p, options_.cell_size_m,
                            CellKeepingSlack(options_.cell_size_m, options_.robot.sync.comm_range_m));
  if (c == cell_) return;
  cell_ = c;
  ++cell_changes_;
  // Cyclone 0.10 cannot change partitions in place: the wrappers recreate,
  // and every participant of the swarm hears of it (discovery), so only the
  // endpoints the contract puts in cells move.
  const dds::Place here{c.x, c.y, options_.id};
  auto move = [&](auto& endpoint, auto partitions_of) {
    using T = typename std::remove_reference_t<decltype(*endpoint)>::Type;
    if (dds::WireTraits<T>::kContract.partitions != dds::PartitionRule::kCell) return;
    if (Status s = endpoint->Repartition(partitions_of(here)); !s.ok()) {
      spdlog::warn("moving to cell ({}, {}): {}", c.x, c.y, s.error());
    }
  };
  if (!beacon_writer_) return;  // by the bridge's radio: nothing in cells
  move(beacon_writer_, dds::WriterPartitions<swarmproof_wire_Beacon>);
  move(query_writer_, dds::WriterPartitions<swarmproof_wire_ProofQuery>);
  move(reply_writer_, dds::WriterPartitions<swarmproof_wire_ProofReply>);
  move(beacon_reader_, dds::ReaderPartitions<swarmproof_wire_Beacon>);
  move(query_reader_, dds::ReaderPartitions<swarmproof_wire_ProofQuery>);
  move(reply_reader_, dds::ReaderPartitions<swarmproof_wire_ProofReply>);
  spdlog::debug("moved to cell ({}, {})", c.x, c.y);
}

void Daemon::Iterate(uint64_t wall_ms) {
  FlushHeldCommand();
  TakeTrust();
  TakeAnnouncements();
  TakeHeads();
  TakeChunkReplies(wall_ms);
  PollFetch(wall_ms);
  ServeChunks(wall_ms);
  TakeRecords();
  // Time comes only from the enrolled bridge: a Perception that does not
  // open is not stepped on.
  std::vector<dds::PerceptionReport> perceptions;
  std::vector<uint64_t> bridge_serials;
  std::vector<dds::Radio> radio;
  TakePerceptions(wall_ms, &perceptions, &bridge_serials, &radio);
  dds::Radio heard;
  std::optional<dds::PerceptionReport> perception;
  uint64_t bridge_serial = 0;
  if (!perceptions.empty()) {
    std::vector<uint64_t> times;
    times.reserve(perceptions.size());
    for (const auto& p : perceptions) times.push_back(p.time_ms);
    const BridgeClock::Taken taken = clock_.Take(times, wall_ms);
    for (const BridgeClock::Restart& r : taken.restarts) {
      spdlog::warn("the bridge's clock went back from {} ms to {} ms (tick {}) after {} ms without a Perception: "
                   "a restarted bridge; following it",
                   r.from_ms, r.to_ms, perceptions[r.index].tick, r.silence_ms);
    }
    if (taken.first) spdlog::info("bridge's clock from now on (tick {})", perceptions[taken.accepted.front()].tick);
    // What the radio brought with every perception the clock accepts,
    // stepped on or not: a skipped tick's messages are still news.
    for (size_t i : taken.accepted) {
      for (auto& m : radio[i].beacons) heard.beacons.push_back(std::move(m));
      for (auto& m : radio[i].queries) heard.queries.push_back(std::move(m));
      for (auto& m : radio[i].replies) heard.replies.push_back(std::move(m));
    }
    for (size_t i : taken.ahead) {
      spdlog::warn("perception of tick {} refused: its clock, {} ms, is too far ahead of ours, {} ms",
                   perceptions[i].tick, perceptions[i].time_ms, clock_.Now(wall_ms));
    }
    if (taken.newest) {
      bridge_serial = bridge_serials[*taken.newest];
      perception = std::move(perceptions[*taken.newest]);
    }
  }

  RobotInput in;
  std::vector<PeerMessage> received;  // what in.received points into
  TakeInputs(&in, &received, heard);
  if (perception) {
    MoveTo({perception->sense.perception.pose.x, perception->sense.perception.pose.y});
    theta_ = perception->sense.perception.pose.theta;
    in.position = position_;
    in.sense = &perception->sense;
  }
  in.now_ms = clock_.Now(wall_ms);
  now_ms_ = clock_.following_bridge() ? in.now_ms : 0;  // the view's time is the bridge's only
  RobotOutput out;
  if (options_.tampering) options_.tampering->Step(robot_, in, &out);
  else robot_.Step(in, &out);
  // The state is persisted before the command leaves: its acknowledgement of
  // a delivery lets the bridge forget it, so the operation must be on disk
  // first (a failed save withholds the acknowledgement; the bridge repeats
  // the delivery and the save is tried again every step until it succeeds:
  // the state in memory is ahead of the disk meanwhile).
  if (robot_.has_mission() && (out.state_changed || state_unsaved_)) {
    const Status s = store_.SaveState(robot_.state());
    if (!s.ok() && (out.state_changed || !state_unsaved_)) spdlog::error("cannot persist the state: {}", s.error());
    if (s.ok() && state_unsaved_) spdlog::info("the state is persisted again");
    state_unsaved_ = !s.ok();
  }
  if (options_.beacons_via_bridge) SealRadioMessages(out);
  if (perception) AnswerPerception(*perception, bridge_serial, out, !state_unsaved_);
  if (!robot_.has_mission()) {
    if (wall_ms - last_status_ms_ >= options_.status_ms) PublishStatus();
    return;
  }
  for (uint64_t k : out.performed) {
    if (k + 1 == robot_.state().size()) finished_ms_ = in.now_ms;
    RecordPerformance(k, in.now_ms);
  }
  // One time per proof accepted (each kLearned is one proofs_accepted), so
  // that swarmctl run can count AC at F_t on the bridge's clock; past the
  // wire's bound only the count goes on (codec.h, StatusReport).
  bool foreign_peer = false;
  for (const SyncEvent& e : out.sync.events) {
    if (e.kind == SyncEvent::Kind::kLearned && accepted_at_ms_.size() < dds::kMaxAcceptedTimes) {
      accepted_at_ms_.push_back(in.now_ms);
    }
    foreign_peer = foreign_peer || (e.kind == SyncEvent::Kind::kRejected && e.reason == Rejection::kForeignMission);
    NoteExchange(e, in.now_ms);
  }
  // A peer in range on another root holds an older version (or another
  // mission, which refuses ours): offer it ours, at most every 5 s.
  constexpr uint64_t kRepublishMs = 5000;
  if (foreign_peer && (held_ || held_head_) && (!republished_ms_ || wall_ms - *republished_ms_ >= kRepublishMs)) {
    republished_ms_ = wall_ms;
    Republish();
  }
  // And one time and size per proof the core sent, for AC_sent at F_t (a
  // tampered daemon's seam may add replies of its own: not the core's).
  uint64_t unrecorded = robot_.counters().proofs_sent - sent_recorded_;
  for (const PeerMessage& m : out.sync.messages) {
    const auto* reply = std::get_if<ProofReply>(&m);
    if (reply == nullptr || reply->kind != ReplyKind::kProof || unrecorded == 0) continue;
    --unrecorded;
    ++sent_recorded_;
    if (sent_at_ms_.size() >= dds::kMaxAcceptedTimes) continue;
    sent_at_ms_.push_back(in.now_ms);
    sent_bytes_.push_back(static_cast<uint32_t>(ProofBytes(*reply)));
  }
  LogEvents(out);
  Publish(out);
  if (options_.tampering) {
    options_.tampering->AfterPublish({beacon_writer_ ? &*beacon_writer_ : nullptr,
                                      query_writer_ ? &*query_writer_ : nullptr,
                                      reply_writer_ ? &*reply_writer_ : nullptr},
                                     robot_, position_, wall_ms);
  }
  const bool sim_due = options_.status_sim_ms > 0 && now_ms_ >= last_status_sim_ms_ + options_.status_sim_ms;
  if (out.state_changed || sim_due || wall_ms - last_status_ms_ >= options_.status_ms) PublishStatus();
}

void Daemon::TakePerceptions(uint64_t wall_ms, std::vector<dds::PerceptionReport>* out,
                             std::vector<uint64_t>* serials, std::vector<dds::Radio>* heard) {
  const dds::Receiver me = Me();
  dds::OpenedBatch<dds::PerceptionReport> dropped;
  // What a sample carries by the radio: decoded only once the sample is the
  // enrolled bridge's (opened) or held for its credential, so that an
  // outsider's Perceptions cost no more than their failed seal.
  auto radio_of = [&](const swarmproof_wire_Perception& s) {
    if (!options_.beacons_via_bridge) return dds::Radio();
    dds::RadioBatch r = dds::RadioOf(s);
    dropped.garbled += r.garbled;
    if (r.garbled > 0) dropped.last_garbled = r.last_garbled;
    return dds::Radio(std::move(static_cast<dds::Radio&>(r)));
  };
  // Opens one sample; true if it is to be held for its sender's credential.
  // `take_radio()`: what it carries by the radio, asked for once it opened.
  auto open = [&](const swarmproof_wire_Perception& s, auto&& take_radio) {
    const uint64_t unknown_before = keyring_.refused(SealRefusal::kUnknownSigner);
    auto o = dds::Open(s, keyring_, me);
    if (o.ok()) {
      out->push_back(std::move(o->message));
      serials->push_back(o->sender.serial);
      heard->push_back(take_radio());
    } else if (o.Is(ErrorCode::kNotFound)) {
      ++dropped.not_for_us;
    } else if (o.Is(ErrorCode::kCorruption)) {
      ++dropped.garbled;
      dropped.last_garbled = o.error();
    } else if (keyring_.refused(SealRefusal::kUnknownSigner) > unknown_before) {
      return true;
    } else {
      ++dropped.refused;
      dropped.last_refusal = o.error();
    }
    return false;
  };
  auto sample_of = [](const HeldPerception& h) {
    swarmproof_wire_Perception s{};
    s.robot = h.robot;
    const auto tag = static_cast<uint32_t>(h.seal.tag.size()), box = static_cast<uint32_t>(h.box.size());
    s.seal = {h.seal.signer, h.seal.session, h.seal.seq, {tag, tag, const_cast<uint8_t*>(h.seal.tag.data()), false}};
    s.box = {box, box, const_cast<uint8_t*>(h.box.data()), false};
    return s;
  };
  std::vector<HeldPerception> still;
  for (HeldPerception& h : held_perceptions_) {
    if (!open(sample_of(h), [&] { return std::move(h.heard); })) continue;
    if (wall_ms - h.held_at_ms < kHoldMs) {
      still.push_back(std::move(h));
    } else {
      ++dropped.refused;
      dropped.last_refusal = "Perception: unknown signer: no credential with serial " + std::to_string(h.seal.signer) +
                             " arrived within " + std::to_string(kHoldMs) + " ms";
    }
  }
  held_perceptions_ = std::move(still);
  Result<size_t> taken = perception_reader_->TakeEach(16, [&](const swarmproof_wire_Perception& s) {
    if (!open(s, [&] { return radio_of(s); })) return;
    if (held_perceptions_.size() >= kMaxHeld) {
      held_perceptions_.erase(held_perceptions_.begin());
      ++dropped.refused;
      dropped.last_refusal = "Perception: unknown signer (held ones overflowed)";
    }
    HeldPerception h;
    h.robot = s.robot;
    h.seal = Seal{s.seal.signer, s.seal.session, s.seal.seq, {}};
    if (s.seal.tag._buffer != nullptr) h.seal.tag.assign(s.seal.tag._buffer, s.seal.tag._buffer + s.seal.tag._length);
    if (s.box._buffer != nullptr) h.box.assign(s.box._buffer, s.box._buffer + s.box._length);
    h.heard = radio_of(s);
    h.held_at_ms = wall_ms;
    held_perceptions_.push_back(std::move(h));
  });
  if (!taken.ok()) spdlog::warn("{}", taken.error());
  CountDropped(dropped, "perception");
}

void Daemon::AnswerPerception(const dds::PerceptionReport& p, uint64_t bridge_serial, const RobotOutput& out,
                              bool persisted) {
  // To the bridge that sent the Perception, boxed so that only it reads the action.
  const Credential* bridge = keyring_.BySerial(bridge_serial);
  if (bridge == nullptr) return;  // revoked since
  dds::MotionCommand c;
  c.robot = options_.id;
  c.tick = p.tick;
  c.v = out.control.motion.v;
  c.omega = out.control.motion.omega;
  c.action = out.control.action;
  c.colour = out.control.colour;
  c.point = {out.control.point.x(), out.control.point.y()};
  c.acknowledge = out.control.acknowledge && persisted;
  if (c.action != WorldAction::kNone) {
    spdlog::debug("tick {}: action {} {}", p.tick, static_cast<int>(c.action), c.colour);
  }
  if (c.acknowledge && p.sense.delivered && !acknowledged_.contains(*p.sense.delivered)) {
    // Once per colour: the bridge repeats the delivery until it reads this.
    acknowledged_.insert(*p.sense.delivered);
    spdlog::info("tick {}: acknowledged the bridge's delivery of {} (i = {}/{})", p.tick, *p.sense.delivered,
                 robot_.has_mission() ? robot_.state().index() : 0, robot_.has_mission() ? robot_.state().size() : 0);
  }
  if (auto matched = command_writer_->MatchedCount(); matched.ok() && *matched == 0) {
    if (!held_command_) spdlog::debug("tick {}: no reader of our commands matched yet: holding the answer", p.tick);
    const uint64_t since = held_command_ ? held_command_->held_at_ms : NowMs();
    held_command_ = HeldCommand{c, bridge_serial, since};
    return;
  }
  held_command_.reset();  // superseded by this answer
  WriteCommand(c, *bridge);
}

void Daemon::FlushHeldCommand() {
  if (!held_command_) return;
  if (auto matched = command_writer_->MatchedCount(); !matched.ok() || *matched == 0) return;
  const HeldCommand held = std::move(*held_command_);
  held_command_.reset();
  const Credential* bridge = keyring_.BySerial(held.bridge_serial);
  if (bridge == nullptr) return;  // revoked since
  spdlog::info("tick {}: answered once a reader of our commands was matched ({} ms after the answer was ready)",
               held.command.tick, NowMs() - held.held_at_ms);
  WriteCommand(held.command, *bridge);
}

void Daemon::WriteCommand(const dds::MotionCommand& c, const Credential& bridge) {
  const dds::Radio radio = NextRadio();
  if (auto s = dds::WriteSealed(*command_writer_, c, sealer_, bridge, radio); !s.ok()) {
    spdlog::warn("cannot answer tick {}: {}", c.tick, s.error());
    radio_dropped_ += radio.size();
    return;
  }
  radio_sent_ += radio.size();
  if (options_.tampering) options_.tampering->AfterCommand(c.action);
}

void Daemon::LogEvents(const RobotOutput& out) {
  const auto& st = robot_.state();
  for (uint64_t k : out.performed) spdlog::info("performed operation {} (i = {}/{})", k, k + 1, st.size());
  for (const SyncEvent& e : out.sync.events) {
    switch (e.kind) {
      case SyncEvent::Kind::kLearned:
        if (e.detail.empty()) {
          spdlog::info("proof of operation {} from robot {} accepted (i = {}/{})", e.index, e.peer, e.index + 1,
                       st.size());
        } else {
          // Its sender is only a claim: only the robot it was for can check the MAC.
          spdlog::info("proof of operation {} overheard (a reply said to be from robot {}) accepted (i = {}/{})",
                       e.index, e.peer, e.index + 1, st.size());
        }
        break;
      case SyncEvent::Kind::kNotice:
        spdlog::debug("robot {}: {}", e.peer, e.detail);
        break;
      case SyncEvent::Kind::kRejected:
        if (e.reason == Rejection::kOutOfRange || e.reason == Rejection::kForeignMission) {
          spdlog::trace("message from robot {} dropped: {}", e.peer, RejectionName(e.reason));
        } else if (e.reason == Rejection::kDuplicate) {
          // Honest too: an overheard reply may bring an operation first.
          spdlog::debug("message from robot {} rejected: {}{}{}", e.peer, RejectionName(e.reason),
                        e.detail.empty() ? "" : ": ", e.detail);
        } else {
          spdlog::warn("message from robot {} rejected: {}{}{}", e.peer, RejectionName(e.reason),
                       e.detail.empty() ? "" : ": ", e.detail);
        }
        break;
      case SyncEvent::Kind::kQuerySent:
        spdlog::debug("asked robot {} for {}", e.peer, e.detail);
        break;
      case SyncEvent::Kind::kQueryAnswered:
        spdlog::debug("answered robot {} from operation {}: {}", e.peer, e.index, e.detail);
        break;
      case SyncEvent::Kind::kPeerSuspended:
        spdlog::warn("ignoring robot {} for a while: {}", e.peer, e.detail);
        break;
    }
  }
}

const Credential* Daemon::PeerCredential(const PeerMessage& m) {
  const RobotId to = std::holds_alternative<ProofQuery>(m) ? std::get<ProofQuery>(m).to : std::get<ProofReply>(m).to;
  const Credential* peer = keyring_.Find(Role::kRobot, to);
  if (peer == nullptr && unsendable_++ == 0) spdlog::info("no credential of robot {} yet: not sending it anything", to);
  return peer;
}

void Daemon::SealRadioMessages(const RobotOutput& out) {
  for (const PeerMessage& m : out.sync.messages) {
    Status s = OkStatus();
    size_t tag = kAeadTagSize;
    if (const auto* b = std::get_if<Beacon>(&m)) {
      auto sealed = dds::SealBeacon(*b, sealer_);
      if (sealed.ok()) radio_beacon_ = std::move(sealed).value();
      if (!sealed.ok()) s = sealed.failure();
      tag = kEd25519SignatureSize;
    } else {
      const Credential* peer = PeerCredential(m);
      if (peer == nullptr) continue;
      if (const auto* q = std::get_if<ProofQuery>(&m)) {
        auto sealed = dds::SealQuery(*q, sealer_, *peer);
        if (sealed.ok()) radio_queries_.push_back(std::move(sealed).value());
        if (!sealed.ok()) s = sealed.failure();
      } else {
        auto sealed = dds::SealReply(std::get<ProofReply>(m), sealer_, *peer);
        if (sealed.ok()) radio_replies_.push_back(std::move(sealed).value());
        if (!sealed.ok()) s = sealed.failure();
      }
    }
    if (!s.ok()) {
      spdlog::warn("cannot seal for the radio: {}", s.error());
      continue;
    }
    seal_bytes_sent_ += SealedWireSize(m, tag) - WireSize(m);
  }
  // Without Perceptions (a bridge gone) the queue would grow without end:
  // the oldest go first, as they are the least likely to be of use.
  while (radio_queries_.size() > kMaxRadioQueue) {
    radio_queries_.pop_front();
    ++radio_dropped_;
  }
  while (radio_replies_.size() > kMaxRadioQueue) {
    radio_replies_.pop_front();
    ++radio_dropped_;
  }
}

dds::Radio Daemon::NextRadio() {
  dds::Radio r;
  if (radio_beacon_) {
    r.beacons.push_back(std::move(*radio_beacon_));
    radio_beacon_.reset();
  }
  while (!radio_queries_.empty() && r.queries.size() < dds::kMaxCommandQueries) {
    r.queries.push_back(std::move(radio_queries_.front()));
    radio_queries_.pop_front();
  }
  while (!radio_replies_.empty() && r.replies.size() < dds::kMaxCommandReplies) {
    r.replies.push_back(std::move(radio_replies_.front()));
    radio_replies_.pop_front();
  }
  return r;
}

void Daemon::Publish(const RobotOutput& out) {
  for (const PeerMessage& m : out.sync.messages) {
    // By the bridge's radio, they left with the MotionCommand (SealRadioMessages).
    if (options_.beacons_via_bridge) continue;
    if (link_faults_) link_faults_->Submit(m, NowMs());
    else WritePeer(m);
  }
  ReleaseDelayed();
}

void Daemon::ReleaseDelayed() {
  if (!link_faults_) return;
  for (const PeerMessage& m : link_faults_->TakeDue(NowMs())) WritePeer(m);
}

void Daemon::WritePeer(const PeerMessage& m) {
  Status s = OkStatus();
  if (const auto* b = std::get_if<Beacon>(&m)) {
    s = dds::WriteSealed(*beacon_writer_, *b, sealer_);
  } else {
    // Queries and replies go to one robot, MACed under our link key with it.
    const Credential* peer = PeerCredential(m);
    if (peer == nullptr) return;
    if (const auto* q = std::get_if<ProofQuery>(&m)) s = dds::WriteSealed(*query_writer_, *q, sealer_, *peer);
    else if (const auto* r = std::get_if<ProofReply>(&m)) s = dds::WriteSealed(*reply_writer_, *r, sealer_, *peer);
  }
  if (!s.ok()) {
    spdlog::warn("cannot send: {}", s.error());
    return;
  }
  // The core counts the message; the seal is this shell's addition.
  const size_t tag = std::holds_alternative<Beacon>(m) ? kEd25519SignatureSize : kAeadTagSize;
  seal_bytes_sent_ += SealedWireSize(m, tag) - WireSize(m);
}

void Daemon::NoteExchange(const SyncEvent& e, uint64_t now_ms) {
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

void Daemon::PublishStatus() {
  last_status_ms_ = NowMs();
  last_status_sim_ms_ = now_ms_;
  dds::StatusReport r;
  r.robot = options_.id;
  r.position = position_;
  r.refused_version = refused_version_;
  r.refused_root = refused_root_;
  r.refused_reason = refused_reason_;
  if (robot_.has_mission()) {
    const auto& st = robot_.state();
    const auto& c = robot_.counters();
    r.mission_version = HeldVersion();
    r.root = st.tree().root();
    r.index = st.index();
    r.size = st.size();
    r.proofs_sent = c.proofs_sent;
    r.proofs_received = c.proofs_accepted;
    r.proofs_rejected = c.proofs_rejected;
    r.paper_bytes_sent = c.paper_bytes_sent;
    r.bytes_sent = c.wire_bytes_sent + seal_bytes_sent_;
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
  r.samples_refused = refused_;
  r.theta = theta_;
  if (auto cs = robot_.controller_state()) r.controller_state = static_cast<uint32_t>(*cs) + 1;
  r.time_ms = now_ms_;
  r.suspensions = suspensions_;
  r.exchanges_total = exchanges_total_;
  r.exchanges.assign(exchanges_.begin(), exchanges_.end());
  if (auto s = dds::WriteSealed(*status_writer_, r, sealer_); !s.ok()) spdlog::warn("cannot publish status: {}", s.error());
}

// For tree_distribution.cc.
template void Daemon::CountDropped(const dds::OpenedBatch<dds::ChunkRequest>&, const char*);
template void Daemon::CountDropped(const dds::OpenedBatch<dds::ChunkReply>&, const char*);

}  // namespace swarmproof
