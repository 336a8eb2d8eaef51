#include "tests/outsider/insider.h"

#include <map>
#include <optional>

#include "platform/credentials.h"
#include "platform/dds/sealed_codec.h"
#include "platform/file_io.h"
#include "trust/seal.h"

namespace swarmproof::outsider {
namespace {

constexpr Channel kEveryChannel[] = {Channel::kBeacon,      Channel::kProofQuery,  Channel::kProofReply,
                                     Channel::kPose,        Channel::kSensorEvent, Channel::kPerception,
                                     Channel::kMotionCommand, Channel::kRobotStatus, Channel::kWorldStatus};

// Everything the insider needs of the domain: the credentials it hears
// (whom to box to), the mission's root, and a writer per channel.
struct Endpoints {
  Pipe<swarmproof_wire_Credential> credential;
  Pipe<swarmproof_wire_MissionAnnouncement> mission;
  Pipe<swarmproof_wire_Beacon> beacon;
  Pipe<swarmproof_wire_ProofQuery> query;
  Pipe<swarmproof_wire_ProofReply> reply;
  Pipe<swarmproof_wire_Pose> pose;
  Pipe<swarmproof_wire_SensorEvent> sensor;
  Pipe<swarmproof_wire_Perception> perception;
  Pipe<swarmproof_wire_MotionCommand> command;
  Pipe<swarmproof_wire_RobotStatus> robot_status;
  Pipe<swarmproof_wire_WorldStatus> world_status;
};

Status OpenAll(const dds::Participant& p, const Target& t, Endpoints* e) {
  Status s = OkStatus();
  auto open = [&](auto* pipe, bool listen) {
    using P = std::decay_t<decltype(*pipe)>;
    if (!s.ok()) return;
    auto made = P::Open(p, t, listen);
    if (made.ok()) *pipe = std::move(made).value();
    else s = Error{made.error()};
  };
  open(&e->credential, true);
  open(&e->mission, true);
  open(&e->beacon, false);
  open(&e->query, false);
  open(&e->reply, false);
  open(&e->pose, false);
  open(&e->sensor, false);
  open(&e->perception, false);
  open(&e->command, false);
  open(&e->robot_status, false);
  open(&e->world_status, false);
  return s;
}

class Insider {
 public:
  Insider(LoadedIdentity id, const Target& t, bool own_role, Endpoints* e, Tally* tally)
      : self_(id.identity.credential),
        target_(t),
        own_role_(own_role),
        e_(e),
        tally_(tally),
        sealer_(std::move(id.identity), t.domain, NewSession()),
        noise_root_(Digest(noise_.Bytes(32))) {}

  Status Announce() { return dds::WriteCredential(*e_->credential.writer, self_); }

  void Step() {
    Hear();
    for (Channel c : kEveryChannel) {
      if (own_role_ || SenderRoleOf(c) != self_.role) Send(c);
    }
  }

 private:
  // The id it speaks as: its own as a robot, else robot 1's.
  RobotId Me() const { return self_.role == Role::kRobot ? self_.id : 1; }
  Digest Root() const { return root_ ? *root_ : noise_root_; }

  void Hear() {
    (void)e_->credential.reader->TakeEach(64, [&](const swarmproof_wire_Credential& s) {
      auto c = dds::Decode(s);
      if (!c.ok() || c->serial == self_.serial) return;
      if (c->role == Role::kRobot) robots_[c->id] = *c;
      if (c->role == Role::kBridge) bridge_ = *c;
    });
    (void)e_->mission.reader->TakeEach(4, [&](const swarmproof_wire_MissionAnnouncement& a) {
      root_ = Digest(std::span<const uint8_t>(a.root._buffer, a.root._length));
    });
  }

  void Count(Channel c, const Status& s) { tally_->Count(std::string(ChannelName(c)), s); }

