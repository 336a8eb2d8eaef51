// WireSize (lib/sync/messages.h) against what the codec and Cyclone put on
// the wire. WireSize documents "its XCDR1 encoding as the IDL types define
// it": the 4-byte encapsulation header plus the XCDR1 payload. Each peer
// message is encoded by the codec and serialised twice: by Cyclone's stream
// writer with the type's own ops (XCDR1), and by a real writer whose sample
// is taken back as serialised data (dds_takecdr), which is what a DATA
// submessage carries. Both must equal WireSize, for every peer message type
// and the edge cases of a reply: empty and longest path, SHA-256 and SHA-512
// digests, with and without a location hash.
#include <gtest/gtest.h>

#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "platform/dds/codec.h"
#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "sync/messages.h"
#include "tests/support/test_domain.h"
#include "tests/support/must.h"

namespace swarmproof::dds {
namespace {

using std::chrono::milliseconds;

constexpr uint32_t kXcdr1 = 1;          // Cyclone's CDR_ENC_VERSION_1
constexpr size_t kEncapsulationHeader = 4;

Digest MakeDigest(size_t size, uint8_t seed) {
  std::vector<uint8_t> bytes(size);
  for (size_t i = 0; i < size; ++i) bytes[i] = static_cast<uint8_t>(seed + 7 * i);
  return Digest(bytes);
}

Beacon MakeBeacon(size_t digest) {
  Beacon b;
  b.from = 3;
  b.root = MakeDigest(digest, 1);
  b.index = 5;
  b.position = {0.25, 2.0};
  return b;
}

ProofQuery MakeQuery(size_t digest) {
  ProofQuery q;
  q.from = 3;
  q.to = 4;
  q.root = MakeDigest(digest, 2);
  q.query_id = 9;
  q.start = 2;
  q.count = 8;
  q.position = {1.0, 1.5};
  return q;
}

// A reply of operation `index` of a tree of `size` operations, with a path
// of the right length for them.
ProofReply MakeReply(size_t digest, uint64_t index, uint64_t size, bool with_location) {
  ProofReply r;
  r.from = 4;
  r.to = 3;
  r.root = MakeDigest(digest, 3);
  r.query_id = 9;
  r.proof.evidence.h_s = MakeDigest(digest, 4);
  r.proof.evidence.h_a = MakeDigest(digest, 5);
  if (with_location) r.proof.evidence.h_l = MakeDigest(digest, 6);
  r.proof.inclusion.index = index;
  r.proof.inclusion.size = size;
  const size_t length = InclusionPathLength(index, size);
  for (size_t i = 0; i < length; ++i) r.proof.inclusion.path.push_back(MakeDigest(digest, static_cast<uint8_t>(10 + i)));
  r.position = {2.0, 0.5};
  return r;
}

// Cyclone's serialiser on the encoded sample: header + XCDR1 payload.
template <typename Wire>
size_t StreamSize(const Wire& sample) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, kXcdr1);
  dds_stream_write(&os, reinterpret_cast<const char*>(&sample), WireTraits<Wire>::Descriptor()->m_ops);
  const size_t size = kEncapsulationHeader + os.m_index;
  dds_ostream_fini(&os);
  return size;
}

// What Cyclone serialised for the sample a real writer wrote (in-process
// delivery keeps the writer's serialised data), as the bench measures it.
template <typename Wire>
std::optional<size_t> WrittenSize(Writer<Wire>& writer, Reader<Wire>& reader, const Wire& sample) {
  if (!writer.Write(sample).ok()) return std::nullopt;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  while (std::chrono::steady_clock::now() < deadline) {
    struct ddsi_serdata* sd = nullptr;
    dds_sample_info_t info;
    if (dds_takecdr(reader.handle(), &sd, 1, &info, DDS_ANY_STATE) == 1) {
      std::optional<size_t> size;
      if (info.valid_data) size = ddsi_serdata_size(sd);
      ddsi_serdata_unref(sd);
      if (size) return size;
      continue;
    }
    std::this_thread::sleep_for(milliseconds(2));
  }
  return std::nullopt;
}

class WireSizeTest : public ::testing::Test {
 protected:
  WireSizeTest()
      : domain_(Must(Domain::Create(TestDomain(0)))),
        beacon_topic_(Must(Topic<swarmproof_wire_Beacon>::Create(domain_.participant()))),
        query_topic_(Must(Topic<swarmproof_wire_ProofQuery>::Create(domain_.participant()))),
        reply_topic_(Must(Topic<swarmproof_wire_ProofReply>::Create(domain_.participant()))),
        beacon_writer_(Must(ContractWriter(beacon_topic_))),
        beacon_reader_(Must(ContractReader(beacon_topic_))),
        query_writer_(Must(ContractWriter(query_topic_))),
        query_reader_(Must(ContractReader(query_topic_))),
        reply_writer_(Must(ContractWriter(reply_topic_))),
        reply_reader_(Must(ContractReader(reply_topic_))) {
    EXPECT_TRUE(WaitForMatched(beacon_writer_, 1, milliseconds(5000)));
    EXPECT_TRUE(WaitForMatched(query_writer_, 1, milliseconds(5000)));
    EXPECT_TRUE(WaitForMatched(reply_writer_, 1, milliseconds(5000)));
  }

