// swarmctl receipt collect | verify: the customer's proof that the job was
// done (lib/receipt/receipt.h). `collect` gathers, over DDS, the operator's
// announcement (of the tree file, or of the head of a tree handed over in
// chunks, which needs the tree from --tree), the robots' performance records
// and their credentials, and writes a receipt; `verify` checks one offline, against the customer's own
// tree (and plaintext mission), with no DDS at all.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include <nlohmann/json.hpp>

#include "mission/tree_file.h"
#include "platform/dds/contract.h"
#include "platform/dds/sealed_codec.h"
#include "platform/file_io.h"
#include "platform/keys.h"
#include "platform/output_file.h"
#include "receipt/receipt.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"
#include "tools/swarmctl/network_options.h"
#include "tools/swarmctl/trust_io.h"

namespace swarmproof::swarmctl {
namespace {

using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;
using nlohmann::json;

std::string Ops(const std::vector<uint64_t>& v) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i == 20) return out + ", ... (" + std::to_string(v.size()) + " in all)";
    out += (i ? ", " : "") + std::to_string(v[i]);
  }
  return out;
}

json ByRobot(const std::map<uint32_t, uint64_t>& m) {
  json j = json::object();
  for (const auto& [robot, n] : m) j[std::to_string(robot)] = n;
  return j;
}

std::string ByRobotText(const std::map<uint32_t, uint64_t>& m) {
  std::string out;
  for (const auto& [robot, n] : m) out += (out.empty() ? "" : ", ") + std::to_string(robot) + " (" + std::to_string(n) + ")";
  return out.empty() ? "none" : out;
}

// ---- collect ----

struct CollectOptions {
  NetworkOptions net;
  std::string out;
  std::string operator_key;
  std::string credential_dir;
  std::string tree_path;
  int timeout_s = 120;
  bool force = false;
  bool json = false;
};

// What `receipt collect` hears: the newest announcement the operator signed,
// of either form (of the customer's tree, with --tree; a head names a tree it
// does not carry, so only --tree's can be its tree), and every performance
// record, checked when assembled, by the credential it carries or the one
// its signer published (whose robot may be gone).
class Collector {
 public:
  Collector(const CollectOptions& o, const Ed25519PublicKey& operator_key, SwarmTrust* trust,
            std::optional<Digest> want_root, std::shared_ptr<const MissionTree> given_tree)
      : o_(o), operator_key_(operator_key), trust_(trust), want_root_(want_root), given_tree_(std::move(given_tree)) {}

  Status Open(const dds::Participant& p) {
    using dds::Emplace;
    for (Status st :
         {Emplace(mission_topic_, dds::Topic<swarmproof_wire_MissionAnnouncement>::Create(p), "announcement topic"),
          Emplace(head_topic_, dds::Topic<swarmproof_wire_MissionHead>::Create(p), "head topic"),
          Emplace(record_topic_, dds::Topic<swarmproof_wire_PerformanceRecord>::Create(p), "record topic"),
          Emplace(mission_reader_, dds::ContractReader(*mission_topic_), "announcement reader"),
          Emplace(head_reader_, dds::ContractReader(*head_topic_), "head reader"),
          Emplace(record_reader_, dds::ContractReader(*record_topic_), "record reader")}) {
      if (!st.ok()) return st;
    }
    return OkStatus();
  }

  void Poll() {
    trust_->Poll();
    TakeAnnouncements();
    TakeHeads();
    TakeRecords();
  }

  AssembledReceipt Assemble() const {
    std::vector<Credential> credentials;
    std::set<uint64_t> serials;
    for (const PerformanceRecord& r : records_) {
      if (!serials.insert(r.serial).second) continue;
      // AssembleReceipt believes only what the operator signed; the keyring
      // knows what the operator revoked.
      if (const Credential* c = trust_->keyring().BySerial(r.serial)) {
        credentials.push_back(*c);
      } else if (auto it = carried_.find(r.serial); it != carried_.end() && !trust_->keyring().IsRevoked(r.serial)) {
        credentials.push_back(it->second);
      }
    }
    return head_ ? AssembleReceipt(*tree_, *head_, records_, credentials, operator_key_)
                 : AssembleReceipt(*tree_, *announcement_, records_, credentials, operator_key_);
  }

