#include "daemon/swarmd/daemon.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <thread>

#include "platform/credentials.h"
#include "platform/dds/contract.h"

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
  SWARMD_TRY(mk(mission_topic_, dds::Topic<swarmproof_wire_MissionAnnouncement>::Create(p), "mission topic"));
  // Partitions and QoS by contract (platform/dds/topics.h): cell types in
  // our cell (writers) and the 3 x 3 around it (readers), the bridge's and
  // swarmctl's inputs in our robot partition.
  const dds::Place here{cell_.x, cell_.y, options_.id};
  using dds::ContractReader;
  using dds::ContractWriter;
  PeerLink::Config peer_config;
  peer_config.via_bridge = options_.beacons_via_bridge;
  peer_config.link_faults = options_.link_faults;
  peer_config.receive_loss = options_.receive_loss;
  peer_config.receive_loss_beacons_only = options_.receive_loss_beacons_only;
  peer_config.loss_seed = (options_.robot.seed * 1000003 + options_.id) ^ 0x6c6f73735f726e67ULL;
  SWARMD_TRY(mk(peers_, PeerLink::Open(p, here, peer_config, &sealer_, &keyring_, &drops_), "peer link"));
  SWARMD_TRY(mk(bridge_,
                BridgeLink::Open(p, options_.id, options_.beacons_via_bridge, &sealer_, &keyring_, &drops_,
                                 options_.tampering.get()),
                "bridge link"));
  SWARMD_TRY(mk(mission_writer_, ContractWriter(*mission_topic_, here), "mission writer"));
  SWARMD_TRY(mk(status_, StatusReporter::Open(p, {options_.status_ms, options_.status_sim_ms}), "status reporter"));
  SWARMD_TRY(mk(mission_reader_, ContractReader(*mission_topic_, here), "mission reader"));
  // Our own credential, for every participant that will hear from us (kept
  // by the transient-local writer for late joiners), and believed by us.
  SWARMD_TRY(mk(trust_,
                dds::TrustLink::Open(p, keyring_, {options_.identity.credential, true, true}, UnixNowMs()),
                "trust link"));
  SWARMD_TRY(mk(records_, RecordBook::Open(p, options_.identity, &store_, &keyring_, &drops_), "record book"));
  SWARMD_TRY(mk(waitset_, dds::WaitSet::Create(p), "wait set"));
  SWARMD_TRY(bridge_->AttachTo(*waitset_));
  SWARMD_TRY(peers_->AttachTo(*waitset_));
  SWARMD_TRY(waitset_->Attach(*mission_reader_));
  SWARMD_TRY(trust_->AttachTo(*waitset_));
  SWARMD_TRY(InitTreeDistribution(here));
  auto believed = keyring_.AdmitRoster(options_.roster, UnixNowMs());
  if (!believed.ok()) return believed.failure();
  if (!options_.roster.empty()) spdlog::info("believing {} participant(s) of the roster from the start", *believed);
#undef SWARMD_TRY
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
  if (auto s = records_->Restore(UnixNowMs()); !s.ok()) return unreadable(s.failure());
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
    const auto due = peers_->NextDueMs();
    if (due) wait = std::min(wait, *due > now ? *due - now : 0);
    if (bridge_->holding()) wait = std::min<uint64_t>(wait, 5);  // matching raises no condition we wait on
    auto woke = waitset_->Wait(std::chrono::milliseconds(wait));
    if (!woke.ok()) spdlog::warn("wait: {}", woke.error());
    if (stop_) break;
    const uint64_t t = NowMs();
    Iterate(t);
    ++steps_;
    if (t >= next_tick) next_tick = t + options_.tick_ms;
  }
  peers_->LogSummary();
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
  ++rejected_;
  if (status_->NoteRefusal(version, root, why, NowMs())) PublishStatus();
}

void Daemon::TakeAnnouncements() {
  auto batch = dds::TakeDecoded(*mission_reader_, 4);
  if (!batch.ok()) {
    spdlog::warn("{}", batch.error());
    return;
  }
  if (batch->refused > 0) drops_.Garbled(batch->refused, "mission announcement", batch->last_refusal, NowMs());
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
  if (u.garbled > 0) drops_.Garbled(u.garbled, "credential or revocation", u.last_refusal, NowMs());
  if (u.refused > 0) drops_.Refused(u.refused, "credential or revocation", u.last_refusal, NowMs());
}

