// Writes the generated part of the seed corpora under the directory given
// (tests/fuzz/corpus): real inputs made by the real encoders from the
// fixtures (fixtures.h), for the targets whose inputs no shipped tool writes
// to a file:
//   state_file/         EncodeMissionState of fixture states, as swarmd saves them
//   announcement_file/  EncodeAnnouncement of signed fixture announcements
//   codec_sample/       real Encode() samples as FillSample reads them (wire_sample.h)
//   codec_cdr/          the same samples serialised by Cyclone, both byte orders
// tools/fuzz.sh --make-seeds runs it (and writes the other corpora with swarmctl).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <dds/ddsi/ddsi_cdrstream.h>

#include "platform/dds/codec.h"
#include "platform/dds/sealed_codec.h"
#include "trust/revocation.h"
#include "fixtures.h"
#include "mission/announcement.h"
#include "mission/tree_file.h"
#include "sync/mission_state.h"
#include "wire_sample.h"

namespace swarmproof::fuzz {
namespace {

namespace fs = std::filesystem;

void Write(const fs::path& path, const std::vector<uint8_t>& bytes) {
  fs::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "make_seeds: cannot write %s\n", path.c_str());
    std::exit(1);
  }
}

// A fixture state with its first `count` operations done, alternately
// performed and learned.
MissionState StateOf(const Fixture& f, size_t count) {
  MissionState state(f.tree);
  TreeHasher th(f.tree->scheme(), f.tree->algorithm());
  for (size_t k = 0; k < count; ++k) {
    const Status s = state.Complete(th, f.evidence[k], k % 2 ? Origin::kLearned : Origin::kPerformed,
                                    static_cast<RobotId>(k % 2 ? 7 : 1));
    if (!s.ok()) {
      std::fprintf(stderr, "make_seeds: %s\n", s.error().c_str());
      std::exit(1);
    }
  }
  return state;
}

size_t TypeIndex(const char* name) {
  const auto types = WireTypes();
  for (size_t i = 0; i < types.size(); ++i) {
    if (std::string(types[i].name) == name) return i;
  }
  std::fprintf(stderr, "make_seeds: no wire type %s\n", name);
  std::exit(1);
}

std::vector<uint8_t> BigEndianCdr(const uint32_t* ops, const void* sample) {
  dds_ostreamBE_t os;
  dds_ostreamBE_init(&os, 0, 1);
  dds_stream_writeBE(&os, static_cast<const char*>(sample), ops);
  std::vector<uint8_t> bytes(os.x.m_buffer, os.x.m_buffer + os.x.m_index);
  dds_ostreamBE_fini(&os);
  return bytes;
}

// A DATA submessage's serialised payload: encapsulation header, then the
// payload padded to a multiple of 4, the options counting the padding.
std::vector<uint8_t> Encapsulated(size_t type, bool big_endian, std::vector<uint8_t> payload) {
  const auto padding = static_cast<uint8_t>((4 - payload.size() % 4) % 4);
  payload.insert(payload.end(), padding, 0);
  std::vector<uint8_t> out = {static_cast<uint8_t>(type), 0x00, static_cast<uint8_t>(big_endian ? 0x00 : 0x01), 0x00,
                              padding};
  out.insert(out.end(), payload.begin(), payload.end());
  return out;
}

template <typename Message>
void WriteSample(const fs::path& dir, const char* type_name, const std::string& label, const Message& message) {
  auto encoded = dds::Encode(message);
  if (!encoded.ok()) {
    std::fprintf(stderr, "make_seeds: %s does not encode: %s\n", type_name, encoded.error().c_str());
    std::exit(1);
  }
  const size_t type = TypeIndex(type_name);
  const uint32_t* ops = WireTypes()[type].descriptor->m_ops;
  const void* sample = &encoded->sample();
  std::vector<uint8_t> described = {static_cast<uint8_t>(type)};
  DescribeSample(ops, sample, &described);
  Write(dir / "codec_sample" / (label + ".sample"), described);
  Write(dir / "codec_cdr" / (label + "_le.cdr"), Encapsulated(type, false, SerializeSample(ops, sample)));
  Write(dir / "codec_cdr" / (label + "_be.cdr"), Encapsulated(type, true, BigEndianCdr(ops, sample)));
}