  const std::shared_ptr<const MissionTree>& tree() const { return tree_; }
  const std::optional<HeadAnnouncement>& head_without_tree() const { return head_without_tree_; }
  size_t announcements_refused() const { return announcements_refused_; }
  const std::string& last_announcement_refusal() const { return last_announcement_refusal_; }

 private:
  void TakeAnnouncements() {
    auto batch = dds::TakeDecoded(*mission_reader_, 8);
    if (!batch.ok()) return;
    for (const auto& w : batch->messages) {
      const MissionAnnouncement& a = w;
      if (want_root_ && !(a.root == *want_root_)) continue;
      if (tree_ && a.version <= version_) continue;
      auto verdict = CheckAnnouncement(a, operator_key_, std::nullopt);
      if (!verdict.ok()) {
        Refuse(verdict.error());
        continue;
      }
      announcement_ = a;
      head_.reset();
      version_ = a.version;
      tree_ = verdict->tree;
    }
  }

  void TakeHeads() {
    auto batch = dds::TakeDecoded(*head_reader_, 8);
    if (!batch.ok()) return;
    for (const auto& w : batch->messages) {
      const HeadAnnouncement& a = w;
      if (want_root_ && !(a.head.root == *want_root_)) continue;
      if (tree_ && a.version <= version_) continue;
      if (auto checked = CheckHeadAnnouncement(a, operator_key_, std::nullopt); !checked.ok()) {
        Refuse(checked.error());
        continue;
      }
      if (!given_tree_) {
        if (!head_without_tree_ || a.version > head_without_tree_->version) head_without_tree_ = a;
        continue;
      }
      if (!(HeadOf(*given_tree_) == a.head)) {
        Refuse("its head is not that of the tree of " + o_.tree_path +
               " (another scheme, hash or size under the same root)");
        continue;
      }
      head_ = a;
      announcement_.reset();
      version_ = a.version;
      tree_ = given_tree_;
    }
  }

  void TakeRecords() {
    (void)record_reader_->TakeEach(256, [&](const swarmproof_wire_PerformanceRecord& s) {
      auto r = dds::Decode(s);
      if (!r.ok()) return;
      if (!heard_.insert(EncodePerformanceRecord(r->record)).second) return;
      // Only an operator-signed one may take a serial's place: a forged
      // credential sent first must not shut out the real one.
      if (Ed25519Verify(operator_key_, CredentialSignedBytes(r->signer), r->signer.signature)) {
        carried_.emplace(r->signer.serial, r->signer);
      }
      records_.push_back(std::move(r->record));
    });
  }

  void Refuse(std::string why) {
    ++announcements_refused_;
    last_announcement_refusal_ = std::move(why);
  }

  const CollectOptions& o_;
  Ed25519PublicKey operator_key_;
  SwarmTrust* trust_;
  std::optional<Digest> want_root_;
  std::shared_ptr<const MissionTree> given_tree_;  // --tree's
  std::optional<MissionAnnouncement> announcement_;
  std::optional<HeadAnnouncement> head_;
  std::optional<HeadAnnouncement> head_without_tree_;  // the newest, when no --tree was given
  uint64_t version_ = 0;
  std::shared_ptr<const MissionTree> tree_;
  size_t announcements_refused_ = 0;
  std::string last_announcement_refusal_;
  std::vector<PerformanceRecord> records_;
  std::map<uint64_t, Credential> carried_;
  std::set<std::vector<uint8_t>> heard_;
  std::optional<dds::Topic<swarmproof_wire_MissionAnnouncement>> mission_topic_;
  std::optional<dds::Topic<swarmproof_wire_MissionHead>> head_topic_;
  std::optional<dds::Topic<swarmproof_wire_PerformanceRecord>> record_topic_;
  std::optional<dds::Reader<swarmproof_wire_MissionAnnouncement>> mission_reader_;
  std::optional<dds::Reader<swarmproof_wire_MissionHead>> head_reader_;
  std::optional<dds::Reader<swarmproof_wire_PerformanceRecord>> record_reader_;
};

