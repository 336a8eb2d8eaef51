#include "daemon/swarmd/bridge_link.h"

#include <spdlog/spdlog.h>

#include "platform/dds/contract.h"

namespace swarmproof {

Result<BridgeLink> BridgeLink::Open(const dds::Participant& p, RobotId id, bool via_bridge, Sealer* sealer,
                                    Keyring* keyring, DropCounter* drops, Tampering* tampering) {
  BridgeLink l(id, via_bridge, sealer, keyring, drops, tampering);
  using dds::ContractReader;
  using dds::ContractWriter;
  using dds::Emplace;
  // In our robot partition (platform/dds/topics.h): the bridge's and
  // swarmctl's messages to us, and ours to the bridge.
  const dds::Place here{0, 0, id};
  for (Status s :
       {Emplace(l.perception_topic_, dds::Topic<swarmproof_wire_Perception>::Create(p), "perception topic"),
        Emplace(l.command_topic_, dds::Topic<swarmproof_wire_MotionCommand>::Create(p), "command topic"),
        Emplace(l.pose_topic_, dds::Topic<swarmproof_wire_Pose>::Create(p), "pose topic"),
        Emplace(l.sensor_topic_, dds::Topic<swarmproof_wire_SensorEvent>::Create(p), "sensor topic"),
        Emplace(l.pose_reader_, ContractReader(*l.pose_topic_, here), "pose reader"),
        Emplace(l.sensor_reader_, ContractReader(*l.sensor_topic_, here), "sensor reader"),
        Emplace(l.perception_reader_, ContractReader(*l.perception_topic_, here), "perception reader"),
        Emplace(l.command_writer_, ContractWriter(*l.command_topic_, here), "command writer")}) {
    if (!s.ok()) return s.failure();
  }
  return l;
}

Status BridgeLink::AttachTo(dds::WaitSet& waitset) {
  for (Status s : {waitset.Attach(*perception_reader_), waitset.Attach(*pose_reader_), waitset.Attach(*sensor_reader_)}) {
    if (!s.ok()) return s;
  }
  return OkStatus();
}

std::vector<Position> BridgeLink::TakePoses(const dds::Receiver& me, uint64_t wall_ms) {
  std::vector<Position> taken;
  if (auto poses = dds::TakeOpened(*pose_reader_, 16, *keyring_, me); poses.ok()) {
    drops_->Count(*poses, "pose", wall_ms);
    for (const auto& p : poses->messages) taken.push_back(p.message.position);
  }
  return taken;
}

void BridgeLink::TakeSensed(const dds::Receiver& me, std::vector<std::string>* sensed, uint64_t wall_ms) {
  if (auto events = dds::TakeOpened(*sensor_reader_, 256, *keyring_, me); events.ok()) {
    drops_->Count(*events, "sensor event", wall_ms);
    for (auto& e : events->messages) sensed->push_back(std::move(e.message.sensor));
  }
}

BridgeLink::Tick BridgeLink::TakeTick(const dds::Receiver& me, uint64_t wall_ms) {
  // Time comes only from the enrolled bridge: a Perception that does not
  // open is not stepped on.
  std::vector<dds::PerceptionReport> perceptions;
  std::vector<uint64_t> serials;
  std::vector<dds::Radio> radio;
  TakePerceptions(me, wall_ms, &perceptions, &serials, &radio);
  Tick tick;
  if (perceptions.empty()) return tick;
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
    for (auto& m : radio[i].beacons) tick.heard.beacons.push_back(std::move(m));
    for (auto& m : radio[i].queries) tick.heard.queries.push_back(std::move(m));
    for (auto& m : radio[i].replies) tick.heard.replies.push_back(std::move(m));
  }
  for (size_t i : taken.ahead) {
    spdlog::warn("perception of tick {} refused: its clock, {} ms, is too far ahead of ours, {} ms",
                 perceptions[i].tick, perceptions[i].time_ms, clock_.Now(wall_ms));
  }
  if (taken.newest) {
    tick.bridge_serial = serials[*taken.newest];
    tick.perception = std::move(perceptions[*taken.newest]);
  }
  return tick;
}

