// swarmctl push: signs a mission (its head, by default, with the tree served
// in chunks; or the whole tree file) and announces it to the swarm over DDS,
// then waits for every listening robot's answer on its RobotStatus.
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

// The DDS side of one push: the writers (one used, the other only counts who
// listens), the robots' statuses, and the tree server when the tree goes in
// chunks.
struct PushSession {
  std::optional<dds::Topic<swarmproof_wire_MissionAnnouncement>> topic;
  std::optional<dds::Topic<swarmproof_wire_MissionHead>> head_topic;
  std::optional<dds::Topic<swarmproof_wire_RobotStatus>> status_topic;
  std::optional<dds::Writer<swarmproof_wire_MissionAnnouncement>> writer;
  std::optional<dds::Writer<swarmproof_wire_MissionHead>> head_writer;
  std::optional<dds::Reader<swarmproof_wire_RobotStatus>> status_reader;
  std::unique_ptr<TreeServer> server;
  std::map<RobotId, dds::StatusReport> robots;
  bool by_head = false;

  Result<uint32_t> Matched() { return by_head ? head_writer->MatchedCount() : writer->MatchedCount(); }
  // Takes the statuses that arrived, and serves chunks.
  void Poll() {
    if (auto batch = dds::TakeDecoded(*status_reader, 256); batch.ok()) {
      for (auto& r : batch->messages) robots[r.robot] = std::move(r);
    }
    if (server) server->Serve();
  }
  // Polls for `ms`, every `every_ms`, or until `done()`.
  template <typename Done>
  void PollFor(int ms, int every_ms, Done done) {
    for (const auto end = Clock::now() + milliseconds(ms); !done() && Clock::now() < end;) {
      Poll();
      std::this_thread::sleep_for(milliseconds(every_ms));
    }
  }
  size_t Listening() {
    auto m = Matched();
    return std::max<size_t>(m.ok() ? *m : 0, robots.size());
  }
};

// Opens the endpoints and, in chunks, the tree server (under a credential
// it mints, tools/swarmctl/tree_server.h, valid for as long as push may run).
Status OpenPush(const PushOptions& o, const dds::Participant& p, const Pushed& a, const MissionTree& tree,
                PushSession* s) {
  using dds::Emplace;
  for (Status st : {Emplace(s->topic, dds::Topic<swarmproof_wire_MissionAnnouncement>::Create(p), "announcement topic"),
                    Emplace(s->head_topic, dds::Topic<swarmproof_wire_MissionHead>::Create(p), "head topic"),
                    Emplace(s->status_topic, dds::Topic<swarmproof_wire_RobotStatus>::Create(p), "status topic"),
                    Emplace(s->writer, dds::ContractWriter(*s->topic), "announcement writer"),
                    Emplace(s->head_writer, dds::ContractWriter(*s->head_topic), "head writer"),
                    Emplace(s->status_reader, dds::ContractReader(*s->status_topic), "status reader")}) {
    if (!st.ok()) return st;
  }
  s->by_head = a.head.has_value();
  if (!a.head) return OkStatus();
  const uint64_t valid_for = static_cast<uint64_t>(o.listen_ms) + 2 * static_cast<uint64_t>(o.timeout_ms) +
                             static_cast<uint64_t>(o.linger_ms) + 600000;
  auto server = TreeServer::Create(p, *a.key, std::make_shared<const MissionTree>(tree), valid_for);
  if (!server.ok()) return Error{"cannot serve the tree: " + server.error()};
  s->server = std::move(server).value();
  return OkStatus();
}

// A higher version of another mission replaces the one the robots are
// working on, and their progress with it: the operator must mean it. An
// update of the mission a robot holds keeps its progress (all of it for an
// append, the carried prefix for an edit, which `mission diff` showed).
Status CheckNoUnmeantRestart(const PushOptions& o, const Pushed& a, const std::map<RobotId, dds::StatusReport>& robots) {
  for (const auto& [id, r] : robots) {
    const bool updates_it = a.update && r.root == a.update->old_root;
    if (!o.restart && !updates_it && !r.root.empty() && !(r.root == a.root) && r.mission_version < a.version) {
      return Error{"robot " + std::to_string(id) + " holds mission " + r.root.hex().substr(0, 12) + " version " +
                   std::to_string(r.mission_version) + " at " + std::to_string(r.index) + "/" +
                   std::to_string(r.size) +
                   "; pushing another mission restarts the swarm's work: pass --restart to mean it (nothing sent)"};
    }
  }
  return OkStatus();
}

