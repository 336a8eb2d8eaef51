// One message of every sealed wire type, with every optional and sequence
// field non-empty and every scalar distinct from its neighbours, so that a
// field left out of, or moved within, the signed, MACed or boxed bytes
// changes them. Shared by the tests of those bytes.
#ifndef SWARMPROOF_TESTS_PLATFORM_DDS_WIRE_SAMPLES_H_
#define SWARMPROOF_TESTS_PLATFORM_DDS_WIRE_SAMPLES_H_

#include <cstdint>
#include <vector>

#include "platform/dds/codec.h"

namespace swarmproof::dds::wire_samples {

inline Digest DigestOf(uint8_t seed, size_t size = 32) {
  std::vector<uint8_t> bytes(size);
  for (size_t i = 0; i < size; ++i) bytes[i] = static_cast<uint8_t>(seed + 11 * i);
  return Digest(bytes);
}

inline Beacon SampleBeacon() { return Beacon{7, DigestOf(1), 41, {1.25, -2.5}}; }

inline ProofQuery SampleQuery() { return ProofQuery{7, 9, DigestOf(2), 1234, 17, 5, {0.75, 3.5}, true}; }

inline ProofReply SampleReply() {
  ProofReply r;
  r.from = 9;
  r.to = 7;
  r.root = DigestOf(3);
  r.query_id = 1234;
  r.proof.evidence = {DigestOf(4), DigestOf(5), DigestOf(6)};
  r.proof.inclusion = {5, 11, {DigestOf(7), DigestOf(8), DigestOf(9)}};
  r.position = {-0.5, 4.25};
  r.kind = ReplyKind::kProof;
  r.retry_after_ms = 250;
  return r;
}

inline ProofReply SampleNotice() {
  ProofReply r;
  r.from = 9;
  r.to = 7;
  r.root = DigestOf(10);
  r.query_id = 99;
  r.proof.inclusion = {3, 8, {}};
  r.position = {2.0, 1.0};
  r.kind = ReplyKind::kBusy;
  r.retry_after_ms = 750;
  return r;
}

inline Pose SamplePose() { return Pose{7, 8080, {1.5, 2.75}, -0.625}; }

inline ChunkRequest SampleChunkRequest() { return ChunkRequest{1001, 1002, DigestOf(11), 3, 6}; }

inline ChunkReply SampleChunkReply() {
  ChunkReply r{1002, 1001, DigestOf(12), {}};
  r.chunk.chunk_log2 = 1;
  r.chunk.index = 2;
  r.chunk.tree_size = 9;
  const Digest a = DigestOf(13), b = DigestOf(14);
  r.chunk.leaves.assign(a.data(), a.data() + a.size());
  r.chunk.leaves.insert(r.chunk.leaves.end(), b.data(), b.data() + b.size());
  r.chunk.path = {DigestOf(15), DigestOf(16)};
  return r;
}

inline StatusReport SampleStatus() {
  StatusReport s;
  s.robot = 7;
  s.mission_version = 3;
  s.root = DigestOf(17);
  s.index = 4;
  s.size = 12;
  s.position = {0.5, 0.25};
  s.proofs_sent = 21;
  s.proofs_received = 22;
  s.proofs_rejected = 23;
  s.paper_bytes_sent = 24;
  s.bytes_sent = 25;
  s.operations_performed = 26;
  s.messages_received = 27;
  s.samples_refused = 28;
  s.finished_ms = 29;
  s.accepted_at_ms = {101, 102};
  s.refused_version = 2;
  s.refused_root = DigestOf(18);
  s.refused_reason = "not signed by the operator";
  s.theta = 1.125;
  s.controller_state = 3;
  s.time_ms = 5005;
  s.suspensions = 1;
  s.exchanges_total = 6;
  s.exchanges = {{9, 4, 4004, true}, {10, 5, 4500, false}};
  s.proof_bytes_sent = 640;
  s.overheard_accepted = 2;
  s.notices_sent = 3;
  s.sent_at_ms = {201, 202};
  s.sent_bytes = {96, 128};
  return s;
}

inline WorldStatusReport SampleWorldStatus() { return WorldStatusReport{900, 45000, 5, 4, 3, 2, true}; }

inline SensorEvent SampleSensorEvent() { return SensorEvent{7, 8081, "green#x1"}; }

inline MotionCommand SampleCommand() {
  return MotionCommand{7, 8082, 0.125, -0.375, WorldAction::kTake, "green", {1.75, 0.25}, true};
}

inline PerceptionReport SamplePerception() {
  PerceptionReport p;
  p.robot = 7;
  p.tick = 8083;
  p.time_ms = 40415;
  world::Perception& w = p.sense.perception;
  w.pose = {1.0, 2.0, 0.5};
  w.cell = {2, -4};
  w.in_target = true;
  world::Obstacle o1, o2;
  o1.distance_m = 0.125;
  o1.bearing_rad = 0.25;
  o2.distance_m = 0.375;
  o2.bearing_rad = -0.5;
  w.obstacles.push_back(o1);
  w.obstacles.push_back(o2);
  world::VisibleTask t1, t2;
  t1.colour = "red";
  t1.cell = {1, 3};
  t1.centre = {0.75, 1.75};
  t1.distance_m = 0.625;
  t1.bearing_rad = 1.5;
  t2.colour = "blue";
  t2.cell = {-2, 5};
  t2.centre = {-0.75, 2.75};
  t2.distance_m = 0.875;
  t2.bearing_rad = -1.25;
  w.tasks.push_back(t1);
  w.tasks.push_back(t2);
  p.sense.carrying = "yellow";
  p.sense.delivered = "purple";
  p.sense.stopped = true;
  p.sense.target_centre = {1.25, 1.75};
  p.sense.cell_size_m = 0.5;
  return p;
}

}  // namespace swarmproof::dds::wire_samples

#endif  // SWARMPROOF_TESTS_PLATFORM_DDS_WIRE_SAMPLES_H_
