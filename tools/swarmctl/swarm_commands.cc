// swarmctl push | status | inject: the operator's commands that talk to a
// live swarm over DDS (pinned to loopback unless --interface says otherwise).
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <thread>

#include <nlohmann/json.hpp>

#include "platform/file_io.h"
#include "platform/keys.h"
#include "platform/dds/codec.h"
#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "mission/announcement.h"
#include "mission/mission_update.h"
#include "mission/tree_file.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"
#include "tools/swarmctl/network_options.h"
#include "tools/swarmctl/trust_io.h"
#include "tools/swarmctl/tree_server.h"
#include "platform/credentials.h"

namespace swarmproof::swarmctl {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

// ---- push ----

struct PushOptions {
  NetworkOptions net;
  std::string tree_path;
  std::string key_path;
  uint64_t version = 1;
  std::string from_path;                // the version robots hold, for an update
  std::optional<uint64_t> from_version;  // default: version - 1
  std::optional<uint64_t> carry;         // for an edit
  bool unsigned_push = false;
  bool forge_proof = false;  // testing: a signed update whose proof is wrong
  bool restart = false;
  bool expect_none = false;
  bool json = false;
  bool chunks = false;      // --chunks, the default, said explicitly
  bool whole_tree = false;  // send the tree in the announcement instead of the head and chunks
  uint32_t wait_robots = 0;
  int timeout_ms = 10000;
  int linger_ms = 0;
  int listen_ms = 1500;
};

// What one robot made of the push, from its RobotStatus.
enum class Answer { kNone, kAccepted, kRefused };

Answer AnswerOf(const dds::StatusReport& r, const Digest& root, uint64_t version) {
  if (r.root == root && r.mission_version == version) return Answer::kAccepted;
  if (r.refused_root == root && r.refused_version == version) return Answer::kRefused;
  return Answer::kNone;
}

// The update from --from to the pushed tree, if --from is given.
Result<std::optional<MissionUpdate>> MakePushUpdate(const PushOptions& o, const MissionTree& tree) {
  if (o.from_path.empty()) return std::optional<MissionUpdate>();
  auto old = LoadTreeOrMission(o.from_path);
  if (!old.ok()) return old.failure();
  const uint64_t from_version = o.from_version.value_or(o.version - 1);
  if (from_version >= o.version) {
    return Error{"--from-version " + std::to_string(from_version) + " is not older than --version " + std::to_string(o.version)};
  }
  auto u = MakeUpdate(old->tree, tree, from_version, o.carry);
  if (!u.ok()) return u.failure().Wrapped(o.from_path + " -> " + o.tree_path + ": ");
  if (o.forge_proof) {
    if (u->consistency.empty()) return Error{"--forge-proof needs an append (an edit has no proof to forge)"};
    std::cerr << "swarmctl: warning: signing a forged consistency proof; every robot must refuse it\n";
    u->consistency.back().mutable_data()[0] ^= 0x01;
  }
  return std::optional<MissionUpdate>(std::move(u).value());
}

Result<MissionAnnouncement> MakeSignedAnnouncement(const PushOptions& o, const MissionTree& tree,
                                                   const std::optional<MissionUpdate>& update);

// What push sends: the head (by default), or (--whole-tree) the
// announcement with the tree.
struct Pushed {
  std::optional<MissionAnnouncement> announcement;
  std::optional<HeadAnnouncement> head;
  std::optional<Ed25519PrivateKey> key;  // to mint the tree server's credential
  Digest root;
  uint64_t version = 0;
  std::optional<MissionUpdate> update;
};

Result<Pushed> MakeAnnouncement(const PushOptions& o, const MissionTree& tree) {
  auto update = MakePushUpdate(o, tree);
  if (!update.ok()) return update.failure();
  if (!o.whole_tree) {
    if (o.key_path.empty()) {
      return Error{"--key is required: the tree is handed over in chunks, served under a credential the key signs "
                   "(--whole-tree --unsigned sends an unsigned tree without one)"};
    }
    auto key = ReadPrivateKeyPem(o.key_path);
    if (!key.ok()) return key.failure();
    Pushed p;
    if (o.unsigned_push) {
      std::cerr << "swarmctl: warning: pushing an unsigned head; every robot must refuse it\n";
      p.head = HeadAnnouncement{o.version, HeadOf(tree), *update, {}};
    } else {
      auto h = SignHeadAnnouncement(o.version, tree, *key, *update);
      if (!h.ok()) return h.failure();
      p.head = std::move(h).value();
    }
    p.key = *key;
    p.root = tree.root();
    p.version = o.version;
    p.update = *update;
    return p;
  }
  auto a = MakeSignedAnnouncement(o, tree, *update);
  if (!a.ok()) return a.failure();
  Pushed p;
  p.root = a->root;
  p.version = a->version;
  p.update = a->update;
  p.announcement = std::move(a).value();
  return p;
}

Result<MissionAnnouncement> MakeSignedAnnouncement(const PushOptions& o, const MissionTree& tree,
                                                   const std::optional<MissionUpdate>& update) {
  if (o.unsigned_push) {
    std::cerr << "swarmctl: warning: pushing an unsigned announcement; every robot must refuse it\n";
    MissionAnnouncement a;
    a.version = o.version;
    a.root = tree.root();
    a.tree_file = EncodeTreeFile(tree);
    a.update = update;
    return a;
  }
  if (o.key_path.empty()) return Error{"--key is required (or --unsigned, to test that robots refuse unsigned pushes)"};
  auto key = ReadPrivateKeyPem(o.key_path);
  if (!key.ok()) return key.failure();
  return SignAnnouncement(o.version, tree, *key, update);
}

int RunPush(const PushOptions& o) {
  auto loaded = LoadTreeOrMission(o.tree_path);
  if (!loaded.ok()) {
    PrintError(loaded.error());
    return kExitUsage;
  }
  WarnIfPaperScheme(loaded->tree.scheme());
  auto made = MakeAnnouncement(o, loaded->tree);
  if (!made.ok()) {
    PrintError(made.error());
    return kExitUsage;
  }
  const Pushed& a = *made;
  auto domain = o.net.Open();
  if (!domain.ok()) {
    PrintError(domain.error());
    return kExitUsage;
  }
  auto topic = dds::Topic<swarmproof_wire_MissionAnnouncement>::Create(domain->participant());
  auto head_topic = dds::Topic<swarmproof_wire_MissionHead>::Create(domain->participant());
  auto status_topic = dds::Topic<swarmproof_wire_RobotStatus>::Create(domain->participant());
  if (!topic.ok() || !head_topic.ok() || !status_topic.ok()) {
    PrintError(!topic.ok() ? topic.error() : !head_topic.ok() ? head_topic.error() : status_topic.error());
    return kExitUsage;
  }
  // One of the two writers is used; the other only counts who listens.
  auto writer = dds::ContractWriter(*topic);
  auto head_writer = dds::ContractWriter(*head_topic);
  auto status_reader = dds::ContractReader(*status_topic);
  if (!writer.ok() || !head_writer.ok() || !status_reader.ok()) {
    PrintError(!writer.ok() ? writer.error() : !head_writer.ok() ? head_writer.error() : status_reader.error());
    return kExitUsage;
  }
  // In chunks, the tree is served while push listens, under a credential
  // it mints (tools/swarmctl/tree_server.h), valid for as long as it may run.
  std::unique_ptr<TreeServer> server;
  if (a.head) {
    auto tree = std::make_shared<const MissionTree>(loaded->tree);
    const uint64_t valid_for = static_cast<uint64_t>(o.listen_ms) + 2 * static_cast<uint64_t>(o.timeout_ms) +
                               static_cast<uint64_t>(o.linger_ms) + 600000;
    auto made_server = TreeServer::Create(domain->participant(), *a.key, std::move(tree), valid_for);
    if (!made_server.ok()) {
      PrintError("cannot serve the tree: " + made_server.error());
      return kExitUsage;
    }
    server = std::move(made_server).value();
  }
  auto matched = [&]() -> Result<uint32_t> { return a.head ? head_writer->MatchedCount() : writer->MatchedCount(); };
  if (o.wait_robots > 0 && !(a.head ? dds::WaitForMatched(*head_writer, o.wait_robots, milliseconds(o.timeout_ms))
                                    : dds::WaitForMatched(*writer, o.wait_robots, milliseconds(o.timeout_ms)))) {
    PrintError("fewer than " + std::to_string(o.wait_robots) + " robots listened within " +
               std::to_string(o.timeout_ms) + " ms");
    return kExitNegative;
  }
  std::map<RobotId, dds::StatusReport> robots;
  auto poll = [&] {
    if (auto batch = dds::TakeDecoded(*status_reader, 256); batch.ok()) {
      for (auto& r : batch->messages) robots[r.robot] = std::move(r);
    }
    if (server) server->Serve();
  };
  // Sleeps `ms`, serving chunks meanwhile.
  auto linger = [&](int ms) {
    for (const auto end = Clock::now() + milliseconds(ms); Clock::now() < end;) {
      poll();
      std::this_thread::sleep_for(milliseconds(5));
    }
  };
  // Who listens, and what they hold, before anything is sent: robots
  // publish their status every 500 ms by default.
  for (const auto end = Clock::now() + milliseconds(o.listen_ms); Clock::now() < end;) {
    poll();
    std::this_thread::sleep_for(milliseconds(20));
  }
  // A higher version of another mission replaces the one the robots are
  // working on, and their progress with it: the operator must mean it. An
  // update of the mission a robot holds keeps its progress (all of it for an
  // append, the carried prefix for an edit, which `mission diff` showed).
  for (const auto& [id, r] : robots) {
    const bool updates_it = a.update && r.root == a.update->old_root;
    if (!o.restart && !updates_it && !r.root.empty() && !(r.root == a.root) && r.mission_version < a.version) {
      PrintError("robot " + std::to_string(id) + " holds mission " + r.root.hex().substr(0, 12) + " version " +
                 std::to_string(r.mission_version) + " at " + std::to_string(r.index) + "/" + std::to_string(r.size) +
                 "; pushing another mission restarts the swarm's work: pass --restart to mean it (nothing sent)");
      return kExitUsage;
    }
  }
  // In chunks, the server answers only robots whose credentials it
  // holds: give discovery until --timeout-ms to bring those of every robot
  // heard, so that none asks in vain (docs/scale.md).
  if (server) {
    for (const auto end = Clock::now() + milliseconds(o.timeout_ms);
         server->robots_known() < robots.size() && Clock::now() < end;) {
      poll();
      std::this_thread::sleep_for(milliseconds(20));
    }
  }
  if (auto s = a.head ? dds::EncodeAndWrite(*head_writer, *a.head) : dds::EncodeAndWrite(*writer, *a.announcement);
      !s.ok()) {
    PrintError("cannot publish: " + s.error());
    return kExitUsage;
  }
  // Every robot listening answers on its status: it holds the pushed root
  // and version, or names it as the last one it refused.
  auto listening = [&] {
    auto m = matched();
    return std::max<size_t>(m.ok() ? *m : 0, robots.size());
  };
  auto answered = [&] {
    size_t k = 0;
    for (const auto& [id, r] : robots) k += AnswerOf(r, a.root, a.version) != Answer::kNone ? 1 : 0;
    return k;
  };
  const auto deadline = Clock::now() + milliseconds(o.timeout_ms);
  while (Clock::now() < deadline && (listening() == 0 || answered() < listening())) {
    poll();
    std::this_thread::sleep_for(milliseconds(server ? 5 : 20));
  }
  // Transient-local: robots that join while we linger get it too; robots
  // that accepted it republish it themselves (and serve its chunks).
  if (o.linger_ms > 0) linger(o.linger_ms);
  (void)dds_wait_for_acks(a.head ? head_writer->handle() : writer->handle(), DDS_MSECS(1000));
  poll();

  const size_t m = listening();
  size_t accepted = 0;
  std::vector<std::string> problems;
  nlohmann::json refused = nlohmann::json::array(), silent = nlohmann::json::array();
  for (const auto& [id, r] : robots) {
    switch (AnswerOf(r, a.root, a.version)) {
      case Answer::kAccepted: ++accepted; break;
      case Answer::kRefused:
        problems.push_back("robot " + std::to_string(id) + " refused it: " + r.refused_reason);
        refused.push_back({{"robot", id}, {"reason", r.refused_reason}});
        break;
      case Answer::kNone:
        problems.push_back("robot " + std::to_string(id) + " did not answer");
        silent.push_back(id);
        break;
    }
  }
  if (m > robots.size()) problems.push_back(std::to_string(m - robots.size()) + " listening robot(s) sent no status");
  if (o.json) {
    nlohmann::json update = nullptr;
    if (a.update) {
      update = {{"kind", UpdateKindName(a.update->kind)},
                {"from_version", a.update->from_version},
                {"old_root", a.update->old_root.hex()},
                {"carried", a.update->carried}};
    }
    std::cout << nlohmann::json{{"root", a.root.hex()},     {"version", a.version}, {"update", update},
                                {"by_chunks", a.head.has_value()},
                                {"chunks_served", server ? server->counters().answered : 0},
                                {"operations", loaded->tree.size()}, {"listening", m},
                                {"accepted", accepted},      {"refused", refused},
                                {"silent", silent},          {"unheard", m - robots.size()}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "pushed mission " << a.root.hex() << " version " << a.version << " (" << loaded->tree.size()
              << " operations";
    if (a.update) {
      std::cout << ", " << UpdateKindName(a.update->kind) << " of version " << a.update->from_version << ", "
                << a.update->carried << " carried over";
    }
    std::cout << "): accepted by " << accepted << " of " << m << " robot(s) listening\n";
    for (const std::string& p : problems) std::cout << "  " << p << "\n";
  }
  if (m == 0) {
    if (o.expect_none) return kExitOk;
    PrintError("no robot listened on domain " + std::to_string(o.net.domain) + " within " +
               std::to_string(o.timeout_ms) + " ms (--expect-none if that is meant)");
    return kExitNegative;
  }
  if (accepted < m) {
    PrintError(std::to_string(m - accepted) + " of " + std::to_string(m) + " robot(s) did not accept the mission");
    return kExitNegative;
  }
  return kExitOk;
}

// ---- status ----

struct StatusOptions {
  NetworkOptions net;
  std::string operator_key;
  std::string credential_dir;
  bool once = false;
  bool json = false;
  int listen_ms = 1500;
  bool wait_complete = false;
  int timeout_ms = 600000;
};

struct Heard {
  dds::StatusReport report;
  Clock::time_point at;
};

nlohmann::json RowJson(const Heard& h, Clock::time_point now) {
  const auto& r = h.report;
  return {{"robot", r.robot},
          {"root", r.root.empty() ? "" : r.root.hex()},
          {"mission_version", r.mission_version},
          {"index", r.index},
          {"size", r.size},
          {"x", r.position.x},
          {"y", r.position.y},
          {"proofs_sent", r.proofs_sent},
          {"proofs_received", r.proofs_received},
          {"proofs_rejected", r.proofs_rejected},
          {"paper_bytes_sent", r.paper_bytes_sent},
          {"bytes_sent", r.bytes_sent},
          {"operations_performed", r.operations_performed},
          {"messages_received", r.messages_received},
          {"samples_refused", r.samples_refused},
          {"refused_version", r.refused_version},
          {"refused_root", r.refused_root.empty() ? "" : r.refused_root.hex()},
          {"refused_reason", r.refused_reason},
          {"last_heard_ms", std::chrono::duration_cast<milliseconds>(now - h.at).count()}};
}

void PrintTable(const std::map<RobotId, Heard>& robots, Clock::time_point now) {
  std::printf("%6s %-14s %9s %15s %6s %6s %6s %9s\n", "robot", "mission", "i/n", "position", "sent", "recv", "rej",
              "heard");
  for (const auto& [id, h] : robots) {
    const auto& r = h.report;
    char pos[32], progress[32];
    std::snprintf(pos, sizeof pos, "(%.2f, %.2f)", r.position.x, r.position.y);
    std::snprintf(progress, sizeof progress, "%llu/%llu", static_cast<unsigned long long>(r.index),
                  static_cast<unsigned long long>(r.size));
    std::printf("%6u %-14s %9s %15s %6llu %6llu %6llu %7.1fs\n", id,
                r.root.empty() ? "(none)" : r.root.hex().substr(0, 12).c_str(), progress, pos,
                static_cast<unsigned long long>(r.proofs_sent), static_cast<unsigned long long>(r.proofs_received),
                static_cast<unsigned long long>(r.proofs_rejected),
                std::chrono::duration<double>(now - h.at).count());
  }
  if (robots.empty()) std::printf("(no robot heard yet)\n");
}

int RunStatus(const StatusOptions& o) {
  auto operator_key = ObserverOperatorKey(o.operator_key, o.credential_dir);
  if (!operator_key.ok()) {
    PrintError(operator_key.error());
    return 2;
  }
  auto domain = o.net.Open();
  if (!domain.ok()) {
    PrintError(domain.error());
    return kExitUsage;
  }
  auto trust = SwarmTrust::Open(domain->participant(), *operator_key, o.net.domain);
  if (!trust.ok()) {
    PrintError(trust.error());
    return 1;
  }
  auto topic = dds::Topic<swarmproof_wire_RobotStatus>::Create(domain->participant());
  if (!topic.ok()) {
    PrintError(topic.error());
    return kExitUsage;
  }
  auto reader = dds::ContractReader(*topic);
  if (!reader.ok()) {
    PrintError(reader.error());
    return kExitUsage;
  }
  std::map<RobotId, Heard> robots;
  size_t garbled = 0;
  auto poll_for = [&](milliseconds span) {
    const auto end = Clock::now() + span;
    while (Clock::now() < end) {
      trust->Poll();
      // Only statuses sealed by an enrolled robot count; the rest are
      // forgeries, replays or garbage, and are only counted.
      if (auto batch = dds::TakeOpened(*reader, 256, trust->keyring(), trust->Me()); batch.ok()) {
        trust->Count(*batch);
        for (const auto& r : batch->messages) robots[r.message.robot] = {r.message, Clock::now()};
      }
      garbled = trust->refused();
      std::this_thread::sleep_for(milliseconds(20));
    }
  };
  if (o.wait_complete) {
    // Done when every robot heard holds every operation of its mission;
    // robots are heard for --listen-ms first, so that one early robot is not
    // taken for the whole swarm.
    const auto start = Clock::now();
    const auto deadline = start + milliseconds(o.timeout_ms);
    for (;;) {
      poll_for(milliseconds(100));
      const bool settled = Clock::now() - start >= milliseconds(o.listen_ms);
      const bool complete = !robots.empty() && std::all_of(robots.begin(), robots.end(), [](const auto& kv) {
        return kv.second.report.size > 0 && kv.second.report.index == kv.second.report.size;
      });
      if (settled && complete) {
        std::cout << "complete: " << robots.size() << " robot(s) hold all their mission's operations\n";
        return kExitOk;
      }
      if (Clock::now() >= deadline) {
        size_t done = 0;
        for (const auto& [id, h] : robots) done += h.report.size > 0 && h.report.index == h.report.size ? 1 : 0;
        PrintError("not complete within --timeout-ms " + std::to_string(o.timeout_ms) + ": " + std::to_string(done) +
                   " of " + std::to_string(robots.size()) + " robot(s) heard hold every operation");
        return kExitNegative;
      }
    }
  }
  const bool on_terminal = isatty(STDOUT_FILENO) == 1;
  if (o.once) {
    poll_for(milliseconds(o.listen_ms));
    const auto now = Clock::now();
    if (o.json) {
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& [id, h] : robots) rows.push_back(RowJson(h, now));
      std::cout << nlohmann::json{{"robots", rows}, {"refused", garbled}}.dump(2) << "\n";
    } else {
      PrintTable(robots, now);
      if (garbled > 0) std::printf("(%zu forged, replayed or garbled sample(s) dropped)\n", garbled);
    }
    return 0;
  }
  for (;;) {
    poll_for(milliseconds(1000));
    const auto now = Clock::now();
    // The redrawn table is for a terminal; a pipe gets one JSON line per
    // refresh, with the schema of --once --json.
    if (o.json || !on_terminal) {
      nlohmann::json rows = nlohmann::json::array();
      for (const auto& [id, h] : robots) rows.push_back(RowJson(h, now));
      std::cout << nlohmann::json{{"robots", rows}, {"refused", garbled}}.dump() << std::endl;
    } else {
      std::printf("\033[H\033[2J");  // clear the terminal, then redraw
      std::printf("swarm on DDS domain %u, %zu robot(s); Ctrl-C to quit\n", o.net.domain, robots.size());
      PrintTable(robots, now);
      if (garbled > 0) std::printf("(%zu forged, replayed or garbled sample(s) dropped)\n", garbled);
      std::fflush(stdout);
    }
  }
}

// ---- inject ----

struct InjectOptions {
  NetworkOptions net;
  std::string credential_dir;
  RobotId robot = 0;
  std::vector<std::string> readings;
  double x = 0, y = 0, theta = 0;
  int timeout_ms = 10000;
};

template <typename Wire, typename Message>
int InjectAll(const InjectOptions& o, const std::vector<Message>& messages) {
  // Robots believe poses and sensor readings only from the enrolled bridge.
  auto me = LoadIdentity(o.credential_dir, UnixNowMs(), Role::kBridge);
  if (!me.ok()) {
    PrintError(me.error());
    return 2;
  }
  auto domain = o.net.Open();
  if (!domain.ok()) {
    PrintError(domain.error());
    return kExitUsage;
  }
  // Ours published: the robot opens nothing from a sender it cannot find.
  auto trust = SwarmTrust::Open(domain->participant(), me->operator_key, o.net.domain, me->identity, true);
  if (!trust.ok()) {
    PrintError("cannot publish the bridge's credential: " + trust.error());
    return 1;
  }
  auto topic = dds::Topic<Wire>::Create(domain->participant());
  if (!topic.ok()) {
    PrintError(topic.error());
    return kExitUsage;
  }
  // In the robot's own partition, as the bridge would write.
  auto writer = dds::ContractWriter(*topic, dds::Place{.robot = o.robot});
  if (!writer.ok()) {
    PrintError(writer.error());
    return kExitUsage;
  }
  // A sample written before the robot's reader matches may be lost.
  if (!dds::WaitForMatched(*writer, 1, milliseconds(o.timeout_ms))) {
    PrintError("robot " + std::to_string(o.robot) + " is not listening on domain " + std::to_string(o.net.domain));
    return kExitNegative;
  }
  // The robot's credential, to seal to; and time for it to believe ours.
  const auto deadline = Clock::now() + milliseconds(o.timeout_ms);
  const Credential* robot = nullptr;
  while ((robot = trust->keyring().Find(Role::kRobot, o.robot)) == nullptr && Clock::now() < deadline) {
    trust->Poll();
    std::this_thread::sleep_for(milliseconds(20));
  }
  if (robot == nullptr) {
    PrintError("robot " + std::to_string(o.robot) + " has published no credential the operator signed");
    return 1;
  }
  std::this_thread::sleep_for(milliseconds(300));
  Sealer sealer(me->identity, o.net.domain, NewSession());
  for (const Message& m : messages) {
    if (auto s = dds::WriteSealed(*writer, m, sealer, *robot); !s.ok()) {
      PrintError(s.error());
      return kExitUsage;
    }
  }
  (void)dds_wait_for_acks(writer->handle(), DDS_MSECS(o.timeout_ms));
  return 0;
}

}  // namespace