  // The sizes with seals of every tag length that travels (none, a
  // Poly1305 tag, an Ed25519 signature); WireSize is the sealless one's
  // less the empty seal's fields.
  template <typename Message, typename Wire>
  void Check(const Message& m, Writer<Wire>& writer, Reader<Wire>& reader) {
    auto encoded = Must(Encode(m));
    for (size_t tag : {size_t{0}, size_t{16}, size_t{64}}) {
      SCOPED_TRACE(tag);
      Wire sample = encoded.sample();
      std::vector<uint8_t> bytes(tag, 0xab);
      sample.seal = {1, 2, 3, {static_cast<uint32_t>(tag), static_cast<uint32_t>(tag), bytes.data(), false}};
      const size_t expected = SealedWireSize(PeerMessage{m}, tag);
      EXPECT_EQ(StreamSize(sample), expected);
      EXPECT_EQ(WrittenSize(writer, reader, sample), std::optional<size_t>(expected));
    }
    EXPECT_EQ(WireSize(PeerMessage{m}) + 8 * 3 + 4, SealedWireSize(PeerMessage{m}, 0) - Padding(m));
  }

  // Alignment before the seal's first u64 (the messages end on a double or
  // a u32 count + octets).
  template <typename Message>
  static size_t Padding(const Message& m) {
    const size_t payload = WireSize(PeerMessage{m}) - 4;
    return (8 - payload % 8) % 8;
  }

  void CheckBeacon(const Beacon& b) { Check(b, beacon_writer_, beacon_reader_); }
  void CheckQuery(const ProofQuery& q) { Check(q, query_writer_, query_reader_); }
  void CheckReply(const ProofReply& r) { Check(r, reply_writer_, reply_reader_); }

  Domain domain_;
  Topic<swarmproof_wire_Beacon> beacon_topic_;
  Topic<swarmproof_wire_ProofQuery> query_topic_;
  Topic<swarmproof_wire_ProofReply> reply_topic_;
  Writer<swarmproof_wire_Beacon> beacon_writer_;
  Reader<swarmproof_wire_Beacon> beacon_reader_;
  Writer<swarmproof_wire_ProofQuery> query_writer_;
  Reader<swarmproof_wire_ProofQuery> query_reader_;
  Writer<swarmproof_wire_ProofReply> reply_writer_;
  Reader<swarmproof_wire_ProofReply> reply_reader_;
};

TEST_F(WireSizeTest, Beacon) {
  for (size_t digest : {32u, 64u}) {
    SCOPED_TRACE(digest);
    CheckBeacon(MakeBeacon(digest));
  }
}

TEST_F(WireSizeTest, ProofQuery) {
  for (size_t digest : {32u, 64u}) {
    SCOPED_TRACE(digest);
    CheckQuery(MakeQuery(digest));
  }
}

TEST_F(WireSizeTest, ProofReplyEveryPathLengthDigestAndLocation) {
  struct Shape {
    uint64_t index;
    uint64_t size;
  };
  const Shape shapes[] = {
      {0, 1},                 // empty path
      {1, 2},                 // one hash
      {4, 5},                 // a promoted leaf: one hash in a tree of 5
      {2, 5},                 // three hashes
      {0, 16},                // four
      {(1u << 24) - 1, 1u << 24},  // the longest path there is, 24 hashes
  };
  for (size_t digest : {32u, 64u}) {
    for (bool location : {false, true}) {
      for (const Shape& s : shapes) {
        const ProofReply r = MakeReply(digest, s.index, s.size, location);
        SCOPED_TRACE("digest " + std::to_string(digest) + (location ? " with" : " without") + " location, path " +
                     std::to_string(r.proof.inclusion.path.size()));
        CheckReply(r);
      }
    }
  }
}

TEST_F(WireSizeTest, TheLongestPathIsTheBound) {
  const ProofReply r = MakeReply(64, 0, 1u << 24, true);
  EXPECT_EQ(r.proof.inclusion.path.size(), kMaxPathLength);
  CheckReply(r);
}

// The control: sizes differ where the layout says they must, so the checks
// above are not comparing two constants.
TEST(WireSizeArithmeticTest, GrowsByEachHashAndItsLength) {
  // Two more 32-byte hashes are 2 x (4 + 32) bytes, a multiple of 8, so the
  // padding before the trailing doubles does not change.
  const ProofReply one = MakeReply(32, 1, 2, false);
  const ProofReply three = MakeReply(32, 0, 8, false);
  EXPECT_EQ(WireSize(PeerMessage{three}) - WireSize(PeerMessage{one}), 2 * (4u + 32u));
  const ProofReply located = MakeReply(32, 1, 2, true);
  EXPECT_EQ(WireSize(PeerMessage{located}) - WireSize(PeerMessage{one}), 32u);
  EXPECT_GT(WireSize(PeerMessage{MakeBeacon(64)}), WireSize(PeerMessage{MakeBeacon(32)}));
}

}  // namespace
}  // namespace swarmproof::dds
