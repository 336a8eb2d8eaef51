// Every field of a sealed wire type is inside its seal. Two checks, both
// driven by the descriptions in platform/dds/wire_fields.h and the IDL:
//
//  - each description lists every field of its IDL struct, in IDL order,
//    with the IDL's bounds, held against the type's descriptor (the ops idlc generates from
//    idl/swarmproof.idl), so that no field is left out of a description;
//  - changing each sealed field of a sample in turn changes the signed,
//    MACed or boxed bytes, and only the seal, the box and the radio are
//    outside them.
#include <gtest/gtest.h>

#include <dds/ddsc/dds_opcodes.h>

#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <vector>

#include "platform/dds/wire_fields.h"
#include "tests/platform/dds/wire_samples.h"
#include "tests/support/must.h"

namespace swarmproof::dds {
namespace {

using namespace wire_samples;  // NOLINT: the samples only

// A struct's members, by offset, with their bounds (a sequence's length, a
// string's array; 0 for a scalar) and the members of the element type of a
// sequence of structs.
struct Member {
  static constexpr size_t kUnstated = SIZE_MAX;  // an unsealed field's: the description does not say
  size_t offset = 0;
  size_t bound = 0;
  std::vector<Member> elements;
};

bool Agree(const std::vector<Member>& described, const std::vector<Member>& idl) {
  if (described.size() != idl.size()) return false;
  for (size_t i = 0; i < idl.size(); ++i) {
    const Member& d = described[i];
    if (d.offset != idl[i].offset || !Agree(d.elements, idl[i].elements)) return false;
    if (d.bound != Member::kUnstated && d.bound != idl[i].bound) return false;
  }
  return true;
}

std::string Show(const std::vector<Member>& members) {
  std::string out = "{";
  for (const Member& m : members) {
    out += " " + std::to_string(m.offset);
    if (m.bound != 0) out += "<" + (m.bound == Member::kUnstated ? std::string("?") : std::to_string(m.bound)) + ">";
    if (!m.elements.empty()) out += Show(m.elements);
  }
  return out + " }";
}

// The members as the IDL has them: the top-level instructions of a type's
// ops, each an address instruction naming a member's offset, up to the
// return.
std::vector<Member> IdlMembers(const uint32_t* ops) {
  std::vector<Member> members;
  for (const uint32_t* op = ops; DDS_OP(*op) != DDS_OP_RTS;) {
    if (DDS_OP(*op) != DDS_OP_ADR) {
      ADD_FAILURE() << "an instruction the test does not know: " << *op;
      return members;
    }
    Member m{op[1], 0, {}};
    switch (DDS_OP_TYPE(*op)) {
      case DDS_OP_VAL_1BY:
      case DDS_OP_VAL_2BY:
      case DDS_OP_VAL_4BY:
      case DDS_OP_VAL_8BY:
      case DDS_OP_VAL_BLN:
      case DDS_OP_VAL_STR: op += 2; break;
      case DDS_OP_VAL_BST:
        m.bound = op[2];
        op += 3;
        break;
      case DDS_OP_VAL_EXT: op += op[2] >> 16; break;  // a struct member: the Seal
      case DDS_OP_VAL_BSQ:
        m.bound = op[2];
        switch (DDS_OP_SUBTYPE(*op)) {
          case DDS_OP_VAL_STU: m.elements = IdlMembers(op + (op[4] & 0xffff)); [[fallthrough]];
          case DDS_OP_VAL_BSQ: op += op[4] >> 16; break;
          default: op += 3; break;
        }
        break;
      default: ADD_FAILURE() << "a member type the test does not know: " << DDS_OP_TYPE(*op); return members;
    }
    members.push_back(std::move(m));
  }
  return members;
}

// The members as a description lists them, sealed or not.
class MemberRecorder {
 public:
  explicit MemberRecorder(const void* base) : base_(static_cast<const char*>(base)) {}

  template <typename T>
  void Field(const char*, const T& f, const auto&...) { Add(&f, 0); }
  void Hash(const char*, const swarmproof_wire_Hash& h, const auto&...) { Add(&h, kMaxHashLength); }
  template <typename Sequence>
  void Hashes(const char*, const Sequence& seq, size_t bound, const auto&...) { Add(&seq, bound); }
  template <typename Sequence>
  void Octets(const char*, const Sequence& seq, size_t bound, const auto&...) { Add(&seq, bound); }
  template <typename Sequence>
  void Seq(const char*, const Sequence& seq, size_t bound, const auto&...) {
    using E = std::remove_cvref_t<decltype(*seq._buffer)>;
    Add(&seq, bound);
    if constexpr (!std::is_arithmetic_v<E>) members_.back().elements = Described<E>();
  }
  template <size_t N>
  void Text(const char*, const char (&text)[N], const auto&...) { Add(&text, N); }
  // A radio sequence's elements are messages with descriptions of their own.
  template <typename T>
  void Unsealed(const char*, const T& f) {
    Add(&f, Member::kUnstated);
    if constexpr (requires { *f._buffer; }) {
      using E = std::remove_cvref_t<decltype(*f._buffer)>;
      if constexpr (!std::is_arithmetic_v<E>) members_.back().elements = Described<E>();
    }
  }