void RegisterSwarmCommands(CLI::App& app) {
  auto po = std::make_shared<PushOptions>();
  CLI::App* push = app.add_subcommand(
      "push",
      "Sign a mission and announce it to the swarm (robots accept only the operator's signature); waits for each "
      "listening robot's answer and exits 0 only if every one accepted it");
  push->add_option("TREE", po->tree_path, "Tree file (or mission file) to push")->required();
  push->add_option("--key", po->key_path, "The operator's private key (PEM, from `swarmctl keygen`)");
  push->add_option("--version", po->version, "Announcement version; robots refuse versions older than they hold")
      ->capture_default_str()
      ->check(UnsignedRange(1, kMaxAnnouncementVersion));
  push->add_option("--from", po->from_path,
                   "The version the robots hold (tree or mission file): push TREE as an update of it, an append "
                   "with its consistency proof or an edit carrying the common prefix over (see `mission diff`), so "
                   "robots keep their progress");
  push->add_option("--from-version", po->from_version, "The version --from was pushed as (default: --version - 1)")
      ->check(UnsignedRange(1, kMaxAnnouncementVersion));
  push->add_option("--carry", po->carry, "For an edit: how many leading operations carry over (default: all the "
                                         "versions share)")
      ->check(UnsignedRange(0, UINT64_MAX));
  push->add_flag("--restart", po->restart,
                 "Replace another mission the robots hold (a higher version of a different root), and their "
                 "progress with it");
  push->add_flag("--expect-none", po->expect_none, "Exit 0 when no robot listens");
  push->add_flag("--json", po->json, "Print {listening, accepted, refused: [{robot, reason}], silent, ...} as JSON");
  auto* chunks = push->add_flag(
      "--chunks", po->chunks,
      "The default: announce only the signed head (root, size, scheme, hash, version) and serve the tree in chunks "
      "while listening; robots fetch it from this process and from each other, checking every chunk against the "
      "signed root (docs/security.md, \"Tree distribution\")");
  push->add_flag("--whole-tree", po->whole_tree,
                 "Send the whole tree file in the signed announcement instead (every robot republishes it)")
      ->excludes(chunks);
  push->add_flag("--unsigned", po->unsigned_push, "Send without a signature (to test that robots refuse it)");
  push->add_flag("--forge-proof", po->forge_proof,
                 "With --from: sign a consistency proof with one byte changed (to test that robots refuse it)");
  push->add_option("--wait-robots", po->wait_robots, "Wait until this many robots listen before sending")
      ->check(UnsignedRange(0, 100000));
  push->add_option("--listen-ms", po->listen_ms, "How long to listen for the robots' status before sending")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600000));
  push->add_option("--timeout-ms", po->timeout_ms, "How long to wait for every listening robot's answer")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600000));
  push->add_option("--linger-ms", po->linger_ms, "How long to stay after the answers, for robots that join late")
      ->capture_default_str()
      ->check(CLI::Range(0, 3600000));
  po->net.Add(push);
  push->callback([po] { ExitCode() = RunPush(*po); });

  auto so = std::make_shared<StatusOptions>();
  CLI::App* status = app.add_subcommand(
      "status", "Show the live swarm: one row per robot, refreshing (in a pipe: one JSON line per refresh)");
  status->add_flag("--once", so->once, "Listen once, print, exit");
  status->add_flag("--json", so->json, "JSON instead of a table");
  status->add_flag("--wait-complete", so->wait_complete,
                   "Exit 0 once every robot heard holds all n operations; 1 at --timeout-ms")
      ->excludes("--once");
  status->add_option("--timeout-ms", so->timeout_ms, "With --wait-complete: how long to wait")
      ->capture_default_str()
      ->check(CLI::Range(1, 7 * 24 * 3600 * 1000));
  status->add_option("--listen-ms", so->listen_ms, "With --once: how long to listen (with --wait-complete: at least)")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600000));
  status->add_option("--operator-key", so->operator_key,
                     "The operator's public key (PEM): only robots it enrolled are shown");
  status->add_option("--credential", so->credential_dir, "Or a credential directory, whose operator.pub is used");
  so->net.Add(status);
  status->callback([so] { ExitCode() = RunStatus(*so); });

  CLI::App* inject = app.add_subcommand("inject", "Feed a robot's daemon inputs by hand, in place of the bridge");
  inject->require_subcommand(1);
  auto io = std::make_shared<InjectOptions>();
  CLI::App* sensor = inject->add_subcommand("sensor", "Send sensor readings (e.g. a colour, or \"(x,y)\") to a robot");
  sensor->add_option("--robot", io->robot, "Robot id")->required()->check(UnsignedRange(1, 100000));
  sensor->add_option("READING", io->readings, "Readings, in order")->required();
  sensor->add_option("--timeout-ms", io->timeout_ms, "How long to wait for the robot")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600000));
  sensor->add_option("--credential", io->credential_dir, "The bridge's credential directory (robots believe only it)")
      ->required();
  io->net.Add(sensor);
  sensor->callback([io] {
    std::vector<dds::SensorEvent> events;
    for (const auto& r : io->readings) events.push_back({io->robot, 0, r});
    ExitCode() = InjectAll<swarmproof_wire_SensorEvent>(*io, events);
  });
  auto ipo = std::make_shared<InjectOptions>();
  CLI::App* pose = inject->add_subcommand("pose", "Send a robot its pose");
  pose->add_option("--robot", ipo->robot, "Robot id")->required()->check(UnsignedRange(1, 100000));
  pose->add_option("--x", ipo->x, "x (m)")->required()->check(RealRange(-1e6, 1e6));
  pose->add_option("--y", ipo->y, "y (m)")->required()->check(RealRange(-1e6, 1e6));
  pose->add_option("--theta", ipo->theta, "heading (rad)")->check(RealRange(-1e3, 1e3));
  pose->add_option("--timeout-ms", ipo->timeout_ms, "How long to wait for the robot")
      ->capture_default_str()
      ->check(CLI::Range(1, 3600000));
  pose->add_option("--credential", ipo->credential_dir, "The bridge's credential directory (robots believe only it)")
      ->required();
  ipo->net.Add(pose);
  pose->callback([ipo] {
    const dds::Pose p{ipo->robot, 0, {ipo->x, ipo->y}, ipo->theta};
    ExitCode() = InjectAll<swarmproof_wire_Pose>(*ipo, std::vector<dds::Pose>(3, p));
  });
}

}  // namespace swarmproof::swarmctl