// Polls until every operation's record is there, the mission turns out to
// be announced by its head with no --tree to collect it for, or --timeout-s;
// the progress line on a terminal only.
std::optional<AssembledReceipt> CollectUntilWhole(const CollectOptions& o, Collector& c) {
  const bool progress = isatty(STDERR_FILENO) == 1 && !o.json;
  const auto deadline = Clock::now() + std::chrono::seconds(o.timeout_s);
  std::optional<AssembledReceipt> assembled;
  uint64_t shown = UINT64_MAX;
  for (;;) {
    c.Poll();
    // A mission handed over in chunks, and no tree to collect it for: say
    // so at once rather than at --timeout-s.
    if (!c.tree() && c.head_without_tree()) break;
    if (c.tree()) {
      assembled = c.Assemble();
      const uint64_t have = c.tree()->size() - assembled->missing.size();
      if (progress && have != shown) {
        std::fprintf(stderr, "\rcollecting mission %s: %llu/%llu operations",
                     c.tree()->root().hex().substr(0, 12).c_str(), static_cast<unsigned long long>(have),
                     static_cast<unsigned long long>(c.tree()->size()));
        std::fflush(stderr);
        shown = have;
      }
      if (assembled->missing.empty()) break;
    }
    if (Clock::now() >= deadline) break;
    std::this_thread::sleep_for(milliseconds(50));
  }
  if (progress && shown != UINT64_MAX) std::fprintf(stderr, "\n");
  return assembled;
}

// Why nothing was written (no mission, or records missing); the exit code.
int ReportIncomplete(const CollectOptions& o, const Collector& c, const std::optional<AssembledReceipt>& assembled,
                     bool want_root) {
  if (!c.tree() && c.head_without_tree()) {
    PrintError("mission " + c.head_without_tree()->head.root.hex() + " (version " +
               std::to_string(c.head_without_tree()->version) +
               ") was handed over in chunks, announced by its signed head alone: give its tree file (or mission) "
               "with --tree to collect its receipt");
    return kExitUsage;
  }
  if (!c.tree()) {
    std::string why = c.announcements_refused() > 0 ? " (refused " + std::to_string(c.announcements_refused()) +
                                                          ": " + c.last_announcement_refusal() + ")"
                                                    : "";
    PrintError("no mission announcement signed by the operator's key" +
               std::string(want_root ? " for the tree of " + o.tree_path : "") + " was heard on domain " +
               std::to_string(o.net.domain) + " within --timeout-s " + std::to_string(o.timeout_s) + why);
    return kExitNegative;
  }
  const MissionTree& tree = *c.tree();
  std::string why = "not every operation's record was heard within --timeout-s " + std::to_string(o.timeout_s) +
                    ": " + std::to_string(assembled->missing.size()) + " of " + std::to_string(tree.size()) +
                    " missing, operation(s) " + Ops(assembled->missing) + " (nothing written)";
  if (assembled->refused > 0) why += "; refused " + std::to_string(assembled->refused) + ": " + assembled->last_refusal;
  PrintError(why);
  if (o.json) {
    std::cout << json{{"written", false}, {"root", tree.root().hex()}, {"operations", tree.size()},
                      {"missing", assembled->missing}}
                     .dump(2)
              << "\n";
  }
  return kExitNegative;
}