void Daemon::TakeInputs(RobotInput* in, std::vector<PeerMessage>* received, const dds::Radio& heard,
                        uint64_t wall_ms) {
  const dds::Receiver me = Me();
  for (const Position& p : bridge_->TakePoses(me, wall_ms)) MoveTo(p);
  in->position = position_;
  bridge_->TakeSensed(me, &in->sensed, wall_ms);
  for (const auto& [serial, root] : peers_->Take(me, heard, received, wall_ms)) OfferSource(serial, root);
  for (const PeerMessage& m : *received) in->received.push_back(&m);
}

void Daemon::MoveTo(const Position& p) {
  position_ = p;
  const Cell c = FollowCell(cell_, p, options_.cell_size_m,
                            CellKeepingSlack(options_.cell_size_m, options_.robot.sync.comm_range_m));
  if (c == cell_) return;
  cell_ = c;
  ++cell_changes_;
  peers_->MoveTo(c, options_.id);
}

void Daemon::Iterate(uint64_t wall_ms) {
  bridge_->FlushHeld(*peers_, NowMs());
  TakeTrust();
  TakeAnnouncements();
  TakeHeads();
  TakeChunkReplies(wall_ms);
  PollFetch(wall_ms);
  ServeChunks(wall_ms);
  records_->Take(robot_.has_mission() ? &robot_.state() : nullptr, UnixNowMs(), wall_ms);
  BridgeLink::Tick tick = bridge_->TakeTick(Me(), wall_ms);
  std::optional<dds::PerceptionReport>& perception = tick.perception;
  RobotInput in;
  std::vector<PeerMessage> received;  // what in.received points into
  TakeInputs(&in, &received, tick.heard, wall_ms);
  if (perception) {
    MoveTo({perception->sense.perception.pose.x, perception->sense.perception.pose.y});
    theta_ = perception->sense.perception.pose.theta;
    in.position = position_;
    in.sense = &perception->sense;
  }
  in.now_ms = bridge_->Now(wall_ms);
  now_ms_ = bridge_->following_bridge() ? in.now_ms : 0;  // the view's time is the bridge's only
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
  peers_->QueueForRadio(out);
  if (perception) {
    const std::pair<uint64_t, uint64_t> progress{robot_.has_mission() ? robot_.state().index() : 0,
                                                 robot_.has_mission() ? robot_.state().size() : 0};
    bridge_->Answer(*perception, tick.bridge_serial, out, !state_unsaved_, progress, *peers_, NowMs());
  }
  if (!robot_.has_mission()) {
    if (status_->Due(wall_ms)) PublishStatus();
    return;
  }
  for (uint64_t k : out.performed) records_->RecordPerformance(robot_.state(), k, in.now_ms);
  status_->NoteStep(robot_, out, in.now_ms);
  bool foreign_peer = false;
  for (const SyncEvent& e : out.sync.events) {
    foreign_peer = foreign_peer || (e.kind == SyncEvent::Kind::kRejected && e.reason == Rejection::kForeignMission);
  }
  // A peer in range on another root holds an older version (or another
  // mission, which refuses ours): offer it ours, at most every 5 s.
  constexpr uint64_t kRepublishMs = 5000;
  if (foreign_peer && (held_ || held_head_) && (!republished_ms_ || wall_ms - *republished_ms_ >= kRepublishMs)) {
    republished_ms_ = wall_ms;
    Republish();
  }
  LogEvents(out);
  peers_->Send(out, NowMs());
  if (options_.tampering) options_.tampering->AfterPublish(peers_->writers(), robot_, position_, wall_ms);
  if (out.state_changed || status_->Due(wall_ms, now_ms_)) PublishStatus();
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

void Daemon::PublishStatus() {
  StatusReporter::Shell shell;
  shell.position = position_;
  shell.theta = theta_;
  shell.mission_version = HeldVersion();
  shell.seal_bytes_sent = peers_->seal_bytes_sent();
  shell.samples_refused = drops_.refused();
  shell.sim_ms = now_ms_;
  status_->Publish(robot_, shell, options_.id, sealer_, NowMs());
}

}  // namespace swarmproof
