#include "daemon/swarmd/peer_link.h"

#include <spdlog/spdlog.h>

#include <type_traits>

#include "platform/dds/contract.h"
#include "world/radio.h"

namespace swarmproof {

PeerLink::PeerLink(const Config& config, Sealer* sealer, Keyring* keyring, DropCounter* drops)
    : config_(config), sealer_(sealer), keyring_(keyring), drops_(drops), loss_rng_(config.loss_seed) {
  if (config_.link_faults.any()) link_faults_.emplace(config_.link_faults);
}

Result<PeerLink> PeerLink::Open(const dds::Participant& p, const dds::Place& here, const Config& config,
                                Sealer* sealer, Keyring* keyring, DropCounter* drops) {
  PeerLink l(config, sealer, keyring, drops);
  using dds::ContractReader;
  using dds::ContractWriter;
  using dds::Emplace;
  // Partitions and QoS by contract (platform/dds/topics.h): beacons in our
  // cell (writers) and the 3 x 3 around it (readers). The beacon reader
  // stays by the radio too: a beacon written on the topic is still heard
  // (and, if forged, refused and counted).
  for (Status s : {Emplace(l.beacon_topic_, dds::Topic<swarmproof_wire_Beacon>::Create(p), "beacon topic"),
                   Emplace(l.beacon_reader_, ContractReader(*l.beacon_topic_, here), "beacon reader")}) {
    if (!s.ok()) return s.failure();
  }
  // By the bridge's radio, peer messages need no more endpoints: five fewer
  // for every participant of the swarm to discover and match, and no
  // reliable query and reply writers heartbeating to every robot.
  if (config.via_bridge) return l;
  for (Status s : {Emplace(l.query_topic_, dds::Topic<swarmproof_wire_ProofQuery>::Create(p), "query topic"),
                   Emplace(l.reply_topic_, dds::Topic<swarmproof_wire_ProofReply>::Create(p), "reply topic"),
                   Emplace(l.beacon_writer_, ContractWriter(*l.beacon_topic_, here), "beacon writer"),
                   Emplace(l.query_writer_, ContractWriter(*l.query_topic_, here), "query writer"),
                   Emplace(l.reply_writer_, ContractWriter(*l.reply_topic_, here), "reply writer"),
                   Emplace(l.query_reader_, ContractReader(*l.query_topic_, here), "query reader"),
                   Emplace(l.reply_reader_, ContractReader(*l.reply_topic_, here), "reply reader")}) {
    if (!s.ok()) return s.failure();
  }
  return l;
}

Status PeerLink::AttachTo(dds::WaitSet& waitset) {
  if (config_.via_bridge) return OkStatus();  // they come with the Perceptions
  if (Status s = waitset.Attach(*query_reader_); !s.ok()) return s;
  return waitset.Attach(*reply_reader_);
}

bool PeerLink::Lost(bool beacon) {
  if (!(config_.receive_loss > 0) || !world::Lossy(beacon, config_.receive_loss_beacons_only)) return false;
  if (loss_rng_.UniformDouble() >= config_.receive_loss) return false;
  ++lost_;
  return true;
}

std::vector<std::pair<uint64_t, Digest>> PeerLink::Take(const dds::Receiver& me, const dds::Radio& heard,
                                                        std::vector<PeerMessage>* received, uint64_t wall_ms) {
  std::vector<std::pair<uint64_t, Digest>> sources;
  auto take_beacons = [&](dds::OpenedBatch<Beacon>& b) {
    drops_->Count(b, "beacon", wall_ms);
    for (auto& m : b.messages) {
      sources.emplace_back(m.sender.serial, m.message.root);
      if (!Lost(true)) received->emplace_back(std::move(m.message));
    }
  };
  auto take_queries = [&](dds::OpenedBatch<ProofQuery>& q) {
    drops_->Count(q, "query", wall_ms);
    for (auto& m : q.messages) {
      if (!Lost(false)) received->emplace_back(std::move(m.message));
    }
  };
  auto take_replies = [&](dds::ReplyBatch& r) {
    drops_->Count(r, "proof reply", wall_ms);
    for (auto& m : r.messages) {
      if (!Lost(false)) received->emplace_back(std::move(m.message));
    }
    // Unauthenticated: the core checks each against the tree, nothing more.
    for (auto& m : r.overheard) {
      if (!Lost(false)) received->emplace_back(std::move(m));
    }
  };
  if (beacon_reader_) {
    if (auto b = dds::TakeOpened(*beacon_reader_, 256, *keyring_, me); b.ok()) take_beacons(*b);
  }
  if (query_reader_) {
    if (auto q = dds::TakeOpened(*query_reader_, 256, *keyring_, me); q.ok()) take_queries(*q);
  }
  if (reply_reader_) {
    if (auto r = dds::TakeReplies(*reply_reader_, 1024, *keyring_, me); r.ok()) take_replies(*r);
  }
  if (heard.size() > 0) {
    dds::OpenedBatch<Beacon> b;
    for (const dds::SealedBeacon& h : heard.beacons) dds::AddOpened(b, dds::Open(h, *keyring_, me));
    dds::OpenedBatch<ProofQuery> q;
    for (const dds::SealedQuery& h : heard.queries) dds::AddOpened(q, dds::Open(h, *keyring_, me));
    dds::ReplyBatch r;
    for (const dds::SealedReply& h : heard.replies) dds::AddReply(r, h, *keyring_, me);
    radio_heard_ += b.messages.size() + q.messages.size() + r.messages.size() + r.overheard.size();
    take_beacons(b);
    take_queries(q);
    take_replies(r);
  }
  return sources;
}

const Credential* PeerLink::Addressee(const PeerMessage& m) {
  const RobotId to = std::holds_alternative<ProofQuery>(m) ? std::get<ProofQuery>(m).to : std::get<ProofReply>(m).to;
  const Credential* peer = keyring_->Find(Role::kRobot, to);
  if (peer == nullptr && unsendable_++ == 0) spdlog::info("no credential of robot {} yet: not sending it anything", to);
  return peer;
}

void PeerLink::Send(const RobotOutput& out, uint64_t wall_ms) {
  if (config_.via_bridge) return;  // they left with the MotionCommand (QueueForRadio)
  for (const PeerMessage& m : out.sync.messages) {
    if (link_faults_) link_faults_->Submit(m, wall_ms);
    else Write(m);
  }
  if (!link_faults_) return;
  for (const PeerMessage& m : link_faults_->TakeDue(wall_ms)) Write(m);
}

void PeerLink::QueueForRadio(const RobotOutput& out) {
  if (!config_.via_bridge) return;
  for (const PeerMessage& m : out.sync.messages) SealForRadio(m);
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

void PeerLink::SealForRadio(const PeerMessage& m) {
  Status s = OkStatus();
  size_t tag = kAeadTagSize;
  if (const auto* b = std::get_if<Beacon>(&m)) {
    auto sealed = dds::SealBeacon(*b, *sealer_);
    if (sealed.ok()) radio_beacon_ = std::move(sealed).value();
    if (!sealed.ok()) s = sealed.failure();
    tag = kEd25519SignatureSize;
  } else {
    const Credential* peer = Addressee(m);
    if (peer == nullptr) return;
    if (const auto* q = std::get_if<ProofQuery>(&m)) {
      auto sealed = dds::SealQuery(*q, *sealer_, *peer);
      if (sealed.ok()) radio_queries_.push_back(std::move(sealed).value());
      if (!sealed.ok()) s = sealed.failure();
    } else {
      auto sealed = dds::SealReply(std::get<ProofReply>(m), *sealer_, *peer);
      if (sealed.ok()) radio_replies_.push_back(std::move(sealed).value());
      if (!sealed.ok()) s = sealed.failure();
    }
  }
  if (!s.ok()) {
    spdlog::warn("cannot seal for the radio: {}", s.error());
    return;
  }
  seal_bytes_sent_ += SealedWireSize(m, tag) - WireSize(m);
}

dds::Radio PeerLink::NextRadio() {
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

void PeerLink::RadioWritten(size_t messages, bool ok) { (ok ? radio_sent_ : radio_dropped_) += messages; }

std::optional<uint64_t> PeerLink::NextDueMs() const {
  return link_faults_ ? link_faults_->NextDueMs() : std::nullopt;
}

void PeerLink::Write(const PeerMessage& m) {
  Status s = OkStatus();
  if (const auto* b = std::get_if<Beacon>(&m)) {
    s = dds::WriteSealed(*beacon_writer_, *b, *sealer_);
  } else {
    // Queries and replies go to one robot, MACed under our link key with it.
    const Credential* peer = Addressee(m);
    if (peer == nullptr) return;
    if (const auto* q = std::get_if<ProofQuery>(&m)) s = dds::WriteSealed(*query_writer_, *q, *sealer_, *peer);
    else if (const auto* r = std::get_if<ProofReply>(&m)) s = dds::WriteSealed(*reply_writer_, *r, *sealer_, *peer);
  }
  if (!s.ok()) {
    spdlog::warn("cannot send: {}", s.error());
    return;
  }
  // The core counts the message; the seal is this shell's addition.
  const size_t tag = std::holds_alternative<Beacon>(m) ? kEd25519SignatureSize : kAeadTagSize;
  seal_bytes_sent_ += SealedWireSize(m, tag) - WireSize(m);
}

void PeerLink::MoveTo(const Cell& c, RobotId id) {
  if (!beacon_writer_) return;  // by the bridge's radio: nothing in cells
  const dds::Place here{c.x, c.y, id};
  auto move = [&](auto& endpoint, auto partitions_of) {
    using T = typename std::remove_reference_t<decltype(*endpoint)>::Type;
    if (dds::WireTraits<T>::kContract.partitions != dds::PartitionRule::kCell) return;
    if (Status s = endpoint->Repartition(partitions_of(here)); !s.ok()) {
      spdlog::warn("moving to cell ({}, {}): {}", c.x, c.y, s.error());
    }
  };
  move(beacon_writer_, dds::WriterPartitions<swarmproof_wire_Beacon>);
  move(query_writer_, dds::WriterPartitions<swarmproof_wire_ProofQuery>);
  move(reply_writer_, dds::WriterPartitions<swarmproof_wire_ProofReply>);
  move(beacon_reader_, dds::ReaderPartitions<swarmproof_wire_Beacon>);
  move(query_reader_, dds::ReaderPartitions<swarmproof_wire_ProofQuery>);
  move(reply_reader_, dds::ReaderPartitions<swarmproof_wire_ProofReply>);
  spdlog::debug("moved to cell ({}, {})", c.x, c.y);
}

PeerWriters PeerLink::writers() {
  return {beacon_writer_ ? &*beacon_writer_ : nullptr, query_writer_ ? &*query_writer_ : nullptr,
          reply_writer_ ? &*reply_writer_ : nullptr};
}

void PeerLink::LogSummary() const {
  if (link_faults_) {
    const auto& c = link_faults_->counters();
    spdlog::info("injected link faults: {} peer messages, {} dropped, {} sent after {:.1f} ms on average (at most {} ms), "
                 "{} still held", c.submitted, c.dropped, c.released,
                 c.released > 0 ? static_cast<double>(c.total_delay_ms) / static_cast<double>(c.released) : 0.0,
                 c.max_delay_ms, link_faults_->queued());
  }
  if (config_.receive_loss > 0) {
    spdlog::info("profile loss: {} received {} lost", lost_, config_.receive_loss_beacons_only ? "beacons" : "messages");
  }
  if (config_.via_bridge) {
    spdlog::info("by the bridge's radio: {} messages sent, {} heard, {} dropped unsent", radio_sent_, radio_heard_,
                 radio_dropped_);
  }
}

}  // namespace swarmproof
