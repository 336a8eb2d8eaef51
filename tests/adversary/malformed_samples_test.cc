#include "tests/tampered-robot/malformed_samples.h"

#include <gtest/gtest.h>

#include <set>

#include "platform/dds/codec.h"

namespace swarmproof {
namespace {

TEST(MalformedSamplesTest, TheCodecRefusesEveryOneWithAReason) {
  Digest root;
  {
    uint8_t b[32];
    for (int i = 0; i < 32; ++i) b[i] = static_cast<uint8_t>(i);
    root = Digest({b, 32});
  }
  MalformedSamples m(9, root, 16, {0.5, 0.5});
  ASSERT_GE(m.samples().size(), 15u);
  std::set<std::string> reasons;
  for (const MalformedSample& s : m.samples()) {
    SCOPED_TRACE(s.what);
    std::string why;
    if (const auto* b = std::get_if<swarmproof_wire_Beacon>(&s.sample)) {
      auto d = dds::Decode(*b);
      ASSERT_FALSE(d.ok());
      why = d.error();
    } else if (const auto* q = std::get_if<swarmproof_wire_ProofQuery>(&s.sample)) {
      auto d = dds::Decode(*q);
      ASSERT_FALSE(d.ok());
      why = d.error();
    } else if (const auto* r = std::get_if<swarmproof_wire_ProofReply>(&s.sample)) {
      auto d = dds::Decode(*r);
      ASSERT_FALSE(d.ok());
      why = d.error();
    }
    EXPECT_FALSE(why.empty());
    EXPECT_EQ(why.find('\n'), std::string::npos) << "one line";
    reasons.insert(why);
  }
  // NaN and infinite positions of one type share their reason.
  EXPECT_GE(reasons.size(), m.samples().size() - 2) << "the samples break different rules";
}

// The same samples with the one broken field repaired decode: each breaks
// exactly the rule it says.
TEST(MalformedSamplesTest, OnlyTheBrokenRuleIsWrong) {
  uint8_t b[32] = {1};
  const Digest root({b, 32});
  MalformedSamples m(9, root, 16, {0.5, 0.5});
  swarmproof_wire_ProofReply reply = std::get<swarmproof_wire_ProofReply>(m.samples().back().sample);
  ASSERT_FALSE(dds::Decode(reply).ok());
  reply.x = 0.5;  // the last sample's broken rule: a NaN position
  EXPECT_TRUE(dds::Decode(reply).ok()) << dds::Decode(reply).error();
  swarmproof_wire_Beacon beacon = std::get<swarmproof_wire_Beacon>(m.samples()[2].sample);
  ASSERT_FALSE(dds::Decode(beacon).ok());
  beacon.x = 0.5;
  EXPECT_TRUE(dds::Decode(beacon).ok());
}

}  // namespace
}  // namespace swarmproof