void WriteSamples(const fs::path& dir) {
  const Fixture& f0 = GetFixture(0);
  const Fixture& f1 = GetFixture(1);
  WriteSample(dir, "Beacon", "beacon", Beacon{3, f0.tree->root(), 5, {0.75, 1.25}});
  WriteSample(dir, "ProofQuery", "proof_query", ProofQuery{3, 4, f0.tree->root(), 9, 5, 4, {0.75, 1.25}});
  WriteSample(dir, "ProofReply", "proof_reply", ProofReply{4, 3, f0.tree->root(), 9, f0.tree->Prove(5, f0.evidence[5]), {1, 1}});
  WriteSample(dir, "ProofReply", "proof_reply_sha512_location",
              ProofReply{4, 3, f1.tree->root(), 2, f1.tree->Prove(3, f1.evidence[3]), {1, 1}});
  const MissionAnnouncement announcement = SignAnnouncement(1, *f0.tree, FixtureOperatorKey()).value();
  WriteSample(dir, "MissionAnnouncement", "mission_announcement", announcement);
  WriteSample(dir, "Pose", "pose", dds::Pose{2, 100, {1.0, 1.5}, 0.5});
  WriteSample(dir, "SensorEventContent", "sensor_event", dds::SensorEvent{2, 100, "(1,0)"});
  dds::PerceptionReport perception;
  perception.robot = 2;
  perception.tick = 100;
  perception.time_ms = 10000;
  world::Perception& p = perception.sense.perception;
  p.pose = {0.6, 0.4, -1.2};
  p.cell = {1, 0};
  p.obstacles.push_back({world::ObstacleKind::kWall, 0, 0.05, 1.5});
  p.obstacles.push_back({world::ObstacleKind::kRobot, 3, 0.08, -0.3});
  world::VisibleTask task;
  task.colour = "green";
  task.cell = {0, 0};
  task.centre = {0.25, 0.25};
  task.distance_m = 0.4;
  task.bearing_rad = 2.0;
  p.tasks.push_back(task);
  perception.sense.carrying = "magenta";
  WriteSample(dir, "PerceptionContent", "perception", perception);
  perception.sense.carrying.reset();
  perception.sense.delivered = "magenta";
  WriteSample(dir, "PerceptionContent", "perception_delivered", perception);
  WriteSample(dir, "MotionCommandContent", "motion_command_take",
              dds::MotionCommand{2, 100, 0.15, 0.2, WorldAction::kTake, "green", {0, 0}});
  WriteSample(dir, "MotionCommandContent", "motion_command_stop",
              dds::MotionCommand{2, 100, 0, 0, WorldAction::kStop, "", {1.25, 0.75}});
  WriteSample(dir, "MotionCommandContent", "motion_command_ack",
              dds::MotionCommand{2, 101, 0.15, 0, WorldAction::kNone, "", {0, 0}, true});
  WriteSample(dir, "WorldStatus", "world_status", dds::WorldStatusReport{100, 10000, 16, 15, 3, 2, false});
  dds::StatusReport status;
  status.robot = 2;
  status.mission_version = 1;
  status.root = f0.tree->root();
  status.index = 5;
  status.size = 16;
  status.position = {1.0, 1.5};
  status.proofs_sent = 4;
  status.proofs_received = 3;
  status.accepted_at_ms = {1200, 1200, 3400};
  // What swarmctl view draws: heading, controller state, time, exchanges.
  status.theta = 0.5;
  status.controller_state = 1;
  status.time_ms = 3500;
  status.suspensions = 1;
  status.exchanges_total = 4;
  status.exchanges = {{1, 2, 1200, true}, {3, 3, 2000, false}, {1, 4, 3400, true}};
  WriteSample(dir, "RobotStatus", "robot_status", status);
  // A daemon with no mission yet reports an empty root, which Cyclone
  // delivers as a sequence with no buffer: Digest once memcpy'd from null.
  WriteSample(dir, "RobotStatus", "robot_status_no_mission", dds::StatusReport{});
}

void Run(const fs::path& dir) {
  for (size_t f = 0; f < kFixtureCount; ++f) {
    const Fixture& fixture = GetFixture(f);
    for (size_t count : {size_t{0}, size_t{3}, size_t(fixture.tree->size())}) {
      Write(dir / "state_file" / ("fixture" + std::to_string(f) + "_" + std::to_string(count) + ".state"),
            EncodeMissionState(StateOf(fixture, count)));
    }
    const MissionAnnouncement a = SignAnnouncement(f + 1, *fixture.tree, FixtureOperatorKey()).value();
    Write(dir / "announcement_file" / ("fixture" + std::to_string(f) + ".announcement"), EncodeAnnouncement(a));
  }
  WriteSamples(dir);
  // sealed_sample: the first byte picks the kind (sealed_sample_fuzz.cc).
  auto tagged = [](uint8_t kind, std::vector<uint8_t> bytes) {
    bytes.insert(bytes.begin(), kind);
    return bytes;
  };
  const fs::path sealed = dir / "sealed_sample";
  Write(sealed / "credential_robot1", tagged(0, EncodeCredential(FixtureRobot(1).credential)));
  Write(sealed / "revocation", tagged(1, EncodeRevocation(SignRevocation(3, {7, 9}, FixtureOperatorKey()).value())));
  Write(sealed / "content_sensor", tagged(2, dds::ContentBytes(dds::SensorEvent{2, 100, "green#YyT0e5L17kKIkOVk8z0P1w"})));
  Write(sealed / "content_command",
        tagged(2, dds::ContentBytes(dds::MotionCommand{2, 100, 0.15, 0.2, WorldAction::kTake, "green", {0, 0}})));
  Write(sealed / "outsider", tagged(3, std::vector<uint8_t>(64 + 26, 0x11)));
  Write(sealed / "genuine", tagged(4, {}));
}

}  // namespace
}  // namespace swarmproof::fuzz

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds CORPUS_DIR\n");
    return 2;
  }
  swarmproof::fuzz::Run(argv[1]);
  return 0;
}