void BridgeLink::TakePerceptions(const dds::Receiver& me, uint64_t wall_ms, std::vector<dds::PerceptionReport>* out,
                                 std::vector<uint64_t>* serials, std::vector<dds::Radio>* heard) {
  dds::OpenedBatch<dds::PerceptionReport> dropped;
  // What a sample carries by the radio: decoded only once the sample is the
  // enrolled bridge's (opened) or held for its credential, so that an
  // outsider's Perceptions cost no more than their failed seal.
  auto radio_of = [&](const swarmproof_wire_Perception& s) {
    if (!via_bridge_) return dds::Radio();
    dds::RadioBatch r = dds::RadioOf(s);
    dropped.garbled += r.garbled;
    if (r.garbled > 0) dropped.last_garbled = r.last_garbled;
    return dds::Radio(std::move(static_cast<dds::Radio&>(r)));
  };
  // Opens one sample; true if it is to be held for its sender's credential.
  // `take_radio()`: what it carries by the radio, asked for once it opened.
  auto open = [&](const swarmproof_wire_Perception& s, auto&& take_radio) {
    const uint64_t unknown_before = keyring_->refused(SealRefusal::kUnknownSigner);
    auto o = dds::Open(s, *keyring_, me);
    if (o.ok()) {
      out->push_back(std::move(o->message));
      serials->push_back(o->sender.serial);
      heard->push_back(take_radio());
    } else if (o.Is(ErrorCode::kNotFound)) {
      ++dropped.not_for_us;
    } else if (o.Is(ErrorCode::kCorruption)) {
      ++dropped.garbled;
      dropped.last_garbled = o.error();
    } else if (keyring_->refused(SealRefusal::kUnknownSigner) > unknown_before) {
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
  drops_->Count(dropped, "perception", wall_ms);
}

void BridgeLink::Answer(const dds::PerceptionReport& p, uint64_t bridge_serial, const RobotOutput& out,
                        bool persisted, std::pair<uint64_t, uint64_t> progress, PeerLink& peers, uint64_t wall_ms) {
  // To the bridge that sent the Perception, boxed so that only it reads the action.
  const Credential* bridge = keyring_->BySerial(bridge_serial);
  if (bridge == nullptr) return;  // revoked since
  dds::MotionCommand c;
  c.robot = id_;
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
                 progress.first, progress.second);
  }
  if (auto matched = command_writer_->MatchedCount(); matched.ok() && *matched == 0) {
    if (!held_command_) spdlog::debug("tick {}: no reader of our commands matched yet: holding the answer", p.tick);
    const uint64_t since = held_command_ ? held_command_->held_at_ms : wall_ms;
    held_command_ = HeldCommand{c, bridge_serial, since};
    return;
  }
  held_command_.reset();  // superseded by this answer
  WriteCommand(c, *bridge, peers);
}

void BridgeLink::FlushHeld(PeerLink& peers, uint64_t wall_ms) {
  if (!held_command_) return;
  if (auto matched = command_writer_->MatchedCount(); !matched.ok() || *matched == 0) return;
  const HeldCommand held = std::move(*held_command_);
  held_command_.reset();
  const Credential* bridge = keyring_->BySerial(held.bridge_serial);
  if (bridge == nullptr) return;  // revoked since
  spdlog::info("tick {}: answered once a reader of our commands was matched ({} ms after the answer was ready)",
               held.command.tick, wall_ms - held.held_at_ms);
  WriteCommand(held.command, *bridge, peers);
}

void BridgeLink::WriteCommand(const dds::MotionCommand& c, const Credential& bridge, PeerLink& peers) {
  const dds::Radio radio = peers.NextRadio();
  const Status s = dds::WriteSealed(*command_writer_, c, *sealer_, bridge, radio);
  peers.RadioWritten(radio.size(), s.ok());
  if (!s.ok()) {
    spdlog::warn("cannot answer tick {}: {}", c.tick, s.error());
    return;
  }
  if (tampering_ != nullptr) tampering_->AfterCommand(c.action);
}

}  // namespace swarmproof