int RunCollect(const CollectOptions& o) {
  auto operator_key = ObserverOperatorKey(o.operator_key, o.credential_dir);
  if (!operator_key.ok()) {
    PrintError(operator_key.error());
    return kExitUsage;
  }
  std::optional<Digest> want_root;
  std::shared_ptr<const MissionTree> given_tree;  // --tree's
  std::vector<std::string> inputs;
  if (!o.tree_path.empty()) {
    auto loaded = LoadTreeOrMission(o.tree_path);
    if (!loaded.ok()) {
      PrintError(loaded.error());
      return kExitUsage;
    }
    want_root = loaded->tree.root();
    given_tree = std::make_shared<const MissionTree>(std::move(loaded->tree));
    inputs.push_back(o.tree_path);
  }
  // Before any waiting, so that a refused target costs nothing.
  auto target = CheckOutputFile(o.out, o.force, inputs);
  if (!target.ok()) {
    PrintError(target.error());
    return kExitUsage;
  }
  auto domain = o.net.Open();
  if (!domain.ok()) {
    PrintError(domain.error());
    return kExitUsage;
  }
  auto trust = SwarmTrust::Open(domain->participant(), *operator_key, o.net.domain);
  if (!trust.ok()) {
    PrintError(trust.error());
    return kExitUsage;
  }
  Collector collector(o, *operator_key, &*trust, want_root, given_tree);
  if (Status s = collector.Open(domain->participant()); !s.ok()) {
    PrintError(s.error());
    return kExitUsage;
  }
  const std::optional<AssembledReceipt> assembled = CollectUntilWhole(o, collector);
  if (!collector.tree() || !assembled || !assembled->missing.empty()) {
    return ReportIncomplete(o, collector, assembled, want_root.has_value());
  }
  const Receipt& receipt = assembled->receipt;
  if (auto s = WriteOutputFile(*target, ReceiptToJson(receipt) + "\n"); !s.ok()) {
    PrintError(s.error());
    return kExitUsage;
  }
  std::map<uint32_t, uint64_t> by_robot;
  for (const ReceiptEntry& e : receipt.entries) ++by_robot[e.record.robot];
  if (o.json) {
    (target->to_stdout() ? std::cerr : std::cout)
        << json{{"written", true},
                {"receipt", o.out},
                {"root", receipt.root.hex()},
                {"version", receipt.announcement_version},
                {"operations", receipt.size},
                {"by_robot", ByRobot(by_robot)},
                {"missing", json::array()}}
               .dump(2)
        << "\n";
  } else {
    (target->to_stdout() ? std::cerr : std::cout)
        << "wrote " << o.out << ": every one of the " << receipt.size << " operations of mission "
        << receipt.root.hex() << " (version " << receipt.announcement_version << "), by robot(s) "
        << ByRobotText(by_robot) << "\n";
  }
  return kExitOk;
}

// ---- verify ----

struct VerifyOptions {
  std::string receipt_path;
  std::string tree_path;
  std::string mission_path;
  std::string operator_key;
  bool json = false;
};

int RunVerifyReceipt(const VerifyOptions& o) {
  auto unreadable = [&](const std::string& e) {
    if (o.json) std::cout << json{{"error", e}}.dump(2) << "\n";
    else PrintError(e);
    return kExitUsage;
  };
  auto text = ReadFileText(o.receipt_path, size_t{1} << 30);
  if (!text.ok()) return unreadable(o.receipt_path + ": " + text.error());
  auto receipt = ParseReceipt(*text);
  if (!receipt.ok()) return unreadable(o.receipt_path + ": " + receipt.error());
  auto tree = LoadTreeOrMission(o.tree_path);
  if (!tree.ok()) return unreadable(tree.error());
  std::optional<Mission> mission;
  if (!o.mission_path.empty()) {
    auto m = LoadMission(o.mission_path);
    if (!m.ok()) return unreadable(m.error());
    mission = std::move(m).value();
  }
  // Without a key of the customer's own, the one the receipt names: the
  // report says so, since anyone can make a receipt under a key of theirs.
  Ed25519PublicKey key = receipt->operator_key;
  const bool own_key = !o.operator_key.empty();
  if (own_key) {
    auto k = ReadPublicKeyPem(o.operator_key);
    if (!k.ok()) return unreadable(o.operator_key + ": " + k.error());
    key = *k;
  }
  const std::vector<uint8_t> tree_file = EncodeTreeFile(tree->tree);
  const ReceiptReport report = VerifyReceipt(*receipt, tree->tree, tree_file, key, mission ? &*mission : nullptr);
  if (o.json) {
    std::cout << json{{"valid", report.valid()},
                      {"root", tree->tree.root().hex()},
                      {"operations", report.operations},
                      {"proven", report.proven},
                      {"missing", report.missing},
                      {"doubled", report.doubled},
                      {"mission_checked", report.mission_checked},
                      {"operator_key", own_key ? "given" : "the receipt's own"},
                      {"by_robot", ByRobot(report.by_robot)},
                      {"first_ms", report.first_ms},
                      {"last_ms", report.last_ms},
                      {"problems", report.problems}}
                     .dump(2)
              << "\n";
  } else {
    std::cout << "receipt " << o.receipt_path << " for mission " << tree->tree.root().hex() << " ("
              << report.operations << " operations): " << (report.valid() ? "VALID" : "NOT VALID") << "\n";
    std::cout << "  " << report.proven << " of " << report.operations
              << " operations proven by a signed record and an inclusion proof; by robot(s) "
              << ByRobotText(report.by_robot) << "; performed at " << report.first_ms << " to " << report.last_ms
              << " ms (the performers' clocks: the bridge's once they follow one)\n";
    std::cout << "  sensor inputs and actions: "
              << (report.mission_checked ? "checked against " + o.mission_path : "not checked (no --mission)") << "\n";
    std::cout << "  operator key: "
              << (own_key ? o.operator_key
                          : "the one the receipt names (pass --operator-key to check against the operator's own)")
              << "\n";
    for (const std::string& p : report.problems) std::cout << "  refused: " << p << "\n";
  }
  return report.valid() ? kExitOk : kExitNegative;
}

}  // namespace

