// The DDS contract table (platform/dds/topics.h) and the endpoints made from
// it (platform/dds/contract.h): every topic type of the IDL has one row, the
// QoS made from a row is what the row says, transient-local only for the
// mission, and over real DDS a writer and a reader of every type made by
// contract match where their partitions meet and only there.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "platform/dds/topics.h"
#include "tests/support/test_domain.h"
#include "tests/support/must.h"

namespace swarmproof::dds {
namespace {

using std::chrono::milliseconds;

using AllWireTypes =
    std::tuple<swarmproof_wire_Beacon, swarmproof_wire_ProofQuery, swarmproof_wire_ProofReply,
               swarmproof_wire_MissionAnnouncement, swarmproof_wire_MissionHead, swarmproof_wire_ChunkRequest,
               swarmproof_wire_ChunkReply, swarmproof_wire_Credential, swarmproof_wire_Revocation,
               swarmproof_wire_Pose, swarmproof_wire_SensorEvent,
               swarmproof_wire_Perception, swarmproof_wire_MotionCommand, swarmproof_wire_RobotStatus,
               swarmproof_wire_WorldStatus, swarmproof_wire_PerformanceRecord>;

// The struct names of the IDL that are topics: every struct that no other
// struct uses as a member (SensedObstacle and SensedTask are parts of a
// Perception).
std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::set<std::string> IdlTopicTypes() {
  std::string idl = ReadFile(SWARMPROOF_SOURCE_DIR "/idl/swarmproof.idl");
  // Comments may name types; only declarations count.
  idl = std::regex_replace(idl, std::regex("//[^\n]*"), "");
  std::set<std::string> structs;
  const std::regex declaration(R"(struct\s+(\w+)\s*\{)");
  for (auto it = std::sregex_iterator(idl.begin(), idl.end(), declaration); it != std::sregex_iterator(); ++it) {
    structs.insert((*it)[1]);
  }
  std::set<std::string> topics;
  for (const std::string& s : structs) {
    const std::regex used_as_member("[<\\s]" + s + R"(\s*[>,]|\n\s*)" + s + R"(\s+\w+\s*;)");
    // The *Content types travel encrypted inside a topic's box, not as topics.
    const bool content = s.size() > 7 && s.ends_with("Content");
    // The peer messages are topics of their own and also ride, whole,
    // inside the Perception and the MotionCommand (the bridge's radio).
    const bool also_topic = s == "Beacon" || s == "ProofQuery" || s == "ProofReply";
    if (!content && (also_topic || !std::regex_search(idl, used_as_member))) topics.insert("swarmproof_" + s);
  }
  return topics;
}

TEST(ContractTest, EveryTopicTypeOfTheIdlHasExactlyOneRow) {
  const std::set<std::string> idl = IdlTopicTypes();
  ASSERT_GE(idl.size(), 10u) << "the IDL parse found too few types";
  EXPECT_EQ(idl.count("swarmproof_SensedObstacle"), 0u);
  std::multiset<std::string> rows;
  for (const WireContract& c : kWireContracts) rows.insert(c.topic_name);
  EXPECT_EQ(std::set<std::string>(rows.begin(), rows.end()), idl);
  for (const std::string& name : rows) EXPECT_EQ(rows.count(name), 1u) << name << " has more than one row";
  EXPECT_EQ(std::tuple_size_v<AllWireTypes>, std::size(kWireContracts));
}

TEST(ContractTest, EachTypesTraitsCarryTheRowOfItsTopic) {
  std::apply(
      [](auto... wire) {
        auto check = [](auto w) {
          using T = decltype(w);
          const WireContract& c = WireTraits<T>::kContract;
          EXPECT_STREQ(c.topic_name, WireTraits<T>::kTopicName);
          const auto row = std::find_if(std::begin(kWireContracts), std::end(kWireContracts),
                                        [&](const WireContract& r) { return std::string(r.topic_name) == c.topic_name; });
          ASSERT_NE(row, std::end(kWireContracts)) << c.topic_name << " is not in kWireContracts";
          EXPECT_EQ(row->qos, c.qos) << c.topic_name;
          EXPECT_EQ(row->partitions, c.partitions) << c.topic_name;
        };
        (check(wire), ...);
      },
      AllWireTypes{});
}

// Every seal channel is one row's, and a row whose seal or sender differs
// from its channel's would not compile (SealAgrees, in the traits).
TEST(ContractTest, EverySealChannelHasExactlyOneRowThatAgreesWithIt) {
  std::multiset<Channel> channels;
  for (const WireContract& c : kWireContracts) {
    SCOPED_TRACE(c.topic_name);
    EXPECT_TRUE(SealAgrees(c));
    if (c.channel) channels.insert(*c.channel);
  }
  for (size_t i = 1; i <= kChannelCount; ++i) EXPECT_EQ(channels.count(static_cast<Channel>(i)), 1u) << i;
  EXPECT_EQ(channels.size(), kChannelCount);
  const WireContract beacon = WireTraits<swarmproof_wire_Beacon>::kContract;
  WireContract wrong = beacon;
  wrong.seal = SealKind::kMac;
  EXPECT_FALSE(SealAgrees(wrong)) << "a MAC for a signed channel";
  wrong = beacon;
  wrong.sender = Role::kBridge;
  EXPECT_FALSE(SealAgrees(wrong)) << "a sender the channel refuses";
  wrong = beacon;
  wrong.channel = Channel::kPose;
  EXPECT_FALSE(SealAgrees(wrong)) << "another topic's channel";
  wrong = beacon;
  wrong.seal = SealKind::kStatement;
  EXPECT_FALSE(SealAgrees(wrong)) << "a statement with a channel";
}

TEST(ContractTest, TheQosMadeFromARowIsWhatTheRowSaysAndTransientLocalOnlyForTheMissionAndTrust) {
  for (const WireContract& c : kWireContracts) {
    SCOPED_TRACE(c.topic_name);
    const Qos qos = Qos::Of(c.qos);
    dds_reliability_kind_t reliability;
    dds_duration_t blocking;
    ASSERT_TRUE(dds_qget_reliability(qos.get(), &reliability, &blocking));
    dds_durability_kind_t durability;
    ASSERT_TRUE(dds_qget_durability(qos.get(), &durability));
    dds_history_kind_t history;
    int32_t depth = 0;
    ASSERT_TRUE(dds_qget_history(qos.get(), &history, &depth));

    EXPECT_EQ(reliability == DDS_RELIABILITY_BEST_EFFORT, c.qos.preset == QosSpec::Preset::kBestEffortLatest);
    EXPECT_EQ(history, DDS_HISTORY_KEEP_LAST);
    EXPECT_EQ(depth, c.qos.depth);
    EXPECT_GE(depth, 1);
    // Documented in topics.h: the mission, the credentials, the
    // revocations and the performance records are what a late joiner must
    // still get; any other old sample is worthless or harmful.
    const std::string name = c.topic_name;
    const bool mission = name == "swarmproof_MissionAnnouncement" || name == "swarmproof_MissionHead" ||
                         name == "swarmproof_Credential" || name == "swarmproof_Revocation" ||
                         name == "swarmproof_PerformanceRecord";
    EXPECT_EQ(durability == DDS_DURABILITY_TRANSIENT_LOCAL, mission);
    // Chunk traffic is swarm-wide (a late joiner fetches from whoever holds
    // the tree) but volatile: an old request or chunk is worth nothing.
    const bool chunks = name == "swarmproof_ChunkRequest" || name == "swarmproof_ChunkReply";
    if (mission || name == "swarmproof_ChunkRequest") {
      EXPECT_EQ(c.partitions, PartitionRule::kMission);
    }
    if (name == "swarmproof_ChunkReply") {
      EXPECT_EQ(c.partitions, PartitionRule::kAsker);  // to the asker alone
    }
    if (chunks) {
      EXPECT_EQ(c.qos.preset, QosSpec::Preset::kReliable);
    }
    // Queries and replies never move with the robot (docs/scale.md).
    if (name == "swarmproof_ProofQuery" || name == "swarmproof_ProofReply") {
      EXPECT_EQ(c.partitions, PartitionRule::kPeers);
    }
  }
}

TEST(ContractTest, PartitionRules) {
  const Place p{1, -2, 7};
  EXPECT_EQ(WriterPartitions(PartitionRule::kCell, p), std::vector<std::string>{"cell.1.-2"});
  const std::vector<std::string> around = ReaderPartitions(PartitionRule::kCell, p);
  EXPECT_EQ(around.size(), 9u);
  EXPECT_EQ(around.front(), "cell.1.-2");  // own cell first
  EXPECT_EQ(std::count(around.begin(), around.end(), "cell.0.-3"), 1);
  EXPECT_EQ(std::count(around.begin(), around.end(), "cell.3.-2"), 0);
  EXPECT_EQ(WriterPartitions(PartitionRule::kRobot, p), std::vector<std::string>{"robot.7"});
  EXPECT_EQ(WriterPartitions(PartitionRule::kPeers, p), std::vector<std::string>{kPeersPartition});
  EXPECT_EQ(WriterPartitions(PartitionRule::kMission, p), std::vector<std::string>{kMissionPartition});
  EXPECT_EQ(WriterPartitions(PartitionRule::kStatus, p), std::vector<std::string>{kStatusPartition});
  EXPECT_EQ(WriterPartitions(PartitionRule::kAsker, Place{.serial = 12}), std::vector<std::string>{"chunks.12"});
  for (PartitionRule rule : {PartitionRule::kPeers, PartitionRule::kRobot, PartitionRule::kMission,
                             PartitionRule::kStatus, PartitionRule::kAsker}) {
    EXPECT_EQ(ReaderPartitions(rule, p), WriterPartitions(rule, p)) << PartitionRuleName(rule);
  }
}

// The table is the one home only if nobody writes a contract by hand: the
// programs' sources name no QoS preset, no partition and no plain
// Writer/Reader::Create.
TEST(ContractTest, NoProgramStatesQosOrPartitionsByHand) {
  const std::regex by_hand(
      R"(Qos::|CellPartition\(|NeighbourhoodPartitions\(|RobotPartition\(|kMissionPartition|kPeersPartition|)"
      R"(kStatusPartition|)"
      R"((Writer|Reader)<[^>]*>::Create\()");
  size_t files = 0;
  for (const char* folder : {"daemon", "sim-bridge", "tools", "tests/tampered-robot"}) {
    for (const auto& entry :
         std::filesystem::recursive_directory_iterator(std::filesystem::path(SWARMPROOF_SOURCE_DIR) / folder)) {
      const std::string ext = entry.path().extension().string();
      if (!entry.is_regular_file() || (ext != ".cc" && ext != ".h")) continue;
      ++files;
      const std::string text = ReadFile(entry.path());
      std::smatch found;
      EXPECT_FALSE(std::regex_search(text, found, by_hand)) << entry.path() << " states " << found.str(0);
    }
  }
  EXPECT_GT(files, 20u);
}

// Over DDS: for each type, a writer made by contract at `here` matches a
// reader made by contract at `here` and at a place one cell away (another
// robot for kRobot), and a reader two cells away (and another robot) only
// where the rule is global (kPeers, kMission, kStatus).
template <typename T>
void CheckMatching(const Domain& domain) {
  const WireContract& c = WireTraits<T>::kContract;
  SCOPED_TRACE(c.topic_name);
  auto topic = Must(Topic<T>::Create(domain.participant()));
  const Place here{1, 1, 3, 5};
  const Place diagonal{2, 2, 3, 5};  // the same robot and asker serial one cell away
  const Place far{3, 1, 4, 6};
  auto far_reader = Must(ContractReader(topic, far));
  auto near_reader = Must(ContractReader(topic, diagonal));
  auto reader = Must(ContractReader(topic, here));
  auto writer = Must(ContractWriter(topic, here));
  EXPECT_TRUE(WaitForMatched(reader, 1, milliseconds(5000)));
  EXPECT_TRUE(WaitForMatched(near_reader, 1, milliseconds(5000)));
  const bool global = c.partitions == PartitionRule::kPeers || c.partitions == PartitionRule::kMission ||
                      c.partitions == PartitionRule::kStatus;
  if (global) {
    EXPECT_TRUE(WaitForMatched(far_reader, 1, milliseconds(5000)));
    EXPECT_TRUE(WaitForMatched(writer, 3, milliseconds(5000)));
  } else {
    // The other two matched already, so discovery is done; give a mistaken
    // match a moment to show anyway.
    EXPECT_TRUE(WaitForMatched(writer, 2, milliseconds(5000)));
    std::this_thread::sleep_for(milliseconds(100));
    EXPECT_EQ(Must(far_reader.MatchedCount()), 0u);
    EXPECT_EQ(Must(writer.MatchedCount()), 2u);
  }
  if (c.partitions == PartitionRule::kRobot) {
    // One robot away on the same robot id still matches: the rule is the
    // robot, not the cell.
    EXPECT_EQ(WriterPartitions<T>(here), WriterPartitions<T>(diagonal));
  }
}

TEST(ContractTest, WriterAndReaderOfEveryTypeMatchWhereTheirPartitionsMeetAndOnlyThere) {
  Domain domain = Must(Domain::Create(TestDomain(0)));
  std::apply([&](auto... wire) { (CheckMatching<decltype(wire)>(domain), ...); }, AllWireTypes{});
}

}  // namespace
}  // namespace swarmproof::dds