// The robots' answers, printed (table or JSON); the exit code.
int ReportPush(const PushOptions& o, const Pushed& a, const MissionTree& tree, PushSession& s) {
  const size_t m = s.Listening();
  size_t accepted = 0;
  std::vector<std::string> problems;
  nlohmann::json refused = nlohmann::json::array(), silent = nlohmann::json::array();
  for (const auto& [id, r] : s.robots) {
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
  if (m > s.robots.size()) problems.push_back(std::to_string(m - s.robots.size()) + " listening robot(s) sent no status");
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
                                {"chunks_served", s.server ? s.server->counters().answered : 0},
                                {"operations", tree.size()}, {"listening", m},
                                {"accepted", accepted},      {"refused", refused},
                                {"silent", silent},          {"unheard", m - s.robots.size()}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "pushed mission " << a.root.hex() << " version " << a.version << " (" << tree.size()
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
  PushSession s;
  if (Status st = OpenPush(o, domain->participant(), a, loaded->tree, &s); !st.ok()) {
    PrintError(st.error());
    return kExitUsage;
  }
  if (o.wait_robots > 0 && !(a.head ? dds::WaitForMatched(*s.head_writer, o.wait_robots, milliseconds(o.timeout_ms))
                                    : dds::WaitForMatched(*s.writer, o.wait_robots, milliseconds(o.timeout_ms)))) {
    PrintError("fewer than " + std::to_string(o.wait_robots) + " robots listened within " +
               std::to_string(o.timeout_ms) + " ms");
    return kExitNegative;
  }
  // Who listens, and what they hold, before anything is sent: robots
  // publish their status every 500 ms by default.
  s.PollFor(o.listen_ms, 20, [] { return false; });
  if (Status st = CheckNoUnmeantRestart(o, a, s.robots); !st.ok()) {
    PrintError(st.error());
    return kExitUsage;
  }
  // In chunks, the server answers only robots whose credentials it
  // holds: give discovery until --timeout-ms to bring those of every robot
  // heard, so that none asks in vain (docs/scale.md).
  if (s.server) s.PollFor(o.timeout_ms, 20, [&] { return s.server->robots_known() >= s.robots.size(); });
  if (auto st = a.head ? dds::EncodeAndWrite(*s.head_writer, *a.head) : dds::EncodeAndWrite(*s.writer, *a.announcement);
      !st.ok()) {
    PrintError("cannot publish: " + st.error());
    return kExitUsage;
  }
  // Every robot listening answers on its status: it holds the pushed root
  // and version, or names it as the last one it refused.
  auto answered = [&] {
    size_t k = 0;
    for (const auto& [id, r] : s.robots) k += AnswerOf(r, a.root, a.version) != Answer::kNone ? 1 : 0;
    return k;
  };
  // Written again every kRepublishMs until every robot listening answered:
  // a reader keeps the last head (or announcement) per key, and a forged one
  // written before the operator's can displace it before any robot checks
  // a signature; a robot that holds it already drops the copy as held.
  constexpr int kRepublishMs = 500;
  for (int waited = 0; waited < o.timeout_ms; waited += kRepublishMs) {
    s.PollFor(std::min(kRepublishMs, o.timeout_ms - waited), s.server ? 5 : 20,
              [&] { return s.Listening() > 0 && answered() >= s.Listening(); });
    if (s.Listening() > 0 && answered() >= s.Listening()) break;
    if (waited + kRepublishMs >= o.timeout_ms) break;
    (void)(a.head ? dds::EncodeAndWrite(*s.head_writer, *a.head) : dds::EncodeAndWrite(*s.writer, *a.announcement));
  }
  // Transient-local: robots that join while we linger get it too; robots
  // that accepted it republish it themselves (and serve its chunks).
  if (o.linger_ms > 0) s.PollFor(o.linger_ms, 5, [] { return false; });
  (void)dds_wait_for_acks(a.head ? s.head_writer->handle() : s.writer->handle(), DDS_MSECS(1000));
  s.Poll();
  return ReportPush(o, a, loaded->tree, s);
}

}  // namespace

void RegisterPushCommand(CLI::App& app) {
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
  OnRun(push, [po] { return RunPush(*po); });
}

}  // namespace swarmproof::swarmctl