void RegisterReceiptCommands(CLI::App& app) {
  CLI::App* receipt = app.add_subcommand(
      "receipt", "Job receipts: collect from the swarm the signed record of every operation, and verify one offline");
  receipt->require_subcommand(1);

  auto co = std::make_shared<CollectOptions>();
  CLI::App* collect = receipt->add_subcommand(
      "collect",
      "Gather, over DDS, the operator's signed announcement, every operation's performance record (signed by the "
      "robot that did it) and the robots' credentials, and write a receipt; waits until every operation is there "
      "(exit 0) or --timeout-s (exit 1, naming the missing operations, writing nothing)");
  collect->add_option("-o,--out", co->out, "The receipt file to write (JSON), or - for standard output")->required();
  collect->add_flag("--force", co->force, "Replace an existing file at --out");
  collect->add_option("--timeout-s", co->timeout_s, "How long to wait for every operation's record")
      ->capture_default_str()
      ->check(CLI::Range(1, 7 * 24 * 3600));
  collect->add_option("--operator-key", co->operator_key,
                      "The operator's public key (PEM): only its announcement and the robots it enrolled count");
  collect->add_option("--credential", co->credential_dir, "Or a credential directory, whose operator.pub is used");
  collect->add_option("--tree", co->tree_path,
                      "Collect for this tree (or mission) only; default: the newest mission. Needed for a mission "
                      "handed over in chunks (push's default), whose announcement carries only its signed head");
  collect->add_flag("--json", co->json, "Print {written, receipt, root, operations, by_robot, missing} as JSON");
  co->net.Add(collect);
  OnRun(collect, [co] { return RunCollect(*co); });

  auto vo = std::make_shared<VerifyOptions>();
  CLI::App* verify = receipt->add_subcommand(
      "verify",
      "Check a receipt offline: every inclusion proof against the tree's root, every record's signature against a "
      "credential the operator's key issued, the operator's announcement of this tree, every operation present "
      "exactly once, and with --mission each h_s and h_a against the plaintext. Exit 0 only if all hold; 1 with "
      "the reasons; 2 if a file cannot be read");
  verify->add_option("RECEIPT", vo->receipt_path, "The receipt (from `receipt collect`)")->required();
  verify->add_option("--tree", vo->tree_path, "Your tree file (or mission file), the one you handed over")
      ->required();
  verify->add_option("--mission", vo->mission_path, "Your plaintext mission: check each h_s and h_a against it");
  verify->add_option("--operator-key", vo->operator_key,
                     "The operator's public key (PEM); default: the key the receipt names, which proves less");
  verify->add_flag("--json", vo->json, "Print {valid, proven, missing, doubled, problems, ...} as JSON");
  OnRun(verify, [vo] { return RunVerifyReceipt(*vo); });
}

}  // namespace swarmproof::swarmctl
