#include "tests/outsider/forger.h"

#include <cstring>

namespace swarmproof::outsider {
namespace {

// Serials nobody was issued: far above any the tests enroll.
constexpr uint64_t kMadeUpSerial = 0x5eed'0000'0000ULL;
constexpr size_t kSignatureSize = 64;  // Ed25519
constexpr size_t kMacSize = 16;        // Poly1305

void Little(std::vector<uint8_t>* out, uint64_t v, size_t bytes) {
  for (size_t i = 0; i < bytes; ++i) out->push_back(static_cast<uint8_t>(v >> (8 * i)));
}

// What a SensorEvent's plaintext would look like (robot, tick, the label),
// in the clear: the outsider cannot encrypt to the robot.
std::vector<uint8_t> SensorBox(uint32_t robot, uint64_t tick, const std::string& label) {
  std::vector<uint8_t> b;
  Little(&b, robot, 4);
  Little(&b, tick, 8);
  Little(&b, label.size(), 4);
  b.insert(b.end(), label.begin(), label.end());
  return b;
}

// A path of two random hashes, and the wire's view of it (which borrows
// the bytes: moving the outer vector keeps the inner buffers in place).
struct MadeUpPath {
  explicit MadeUpPath(Noise& noise) : bytes{noise.Bytes(32), noise.Bytes(32)} {
    for (auto& b : bytes) hashes.push_back(Borrow<swarmproof_wire_Hash>(b));
  }
  std::vector<std::vector<uint8_t>> bytes;
  std::vector<swarmproof_wire_Hash> hashes;
};

}  // namespace

Forger::Forger(const Target& target, bool fresh_sessions, Tally* tally)
    : target_(target), fresh_sessions_(fresh_sessions), tally_(tally), session_(NowUnixMs() << 16) {
  const std::vector<uint8_t> seed = noise_.Bytes(own_key_.size());
  std::memcpy(own_key_.data(), seed.data(), seed.size());
  root_ = noise_.Bytes(32);  // until the real one is heard
}

Result<Forger> Forger::Open(const dds::Participant& p, const Target& target, bool fresh_sessions, Tally* tally) {
  Forger f(target, fresh_sessions, tally);
  Status s = OkStatus();
  auto open = [&](auto* pipe, bool listen) {
    using P = std::decay_t<decltype(*pipe)>;
    if (!s.ok()) return;
    auto made = P::Open(p, target, listen);
    if (!made.ok()) {
      s = Error{made.error()};
      return;
    }
    *pipe = std::move(made).value();
  };
  open(&f.mission_, true);
  open(&f.beacon_, false);
  open(&f.query_, false);
  open(&f.reply_, false);
  open(&f.pose_, false);
  open(&f.sensor_, false);
  open(&f.perception_, false);
  open(&f.command_, false);
  open(&f.robot_status_, false);
  open(&f.world_status_, false);
  open(&f.head_, true);
  open(&f.chunk_request_, false);
  open(&f.chunk_reply_, false);
  if (!s.ok()) return Error{s.error()};
  return f;
}

void Forger::LearnRoot() {
  auto taken = mission_.reader->TakeEach(4, [&](const swarmproof_wire_MissionAnnouncement& a) {
    root_.assign(a.root._buffer, a.root._buffer + a.root._length);
  });
  (void)taken;  // nothing heard yet is not an error
  // A mission sent by head (--chunks): its root from the head, not from
  // this outsider's own (version 2) heads that its reader hears too.
  auto heads = head_.reader->TakeEach(8, [&](const swarmproof_wire_MissionHead& h) {
    if (h.version == 1) root_.assign(h.root._buffer, h.root._buffer + h.root._length);
  });
  (void)heads;
}

swarmproof_wire_Seal Forger::NextSeal(uint64_t honest_serial, std::vector<uint8_t>* tag, size_t tag_size) {
  ++count_;
  if (tag->empty()) *tag = noise_.Bytes(tag_size);
  swarmproof_wire_Seal seal{};
  seal.signer = (count_ & 1) ? honest_serial : kMadeUpSerial + (count_ % 1000);
  seal.session = fresh_sessions_ ? session_ + count_ : session_;
  seal.seq = ++seq_;
  seal.tag = Borrow<dds_sequence_octet>(*tag);
  return seal;
}

template <typename Wire>
void Forger::WriteBoxed(Pipe<Wire>& pipe, const char* kind, uint32_t robot, uint64_t honest_serial,
                        std::vector<uint8_t> box, bool ahead) {
  std::vector<uint8_t> tag;
  Wire s{};
  s.robot = robot;
  s.seal = NextSeal(honest_serial, &tag, kMacSize);
  if (ahead) {
    // From an hour ahead: were it believed, the robot's clock and replay
    // window would jump there.
    s.seal.session = (NowUnixMs() + 3'600'000) << 16;
    s.seal.seq = (uint64_t{1} << 40) + seq_;
  }
  s.box = Borrow<dds_sequence_octet>(box);
  tally_->Count(kind, pipe.writer->Write(s));
}

void Forger::SensorEvent(uint32_t robot, const std::string& label) {
  WriteBoxed(sensor_, "SensorEvent", robot, target_.bridge_serial(), SensorBox(robot, seq_ + 1, label), false);
}

void Forger::PerceptionAhead(uint32_t robot) {
  // A box of the size of a real one.
  WriteBoxed(perception_, "Perception", robot, target_.bridge_serial(), noise_.Bytes(400), true);
}

void Forger::Pose(uint32_t robot) {
  std::vector<uint8_t> tag;
  swarmproof_wire_Pose s{};
  s.robot = robot;
  s.tick = seq_ + 1;
  s.x = 2.4;  // a corner, far from the tasks
  s.y = 2.4;
  s.seal = NextSeal(target_.bridge_serial(), &tag, kMacSize);
  tally_->Count("Pose", pose_.writer->Write(s));
}

void Forger::MotionCommand(uint32_t robot) {
  WriteBoxed(command_, "MotionCommand", robot, robot, noise_.Bytes(60), false);
}

void Forger::Beacon(uint32_t from) {
  std::vector<uint8_t> tag;
  swarmproof_wire_Beacon s{};
  s.from = from;
  s.root = Borrow<swarmproof_wire_Hash>(root_);
  s.index = target_.operations;  // "I hold everything: ask me"
  s.x = 1.25;
  s.y = 1.25;
  s.seal = NextSeal(from, &tag, kSignatureSize);
  if (SelfSigned()) {
    auto sig = Ed25519Sign(own_key_, root_);
    if (sig.ok()) tag = std::move(sig).value();
    s.seal.tag = Borrow<dds_sequence_octet>(tag);
  }
  tally_->Count("Beacon", beacon_.writer->Write(s));
}

void Forger::Query(uint32_t from, uint32_t to) {
  std::vector<uint8_t> tag;
  swarmproof_wire_ProofQuery s{};
  s.from = from;
  s.to = to;
  s.root = Borrow<swarmproof_wire_Hash>(root_);
  s.query_id = static_cast<uint32_t>(seq_);
  s.start = 0;
  s.count = static_cast<uint32_t>(target_.operations);
  s.x = 1.25;
  s.y = 1.25;
  s.seal = NextSeal(from, &tag, kMacSize);
  tally_->Count("ProofQuery", query_.writer->Write(s));
}

void Forger::Reply(uint32_t from, uint32_t to, uint64_t index) {
  std::vector<uint8_t> tag;
  std::vector<uint8_t> h_s = noise_.Bytes(32), h_a = noise_.Bytes(32), empty;
  MadeUpPath path(noise_);
  swarmproof_wire_ProofReply s{};
  s.from = from;
  s.to = to;
  s.root = Borrow<swarmproof_wire_Hash>(root_);
  s.query_id = static_cast<uint32_t>(seq_);
  s.index = index;
  s.size = target_.operations;
  s.h_s = Borrow<swarmproof_wire_Hash>(h_s);
  s.h_a = Borrow<swarmproof_wire_Hash>(h_a);
  s.h_l = Borrow<swarmproof_wire_Hash>(empty);
  s.path = Borrow<dds_sequence_swarmproof_wire_Hash>(path.hashes);
  s.x = 1.25;
  s.y = 1.25;
  s.seal = NextSeal(from, &tag, kMacSize);
  tally_->Count("ProofReply", reply_.writer->Write(s));
}

void Forger::FinishedStatus(uint32_t robot) {
  std::vector<uint8_t> tag;
  std::vector<uint64_t> accepted;
  swarmproof_wire_RobotStatus s{};
  s.robot = robot;
  s.mission_version = 1;
  s.root = Borrow<swarmproof_wire_Hash>(root_);
  s.index = s.size = target_.operations;
  s.operations_performed = target_.operations;
  s.finished_ms = 1000;
  s.accepted_at_ms = Borrow<dds_sequence_unsigned_long_long>(accepted);
  s.seal = NextSeal(robot, &tag, kSignatureSize);
  // Unsigned (no tag at all) or signed with the outsider's own key.
  if (SelfSigned()) {
    auto sig = Ed25519Sign(own_key_, root_);
    if (sig.ok()) tag = std::move(sig).value();
  } else {
    tag.clear();
  }
  s.seal.tag = Borrow<dds_sequence_octet>(tag);
  tally_->Count("RobotStatus", robot_status_.writer->Write(s));
}

void Forger::WorldDone() {
  std::vector<uint8_t> tag;
  swarmproof_wire_WorldStatus s{};
  s.tick = 10;
  s.time_ms = 1000;
  s.robots = target_.robots;
  s.robots_answering = target_.robots;
  s.deliveries = static_cast<uint32_t>(target_.operations);
  s.stopped = target_.robots;
  s.seal = NextSeal(target_.bridge_serial(), &tag, kSignatureSize);
  tally_->Count("WorldStatus", world_status_.writer->Write(s));
}

void Forger::Head() {
  std::vector<uint8_t> root = noise_.Bytes(32), update, sig;
  swarmproof_wire_MissionHead s{};
  s.version = 2;  // newer than the operator's first
  s.scheme = 0;
  s.algorithm = 0;
  s.size = target_.operations;
  s.root = Borrow<swarmproof_wire_Hash>(root);
  ++count_;
  if (SelfSigned()) {
    auto signed_root = Ed25519Sign(own_key_, root);
    if (signed_root.ok()) sig = std::move(signed_root).value();
  } else {
    sig = noise_.Bytes(kSignatureSize);
  }
  s.signature = Borrow<dds_sequence_octet>(sig);
  s.update = Borrow<dds_sequence_octet>(update);
  tally_->Count("MissionHead", head_.writer->Write(s));
}

void Forger::ChunkRequest(uint64_t from, uint64_t to) {
  std::vector<uint8_t> tag;
  swarmproof_wire_ChunkRequest s{};
  s.from = from;
  s.to = to;
  s.root = Borrow<swarmproof_wire_Hash>(root_);
  s.chunk_log2 = 1;
  s.index = seq_ % target_.operations;
  s.seal = NextSeal(from, &tag, kMacSize);
  s.seal.signer = from;  // the holder looks up the asker's link key: the costly path
  tally_->Count("ChunkRequest", chunk_request_.writer->Write(s));
}

void Forger::ChunkReply(uint64_t from, uint64_t to, uint64_t index) {
  std::vector<uint8_t> tag, leaves = noise_.Bytes(2 * 32);
  MadeUpPath path(noise_);
  swarmproof_wire_ChunkReply s{};
  s.from = from;
  s.to = to;
  s.root = Borrow<swarmproof_wire_Hash>(root_);
  s.chunk_log2 = 1;
  s.index = index;
  s.tree_size = target_.operations;
  s.leaves = Borrow<dds_sequence_octet>(leaves);
  s.path = Borrow<dds_sequence_swarmproof_wire_Hash>(path.hashes);
  s.seal = NextSeal(from, &tag, kMacSize);
  tally_->Count("ChunkReply", chunk_reply_.writer->Write(s));
}

}  // namespace swarmproof::outsider