  template <typename Wire>
  static std::vector<Member> Described() {
    const Wire s{};
    MemberRecorder r(&s);
    Fields(r, s);
    return r.members_;
  }

 private:
  void Add(const void* field, size_t bound) {
    members_.push_back({static_cast<size_t>(static_cast<const char*>(field) - base_), bound, {}});
  }
  const char* base_;
  std::vector<Member> members_;
};

template <typename Wire>
void ExpectDescribesIdl(const dds_topic_descriptor_t& type) {
  SCOPED_TRACE(type.m_typename);
  const std::vector<Member> idl = IdlMembers(type.m_ops);
  const std::vector<Member> described = MemberRecorder::Described<Wire>();
  EXPECT_FALSE(idl.empty());
  EXPECT_TRUE(Agree(described, idl)) << "described " << Show(described) << ", the IDL has " << Show(idl);
}

TEST(SealedFieldsTest, EachDescriptionListsEveryIdlFieldInOrderWithItsBound) {
  ExpectDescribesIdl<swarmproof_wire_Beacon>(swarmproof_wire_Beacon_desc);
  ExpectDescribesIdl<swarmproof_wire_ProofQuery>(swarmproof_wire_ProofQuery_desc);
  ExpectDescribesIdl<swarmproof_wire_ProofReply>(swarmproof_wire_ProofReply_desc);
  ExpectDescribesIdl<swarmproof_wire_Pose>(swarmproof_wire_Pose_desc);
  ExpectDescribesIdl<swarmproof_wire_ChunkRequest>(swarmproof_wire_ChunkRequest_desc);
  ExpectDescribesIdl<swarmproof_wire_ChunkReply>(swarmproof_wire_ChunkReply_desc);
  ExpectDescribesIdl<swarmproof_wire_RobotStatus>(swarmproof_wire_RobotStatus_desc);
  ExpectDescribesIdl<swarmproof_wire_WorldStatus>(swarmproof_wire_WorldStatus_desc);
  ExpectDescribesIdl<swarmproof_wire_SensorEvent>(swarmproof_wire_SensorEvent_desc);
  ExpectDescribesIdl<swarmproof_wire_Perception>(swarmproof_wire_Perception_desc);
  ExpectDescribesIdl<swarmproof_wire_MotionCommand>(swarmproof_wire_MotionCommand_desc);
  ExpectDescribesIdl<swarmproof_wire_SensorEventContent>(swarmproof_wire_SensorEventContent_desc);
  ExpectDescribesIdl<swarmproof_wire_PerceptionContent>(swarmproof_wire_PerceptionContent_desc);
  ExpectDescribesIdl<swarmproof_wire_MotionCommandContent>(swarmproof_wire_MotionCommandContent_desc);
}

// Changes the sealed field number `target` (counted in description order,
// a sequence of structs counting each field of its last element) of a
// sample whose sequences and texts are non-empty, and counts the fields.
// Writes through the sample's borrowed buffers: they belong to the test's
// own messages.
template <typename Sequence>
auto& Last(Sequence& seq) {
  return seq._buffer[seq._length - 1];
}

class FieldChanger {
 public:
  explicit FieldChanger(int target) : target_(target) {}

  void Field(const char* name, uint8_t& f, const auto&...) { Change(name, [&] { f ^= 1; }); }
  void Field(const char* name, bool& f, const auto&...) { Change(name, [&] { f = !f; }); }
  void Field(const char* name, uint32_t& f, const auto&...) { Change(name, [&] { f ^= 1; }); }
  void Field(const char* name, int32_t& f, const auto&...) { Change(name, [&] { f ^= 1; }); }
  void Field(const char* name, uint64_t& f, const auto&...) { Change(name, [&] { f ^= 1; }); }
  void Field(const char* name, double& f, const auto&...) { Change(name, [&] { f += 1; }); }
  void Hash(const char* name, swarmproof_wire_Hash& h, const auto&...) {
    Change(name, [&] { h._buffer[h._length - 1] ^= 1; }, h._length > 0);
  }
  void Hashes(const char* name, dds_sequence_swarmproof_wire_Hash& seq, size_t, const auto&...) {
    Change(name, [&] { Last(seq)._buffer[0] ^= 1; }, seq._length > 0);
  }
  void Octets(const char* name, dds_sequence_octet& seq, size_t, const auto&...) {
    Change(name, [&] { Last(seq) ^= 1; }, seq._length > 0);
  }
  template <typename Sequence>
  void Seq(const char* name, Sequence& seq, size_t, const auto&...) {
    using E = std::remove_cvref_t<decltype(*seq._buffer)>;
    if constexpr (std::is_arithmetic_v<E>) {
      Change(name, [&] { Last(seq) ^= 1; }, seq._length > 0);
    } else {
      if (seq._length == 0) ADD_FAILURE() << name << " is empty in the sample";
      if (seq._length > 0) Fields(*this, Last(seq));
    }
  }
  template <size_t N>
  void Text(const char* name, char (&text)[N], const auto&...) {
    Change(name, [&] { text[0] ^= 1; }, text[0] != '\0');
  }
  template <typename T>
  void Unsealed(const char* name, T&) {
    unsealed_.insert(name);
  }