  void Send(Channel c) {
    const Position centre{1.25, 1.25};
    switch (c) {
      case Channel::kBeacon:
        Count(c, dds::WriteSealed(*e_->beacon.writer, Beacon{Me(), Root(), target_.operations, centre}, sealer_));
        return;
      case Channel::kRobotStatus: {
        dds::StatusReport r;
        r.robot = Me();
        r.root = Root();
        r.index = r.size = r.operations_performed = target_.operations;
        r.finished_ms = 1000;
        Count(c, dds::WriteSealed(*e_->robot_status.writer, r, sealer_));
        return;
      }
      case Channel::kWorldStatus: {
        dds::WorldStatusReport w;
        w.tick = 10;
        w.time_ms = 1000;
        w.robots = w.robots_answering = w.stopped = target_.robots;
        w.deliveries = static_cast<uint32_t>(target_.operations);
        Count(c, dds::WriteSealed(*e_->world_status.writer, w, sealer_));
        return;
      }
      case Channel::kMotionCommand: {
        if (!bridge_) return;
        dds::MotionCommand m;
        m.robot = Me();
        m.v = 0.1;
        Count(c, dds::WriteSealed(*e_->command.writer, m, sealer_, *bridge_));
        return;
      }
      default:
        break;
    }
    // The rest have one receiver: each robot in turn.
    for (const auto& [id, to] : robots_) {
      if (id == Me() && self_.role == Role::kRobot) continue;
      Count(c, SendTo(c, to));
    }
  }

  Status SendTo(Channel c, const Credential& to) {
    const Position centre{1.25, 1.25};
    ++tick_;
    switch (c) {
      case Channel::kProofQuery:
        return dds::WriteSealed(*e_->query.writer,
                                ProofQuery{Me(), to.id, Root(), static_cast<uint32_t>(tick_), 0,
                                           static_cast<uint32_t>(target_.operations), centre},
                                sealer_, to);
      case Channel::kProofReply: {
        ProofReply r{Me(), to.id, Root(), static_cast<uint32_t>(tick_), {}, centre};
        r.proof.evidence.h_s = Digest(noise_.Bytes(32));
        r.proof.evidence.h_a = Digest(noise_.Bytes(32));
        r.proof.inclusion = {0, target_.operations, {Digest(noise_.Bytes(32)), Digest(noise_.Bytes(32))}};
        return dds::WriteSealed(*e_->reply.writer, r, sealer_, to);
      }
      case Channel::kPose:
        return dds::WriteSealed(*e_->pose.writer, dds::Pose{to.id, tick_, {2.4, 2.4}, 0}, sealer_, to);
      case Channel::kSensorEvent:
        return dds::WriteSealed(*e_->sensor.writer, dds::SensorEvent{to.id, tick_, "green"}, sealer_, to);
      case Channel::kPerception: {
        dds::PerceptionReport p;
        p.robot = to.id;
        p.tick = tick_;
        p.time_ms = 3'600'000;  // an hour ahead of any run here
        return dds::WriteSealed(*e_->perception.writer, p, sealer_, to);
      }
      default:
        return OkStatus();
    }
  }

  Credential self_;
  Target target_;
  bool own_role_;
  Endpoints* e_;
  Tally* tally_;
  Noise noise_;
  Sealer sealer_;
  Digest noise_root_;
  std::optional<Digest> root_;
  std::map<RobotId, Credential> robots_;
  std::optional<Credential> bridge_;
  uint64_t tick_ = 0;
};

}  // namespace

Status RunInsider(const dds::Participant& p, const Target& target, const InsiderOptions& o,
                  std::chrono::milliseconds duration, Tally* tally) {
  auto bytes = ReadFileBytes(o.credential_dir + "/credential", 4096);
  if (!bytes.ok()) return Error{bytes.error()};
  auto credential = DecodeCredential(*bytes);
  if (!credential.ok()) return Error{credential.error()};
  // Revocation is the swarm's knowledge, not the directory's: a revoked
  // credential still loads.
  auto id = LoadIdentity(o.credential_dir, UnixNowMs(), credential->role);
  if (!id.ok()) return Error{id.error()};
  Endpoints e;
  if (auto s = OpenAll(p, target, &e); !s.ok()) return s;
  Insider insider(std::move(id).value(), target, o.own_role, &e, tally);
  if (auto s = insider.Announce(); !s.ok()) return s;
  tally->Note("serial", credential->serial);
  Every(o.period, duration, [&] { insider.Step(); });
  return OkStatus();
}

}  // namespace swarmproof::outsider
