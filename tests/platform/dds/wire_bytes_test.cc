// The signed, MACed and boxed bytes of every sealed wire type, and the CDR of
// its encoded sample, against the bytes recorded in wire_bytes.golden: robots of this build and the one
// before must agree on them (a seal made by one opens in the other), and
// receipts and tests hold signatures over them. A change to a description in
// platform/dds/wire_fields.h that moves one byte fails here.
//
// SWARMPROOF_WRITE_GOLDEN=1 writes the file anew instead, for a deliberate
// change of the wire (which then needs a new seal context, lib/trust/seal.h).
#include <gtest/gtest.h>

#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "platform/dds/sealed_codec.h"
#include "tests/platform/dds/wire_samples.h"
#include "tests/support/must.h"

namespace swarmproof::dds {
namespace {

using namespace wire_samples;  // NOLINT: the samples only

std::string Hex(const std::vector<uint8_t>& bytes) {
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string out;
  for (uint8_t b : bytes) {
    out.push_back(kDigits[b >> 4]);
    out.push_back(kDigits[b & 15]);
  }
  return out;
}

template <typename Message>
std::vector<uint8_t> Canonical(const Message& m) {
  auto encoded = Must(Encode(m));
  return CanonicalBytes(encoded.sample());
}

// The XCDR1 payload Cyclone writes for the encoded sample, under a fixed
// seal: what travels on the topic.
template <typename Message>
std::vector<uint8_t> Cdr(const Message& m, const dds_topic_descriptor_t& type) {
  auto encoded = Must(Encode(m));
  auto sample = encoded.sample();
  std::vector<uint8_t> tag(16, 0xab);
  if constexpr (requires { sample.seal; }) sample.seal = {1, 2, 3, {16, 16, tag.data(), false}};
  dds_ostream_t os;
  dds_ostream_init(&os, 0, /*xcdr_version=*/1);
  dds_stream_write(&os, reinterpret_cast<const char*>(&sample), type.m_ops);
  std::vector<uint8_t> bytes(os.m_buffer, os.m_buffer + os.m_index);
  dds_ostream_fini(&os);
  return bytes;
}

// Every byte string the seals cover, and the samples on the wire, by name,
// in a fixed order.
std::vector<std::pair<std::string, std::vector<uint8_t>>> AllBytes() {
  return {
      {"cdr.Beacon", Cdr(SampleBeacon(), swarmproof_wire_Beacon_desc)},
      {"cdr.ProofQuery", Cdr(SampleQuery(), swarmproof_wire_ProofQuery_desc)},
      {"cdr.ProofReply", Cdr(SampleReply(), swarmproof_wire_ProofReply_desc)},
      {"cdr.ProofReply.notice", Cdr(SampleNotice(), swarmproof_wire_ProofReply_desc)},
      {"cdr.Pose", Cdr(SamplePose(), swarmproof_wire_Pose_desc)},
      {"cdr.ChunkRequest", Cdr(SampleChunkRequest(), swarmproof_wire_ChunkRequest_desc)},
      {"cdr.ChunkReply", Cdr(SampleChunkReply(), swarmproof_wire_ChunkReply_desc)},
      {"cdr.RobotStatus", Cdr(SampleStatus(), swarmproof_wire_RobotStatus_desc)},
      {"cdr.WorldStatus", Cdr(SampleWorldStatus(), swarmproof_wire_WorldStatus_desc)},
      {"cdr.SensorEventContent", Cdr(SampleSensorEvent(), swarmproof_wire_SensorEventContent_desc)},
      {"cdr.MotionCommandContent", Cdr(SampleCommand(), swarmproof_wire_MotionCommandContent_desc)},
      {"cdr.PerceptionContent", Cdr(SamplePerception(), swarmproof_wire_PerceptionContent_desc)},
      {"canonical.Beacon", Canonical(SampleBeacon())},
      {"canonical.ProofQuery", Canonical(SampleQuery())},
      {"canonical.ProofReply", Canonical(SampleReply())},
      {"canonical.ProofReply.notice", Canonical(SampleNotice())},
      {"canonical.Pose", Canonical(SamplePose())},
      {"canonical.ChunkRequest", Canonical(SampleChunkRequest())},
      {"canonical.ChunkReply", Canonical(SampleChunkReply())},
      {"canonical.RobotStatus", Canonical(SampleStatus())},
      {"canonical.WorldStatus", Canonical(SampleWorldStatus())},
      {"content.SensorEvent", ContentBytes(SampleSensorEvent())},
      {"content.MotionCommand", ContentBytes(SampleCommand())},
      {"content.Perception", ContentBytes(SamplePerception())},
  };
}

const std::string kGoldenPath = std::string(SWARMPROOF_SOURCE_DIR) + "/tests/platform/dds/wire_bytes.golden";

TEST(SealedBytesTest, SealedBytesAreTheRecordedOnes) {
  const auto all = AllBytes();
  if (std::getenv("SWARMPROOF_WRITE_GOLDEN") != nullptr) {
    std::ofstream out(kGoldenPath);
    for (const auto& [name, bytes] : all) out << name << ' ' << Hex(bytes) << '\n';
    ASSERT_TRUE(out.good());
    GTEST_SKIP() << "wrote " << kGoldenPath;
  }
  std::ifstream in(kGoldenPath);
  ASSERT_TRUE(in.good()) << kGoldenPath;
  std::map<std::string, std::string> golden;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name, hex;
    fields >> name >> hex;
    golden[name] = hex;
  }
  ASSERT_EQ(golden.size(), all.size());
  for (const auto& [name, bytes] : all) {
    ASSERT_TRUE(golden.contains(name)) << name;
    EXPECT_EQ(Hex(bytes), golden[name]) << name;
  }
}

// The samples round-trip through the contents, so that the recorded bytes
// are those of contents that open.
TEST(SealedBytesTest, ContentsParseBack) {
  EXPECT_EQ(ContentBytes(Must(ParseSensorEventContent(ContentBytes(SampleSensorEvent())))),
            ContentBytes(SampleSensorEvent()));
  EXPECT_EQ(ContentBytes(Must(ParseMotionCommandContent(ContentBytes(SampleCommand())))),
            ContentBytes(SampleCommand()));
  EXPECT_EQ(ContentBytes(Must(ParsePerceptionContent(ContentBytes(SamplePerception())))),
            ContentBytes(SamplePerception()));
}

}  // namespace
}  // namespace swarmproof::dds