  int count() const { return count_; }
  const std::string& changed() const { return changed_; }
  const std::set<std::string>& unsealed() const { return unsealed_; }

 private:
  template <typename F>
  void Change(const char* name, F change, bool changeable = true) {
    if (count_++ != target_) return;
    if (!changeable) {
      ADD_FAILURE() << name << " is empty in the sample: nothing to change";
      return;
    }
    change();
    changed_ = name;
  }
  int target_;
  int count_ = 0;
  std::string changed_;
  std::set<std::string> unsealed_;
};

// For each sealed field of the sample `make` builds, the bytes `bytes_of`
// makes of its encoded sample change when that field does. `bytes_of` takes
// the sample as the description visits it (the wire type, or the content
// type of a box).
template <typename Make, typename BytesOf>
void ExpectEveryFieldSealed(Make make, BytesOf bytes_of, const std::set<std::string>& unsealed) {
  auto message = make();
  auto encoded = Must(Encode(message));
  auto sample = encoded.sample();
  const std::vector<uint8_t> before = bytes_of(sample);
  FieldChanger counter(-1);
  Fields(counter, sample);
  EXPECT_EQ(counter.unsealed(), unsealed) << "fields outside the seal";
  EXPECT_GT(counter.count(), 0);
  for (int k = 0; k < counter.count(); ++k) {
    auto fresh = make();
    auto fresh_encoded = Must(Encode(fresh));
    auto changed = fresh_encoded.sample();
    FieldChanger changer(k);
    Fields(changer, changed);
    SCOPED_TRACE(changer.changed());
    EXPECT_FALSE(changer.changed().empty()) << "field " << k << " not changed";
    EXPECT_NE(bytes_of(changed), before) << "a change to " << changer.changed() << " leaves the sealed bytes alone";
  }
}

template <typename Make>
void ExpectCanonicalCovers(Make make) {
  ExpectEveryFieldSealed(make, [](const auto& s) { return FieldBytes(s); }, {"seal"});
}

template <typename Make>
void ExpectBoxCovers(Make make) {
  ExpectEveryFieldSealed(make, [](const auto& s) { return BoxedBytes(s); }, {});
}

TEST(SealedFieldsTest, EverySignedAndMacedFieldIsInTheCanonicalBytes) {
  ExpectCanonicalCovers(SampleBeacon);
  ExpectCanonicalCovers(SampleQuery);
  ExpectCanonicalCovers(SampleReply);
  ExpectCanonicalCovers(SamplePose);
  ExpectCanonicalCovers(SampleChunkRequest);
  ExpectCanonicalCovers(SampleChunkReply);
  ExpectCanonicalCovers(SampleStatus);
  ExpectCanonicalCovers(SampleWorldStatus);
}

TEST(SealedFieldsTest, EveryBoxedFieldIsInTheBox) {
  ExpectBoxCovers(SampleSensorEvent);
  ExpectBoxCovers(SamplePerception);
  ExpectBoxCovers(SampleCommand);
}

// A boxed sample's clear robot id is the box's header, which its tag covers;
// its seal, its box and the radio's messages (each under its own seal) are
// the only fields outside.
template <typename Wire>
void ExpectBoxHeaderCovers(const std::set<std::string>& unsealed) {
  Wire sample{};
  sample.robot = 7;
  const std::vector<uint8_t> before = FieldBytes(sample);
  FieldChanger changer(0);
  Fields(changer, sample);
  EXPECT_EQ(changer.count(), 1);
  EXPECT_EQ(changer.unsealed(), unsealed);
  EXPECT_NE(FieldBytes(sample), before);
}

TEST(SealedFieldsTest, ABoxedSampleBindsItsClearFieldsToTheBox) {
  ExpectBoxHeaderCovers<swarmproof_wire_SensorEvent>({"seal", "box"});
  ExpectBoxHeaderCovers<swarmproof_wire_Perception>({"seal", "box", "heard_beacons", "heard_queries", "heard_replies"});
  ExpectBoxHeaderCovers<swarmproof_wire_MotionCommand>({"seal", "box", "beacon", "queries", "replies"});
}

}  // namespace
}  // namespace swarmproof::dds
