// swarmproof_dds_bench: the round trip of one proof query over Cyclone DDS on
// loopback, measured the way swarmd would live it: a verifier writes a
// ProofQuery (count = 1, random start) and the clock stops when it has taken,
// decoded and verified the ProofReply against its own tree.
//
// Two processes, because Cyclone delivers between participants of one process
// without touching a socket: the verifier (this process) spawns the same
// binary in the prover role. Both build the same mission (from --ops and
// --seed), so the verifier checks proofs against a tree it holds itself, as a
// robot does. Everything goes through the daemon's path: Domain pinned to
// loopback (platform/dds/config.h), the cell partitions and QoS presets of
// daemon/swarmd/daemon.cc (writers in "cell.0.0", readers in its 3 x 3
// neighbourhood, queries Reliable(64), replies Reliable(256)), a WaitSet for
// wake-up, TakeDecoded / EncodeAndWrite through the codec, MissionState::Prove
// and MissionTree::Verify. SyncEngine is left out on purpose: its per-peer
// rate limit (5 queries/s) would make the benchmark measure the limiter.
//
// This is a benchmark, not a test: the figures are informational and depend
// on how busy the machine is. tools/bench/dds_rtt.sh runs it beside ddsperf's
// ping/pong and compares. The exit status is non-zero only when the exchange
// itself failed (no discovery, a proof that does not verify, too many lost
// replies), never because of a slow figure.
//
// With authentication (the default, as swarmd runs) every query and reply is
// sealed and opened by the sealed codec (platform/dds/sealed_codec.h): a
// ChaCha20-Poly1305 MAC under the X25519 link key of the two robots, with
// its replay window. --no-auth measures the unsealed path of before, for the
// ratio; both processes are enrolled in memory by a fixed test operator (no
// credential exchange: what is timed is the per-message cost). Before the
// DDS run the verifier also times the primitives themselves, in process:
// an Ed25519 signature and its check, a MAC and its check, a sealed and
// opened Perception-sized box, and reports the bytes each seal adds.
//
// Usage: swarmproof_dds_bench [--domain 201] [--ops 1024] [--queries 2000]
//                             [--warmup 200] [--seed 1] [--timeout-ms 1000]
//                             [--no-auth] [--json]
// (--role prover and the options after it are for the spawned child only.)
#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "platform/dds/codec.h"
#include "platform/dds/sealed_codec.h"
#include "platform/dds/contract.h"
#include "platform/dds/entities.h"
#include "platform/dds/topics.h"
#include "mission/mission_tree.h"
#include "sync/mission_state.h"
#include "sync/messages.h"
#include "crypto/x25519.h"
#include "trust/credential.h"
#include "trust/seal.h"

extern char** environ;

namespace {

using namespace swarmproof;
using Clock = std::chrono::steady_clock;
using std::chrono::milliseconds;

constexpr TreeScheme kScheme = TreeScheme::kRfc9162;
constexpr HashAlgorithm kAlgorithm = HashAlgorithm::kSha256;
// The brief of this benchmark reserves these ids; other suites use others, so
// runs in parallel with them do not share a domain.
constexpr uint32_t kMinDomain = 200;
constexpr uint32_t kMaxDomain = 210;
// Both robots stand in cell (0, 0), as two robots in range of each other.
constexpr Position kHere{0.5, 0.5};
// A query id no timed query uses, for the serialized-size probe at the end.
constexpr uint32_t kProbeQueryId = 0xffffffffu;

struct Options {
  std::string role = "verifier";
  uint32_t domain = 201;
  uint64_t ops = 1024;
  uint32_t queries = 2000;
  uint32_t warmup = 200;
  uint64_t seed = 1;
  bool json = false;
  bool auth = true;
  uint32_t timeout_ms = 1000;  // per timed query; a reliable reply should never need it
  // Prover only.
  RobotId prover_id = 0;
  RobotId verifier_id = 0;
  int report_fd = -1;
  uint32_t max_seconds = 120;  // the prover leaves by itself whatever happens
};

int64_t Ns(Clock::duration d) { return std::chrono::duration_cast<std::chrono::nanoseconds>(d).count(); }

// The mission both processes build: `n` generic operations whose evidence is
// derived from their index, so prover and verifier agree without exchanging
// a tree file.
std::shared_ptr<const MissionTree> BuildTree(uint64_t n, uint64_t seed, std::vector<OperationHashes>* evidence) {
  Hasher hasher(kAlgorithm);
  evidence->clear();
  evidence->reserve(n);
  for (uint64_t k = 0; k < n; ++k) {
    const std::string tag = std::to_string(seed) + "/" + std::to_string(k);
    evidence->push_back(OperationHashes{hasher.Hash("sensor " + tag), hasher.Hash("action " + tag), std::nullopt});
  }
  return std::make_shared<const MissionTree>(MissionTree::FromOperations(kScheme, kAlgorithm, *evidence));
}

template <typename T>
T OrDie(Result<T> r, const char* role, const char* what) {
  if (!r.ok()) {
    std::fprintf(stderr, "%s: %s: %s\n", role, what, r.error().c_str());
    std::exit(1);
  }
  return std::move(r).value();
}

void OrDie(const Status& s, const char* role, const char* what) {
  if (!s.ok()) {
    std::fprintf(stderr, "%s: %s: %s\n", role, what, s.error().c_str());
    std::exit(1);
  }
}

// Nearest-rank percentile of sorted values, p in (0, 1].
double Percentile(const std::vector<int64_t>& sorted, double p) {
  if (sorted.empty()) return 0;
  const size_t rank = static_cast<size_t>(std::ceil(p * static_cast<double>(sorted.size())));
  return static_cast<double>(sorted[std::clamp<size_t>(rank, 1, sorted.size()) - 1]);
}

struct Summary {
  double median_us = 0, p90_us = 0, p99_us = 0, mean_us = 0, min_us = 0, max_us = 0;
  size_t count = 0;
};

Summary Summarise(std::vector<int64_t> ns) {
  Summary s;
  if (ns.empty()) return s;
  std::sort(ns.begin(), ns.end());
  double sum = 0;
  for (int64_t v : ns) sum += static_cast<double>(v);
  s.count = ns.size();
  s.median_us = Percentile(ns, 0.5) / 1e3;
  s.p90_us = Percentile(ns, 0.9) / 1e3;
  s.p99_us = Percentile(ns, 0.99) / 1e3;
  s.mean_us = sum / static_cast<double>(ns.size()) / 1e3;
  s.min_us = static_cast<double>(ns.front()) / 1e3;
  s.max_us = static_cast<double>(ns.back()) / 1e3;
  return s;
}

nlohmann::ordered_json ToJson(const Summary& s) {
  return {{"median_us", s.median_us}, {"p90_us", s.p90_us}, {"p99_us", s.p99_us}, {"mean_us", s.mean_us},
          {"min_us", s.min_us},       {"max_us", s.max_us}, {"count", s.count}};
}

// ---- Authentication: both ends enrolled by one fixed operator, in memory.

Identity BenchIdentity(RobotId id) {
  Identity identity;
  for (size_t i = 0; i < 32; ++i) {
    identity.signing_key[i] = static_cast<uint8_t>(id * 7 + i);
    identity.agreement_key[i] = static_cast<uint8_t>(id * 11 + 3 * i);
  }
  Ed25519PrivateKey operator_key{};
  operator_key.fill(0x5a);
  Credential c;
  c.role = Role::kRobot;
  c.id = id;
  c.serial = id;
  c.signing_key = Ed25519PublicKeyOf(identity.signing_key).value();
  c.agreement_key = X25519PublicKeyOf(identity.agreement_key).value();
  c.not_before_ms = 0;
  c.not_after_ms = UINT64_MAX;
  identity.credential = IssueCredential(c, operator_key).value();
  return identity;
}

Ed25519PublicKey BenchOperator() {
  Ed25519PrivateKey k{};
  k.fill(0x5a);
  return Ed25519PublicKeyOf(k).value();
}

// One end's sealing and opening, or nothing when --no-auth.
struct Trust {
  Trust(const Options& o, RobotId self, RobotId peer, uint64_t session)
      : sealer(BenchIdentity(self), o.domain, session),
        keyring(BenchOperator(), o.domain, BenchIdentity(self)),
        peer_credential(BenchIdentity(peer).credential),
        me{self, self, 1} {
    (void)keyring.Admit(peer_credential, 1);
  }
  Sealer sealer;
  Keyring keyring;
  Credential peer_credential;
  dds::Receiver me;
};

template <typename Wire, typename Message>
Status Send(dds::Writer<Wire>& w, const Message& m, Trust* trust) {
  return trust ? dds::WriteSealed(w, m, trust->sealer, trust->peer_credential) : dds::EncodeAndWrite(w, m);
}

// The messages taken, and how many were refused (garbled or unauthenticated).
template <typename Message, typename Wire>
Result<std::pair<std::vector<Message>, size_t>> Take(dds::Reader<Wire>& r, size_t max, Trust* trust) {
  std::vector<Message> out;
  if (trust) {
    auto b = dds::TakeOpened(r, max, trust->keyring, trust->me);
    if (!b.ok()) return b.failure();
    for (auto& o : b->messages) out.push_back(std::move(o.message));
    return std::make_pair(std::move(out), b->refused + b->garbled);
  }
  auto b = dds::TakeDecoded(r, max);
  if (!b.ok()) return b.failure();
  return std::make_pair(std::move(b->messages), b->refused);
}

// The primitives' costs per message, timed in this process.
struct Costs {
  Summary sign, check_signature, mac, check_mac, box_perception, open_perception;
  // A box an outsider forges under a known serial with a session never
  // seen, refused (one HKDF and one failed open); and the X25519 agreement
  // each such forgery cost on top when none was kept per peer.
  Summary forged_box, agreement;
  size_t beacon_seal_bytes = 0, reply_seal_bytes = 0;
};

Costs TimePrimitives(const Options& o, const ProofReply& reply, const Beacon& beacon) {
  constexpr int kRounds = 2000;
  Sealer a(BenchIdentity(1), o.domain, 1);
  Keyring b(BenchOperator(), o.domain, BenchIdentity(2));
  (void)b.Admit(BenchIdentity(1).credential, 1);
  const Credential to = BenchIdentity(2).credential;
  // Bodies the size of the canonical bytes the sealed codec signs / MACs.
  const std::vector<uint8_t> beacon_body(WireSize(PeerMessage{beacon}), 0x42);
  const std::vector<uint8_t> reply_body(WireSize(PeerMessage{reply}), 0x42);
  const std::vector<uint8_t> perception(600, 0x24), header(4, 0);
  std::vector<int64_t> sign, check, mac, check_mac, box, open, forged, agreement;
  const X25519PrivateKey mine = BenchIdentity(2).agreement_key;
  const X25519PublicKey theirs = BenchIdentity(1).credential.agreement_key;
  for (int i = 0; i < kRounds; ++i) {
    auto t0 = Clock::now();
    Seal s = a.Sign(Channel::kBeacon, beacon_body).value();
    auto t1 = Clock::now();
    const bool ok1 = b.CheckSigned(Channel::kBeacon, s, beacon_body, 1).ok();
    auto t2 = Clock::now();
    Sealer::Boxed m = a.Box(Channel::kProofReply, to, reply_body, {}).value();
    auto t3 = Clock::now();
    const bool ok2 = b.OpenBox(Channel::kProofReply, m.seal, to.serial, reply_body, {}, 1).ok();
    auto t4 = Clock::now();
    Sealer::Boxed p = a.Box(Channel::kProofQuery, to, header, perception).value();
    auto t5 = Clock::now();
    const bool ok3 = b.OpenBox(Channel::kProofQuery, p.seal, to.serial, header, p.ciphertext, 1).ok();
    auto t6 = Clock::now();
    const Seal forgery{1, 1000000 + static_cast<uint64_t>(i), 1, std::vector<uint8_t>(kAeadTagSize, 0x5a)};
    auto t7 = Clock::now();
    const bool refused = !b.OpenBox(Channel::kProofQuery, forgery, to.serial, header, p.ciphertext, 1).ok();
    auto t8 = Clock::now();
    const bool derived = X25519Agree(mine, theirs).ok();
    auto t9 = Clock::now();
    if (!ok1 || !ok2 || !ok3 || !refused || !derived) {
      std::fprintf(stderr, "verifier: a seal timed in process did not check\n");
      std::exit(1);
    }
    sign.push_back(Ns(t1 - t0));
    check.push_back(Ns(t2 - t1));
    mac.push_back(Ns(t3 - t2));
    check_mac.push_back(Ns(t4 - t3));
    box.push_back(Ns(t5 - t4));
    open.push_back(Ns(t6 - t5));
    forged.push_back(Ns(t8 - t7));
    agreement.push_back(Ns(t9 - t8));
  }
  Costs c{Summarise(sign),      Summarise(check),  Summarise(mac),    Summarise(check_mac),
          Summarise(box),       Summarise(open),   Summarise(forged), Summarise(agreement)};
  c.beacon_seal_bytes = SealedWireSize(PeerMessage{beacon}, kEd25519SignatureSize) - WireSize(PeerMessage{beacon});
  c.reply_seal_bytes = SealedWireSize(PeerMessage{reply}, kAeadTagSize) - WireSize(PeerMessage{reply});
  return c;
}

// ---- Prover

std::atomic<bool> g_stop{false};
extern "C" void OnTerm(int) { g_stop.store(true); }

int RunProver(const Options& o) {
  constexpr const char* kRole = "prover";
  std::vector<OperationHashes> evidence;
  auto tree = BuildTree(o.ops, o.seed, &evidence);
  MissionState state(tree);
  TreeHasher hasher(kScheme, kAlgorithm);
  for (const OperationHashes& e : evidence) OrDie(state.Complete(hasher, e, Origin::kPerformed, o.prover_id), kRole, "complete");
  const Digest root = tree->root();

  struct sigaction sa {};
  sa.sa_handler = OnTerm;
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
  const pid_t parent = getppid();

  dds::Domain domain = OrDie(dds::Domain::Create(o.domain), kRole, "domain");
  auto query_topic = OrDie(dds::Topic<swarmproof_wire_ProofQuery>::Create(domain.participant()), kRole, "query topic");
  auto reply_topic = OrDie(dds::Topic<swarmproof_wire_ProofReply>::Create(domain.participant()), kRole, "reply topic");
  // Both sides in cell (0, 0), with swarmd's QoS and partitions.
  auto query_reader = OrDie(dds::ContractReader(query_topic, dds::Place{}), kRole, "query reader");
  auto reply_writer = OrDie(dds::ContractWriter(reply_topic, dds::Place{}), kRole, "reply writer");
  std::optional<Trust> trust;
  if (o.auth) trust.emplace(o, o.prover_id, o.verifier_id, 2);
  dds::WaitSet waitset = OrDie(dds::WaitSet::Create(domain.participant()), kRole, "wait set");
  OrDie(waitset.Attach(query_reader), kRole, "attach");

  // Service time: from the wake-up to the last reply written, i.e. what the
  // prover adds to the verifier's round trip beyond DDS and the scheduler.
  std::vector<int64_t> service_ns;
  service_ns.reserve(o.warmup + o.queries + 16);
  uint64_t answered = 0, ignored = 0, refused = 0;
  const auto give_up = Clock::now() + std::chrono::seconds(o.max_seconds);
  // Short waits so that SIGTERM (which only sets a flag) and a vanished
  // parent are noticed within 100 ms.
  while (!g_stop.load() && Clock::now() < give_up && getppid() == parent) {
    auto woke = waitset.Wait(milliseconds(100));
    if (!woke.ok() || *woke == 0) continue;
    const auto t_wake = Clock::now();
    auto batch = Take<ProofQuery>(query_reader, 256, trust ? &*trust : nullptr);
    if (!batch.ok()) {
      std::fprintf(stderr, "prover: %s\n", batch.error().c_str());
      continue;
    }
    refused += batch->second;
    bool wrote = false;
    for (const ProofQuery& q : batch->first) {
      if (q.to != o.prover_id || q.root != root || q.start >= state.index() || q.count == 0) {
        ++ignored;
        continue;
      }
      const uint64_t end = std::min<uint64_t>({state.index(), q.start + q.count, q.start + kMaxProofsPerQuery});
      for (uint64_t k = q.start; k < end; ++k) {
        ProofReply r{o.prover_id, q.from, root, q.query_id, state.Prove(k), kHere};
        if (Status s = Send(reply_writer, r, trust ? &*trust : nullptr); !s.ok()) {
          std::fprintf(stderr, "prover: %s\n", s.error().c_str());
          continue;
        }
        wrote = true;
      }
      ++answered;
    }
    if (wrote) service_ns.push_back(Ns(Clock::now() - t_wake));
  }

  if (o.report_fd >= 0) {
    const Summary s = Summarise(std::move(service_ns));
    nlohmann::ordered_json report = {{"answered", answered}, {"ignored", ignored}, {"refused", refused},
                             {"service", ToJson(s)}};
    const std::string text = report.dump() + "\n";
    ssize_t written = write(o.report_fd, text.data(), text.size());
    (void)written;  // the verifier reports a missing report itself
    close(o.report_fd);
  }
  return 0;
}

// ---- Verifier

struct Child {
  pid_t pid = -1;
  int report_fd = -1;  // read end of the prover's report pipe
};

// Spawned before this process creates its Domain, so that no Cyclone thread
// exists when the child is made.
Child SpawnProver(const Options& o) {
  int fds[2];
  if (pipe(fds) != 0) {
    std::perror("pipe");
    std::exit(1);
  }
  fcntl(fds[0], F_SETFD, FD_CLOEXEC);  // the child keeps only the write end
  std::vector<std::string> args = {"/proc/self/exe",
                                   "--role",        "prover",
                                   "--domain",      std::to_string(o.domain),
                                   "--ops",         std::to_string(o.ops),
                                   "--seed",        std::to_string(o.seed),
                                   "--prover-id",   std::to_string(o.prover_id),
                                   "--verifier-id", std::to_string(o.verifier_id),
                                   "--report-fd",   std::to_string(fds[1]),
                                   "--max-seconds", std::to_string(o.max_seconds)};
  if (!o.auth) args.push_back("--no-auth");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), environ);
  close(fds[1]);
  if (rc != 0) {
    std::fprintf(stderr, "verifier: cannot spawn the prover: %s\n", std::strerror(rc));
    std::exit(1);
  }
  return Child{pid, fds[0]};
}

// SIGTERM, then SIGKILL if the prover has not left within 5 s (deleting a
// reliable writer may linger up to 1 s for acknowledgements). Returns the
// report line, or an empty string.
std::string StopProver(Child& child) {
  if (child.pid <= 0) return {};
  kill(child.pid, SIGTERM);
  const auto deadline = Clock::now() + std::chrono::seconds(5);
  int status = 0;
  while (waitpid(child.pid, &status, WNOHANG) == 0) {
    if (Clock::now() > deadline) {
      kill(child.pid, SIGKILL);
      waitpid(child.pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(milliseconds(10));
  }
  child.pid = -1;
  // The child has exited, so its write end is closed: this read cannot block.
  std::string report;
  char buffer[4096];
  ssize_t n;
  while ((n = read(child.report_fd, buffer, sizeof(buffer))) > 0) report.append(buffer, static_cast<size_t>(n));
  close(child.report_fd);
  return report;
}

struct Sample {
  int64_t total_ns;   // write start -> verified
  int64_t write_ns;   // encode + dds_write
  int64_t wait_ns;    // write returned -> the wake-up that brought the reply
  int64_t take_ns;    // take + decode
  int64_t verify_ns;  // MissionTree::Verify
};

int RunVerifier(Options o) {
  constexpr const char* kRole = "verifier";
  // Ids from the pid: two benchmarks sharing a domain by mistake then ignore
  // each other's queries (their timings would still suffer).
  o.verifier_id = 1'000'000u + static_cast<RobotId>(getpid() % 1'000'000) * 2u;
  o.prover_id = o.verifier_id + 1;
  // The prover's own deadline, should this process hang: generous for a busy
  // machine (at least 50 queries/s) yet finite.
  o.max_seconds = 60 + (o.warmup + o.queries) / 50;
  Child child = SpawnProver(o);

  std::vector<OperationHashes> evidence;
  auto tree = BuildTree(o.ops, o.seed, &evidence);
  TreeHasher hasher(kScheme, kAlgorithm);

  auto fail = [&](const std::string& why) {
    std::fprintf(stderr, "verifier: %s\n", why.c_str());
    StopProver(child);
    std::exit(1);
  };

  auto domain_r = dds::Domain::Create(o.domain);
  if (!domain_r.ok()) fail("domain: " + domain_r.error());
  dds::Domain domain = std::move(domain_r).value();
  auto query_topic = OrDie(dds::Topic<swarmproof_wire_ProofQuery>::Create(domain.participant()), kRole, "query topic");
  auto reply_topic = OrDie(dds::Topic<swarmproof_wire_ProofReply>::Create(domain.participant()), kRole, "reply topic");
  auto query_writer = OrDie(dds::ContractWriter(query_topic, dds::Place{}), kRole, "query writer");
  auto reply_reader = OrDie(dds::ContractReader(reply_topic, dds::Place{}), kRole, "reply reader");
  std::optional<Trust> trust;
  if (o.auth) trust.emplace(o, o.verifier_id, o.prover_id, 1);
  Trust* t = trust ? &*trust : nullptr;
  dds::WaitSet waitset = OrDie(dds::WaitSet::Create(domain.participant()), kRole, "wait set");
  OrDie(waitset.Attach(reply_reader), kRole, "attach");

  const auto t_discovery = Clock::now();
  if (!dds::WaitForMatched(query_writer, 1, std::chrono::seconds(15)) ||
      !dds::WaitForMatched(reply_reader, 1, std::chrono::seconds(15))) {
    fail("the prover was not discovered within 15 s");
  }
  const double discovery_ms = static_cast<double>(Ns(Clock::now() - t_discovery)) / 1e6;

  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<uint64_t> pick(0, o.ops - 1);
  ProofQuery query;
  query.from = o.verifier_id;
  query.to = o.prover_id;
  query.root = tree->root();
  query.count = 1;
  query.position = kHere;
  uint32_t next_id = 1;
  uint64_t stale = 0, spurious_wakes = 0;
  size_t reply_bytes = 0, path_length_sum = 0;

  // One round trip; nullopt on time-out. A reply to an earlier, timed-out
  // query is counted as stale and skipped.
  auto round_trip = [&](uint64_t start, uint32_t id, milliseconds timeout) -> std::optional<Sample> {
    query.start = start;
    query.query_id = id;
    const auto t0 = Clock::now();
    if (Status s = Send(query_writer, query, t); !s.ok()) fail("write query: " + s.error());
    const auto t_sent = Clock::now();
    const auto deadline = t_sent + timeout;
    while (true) {
      const auto now = Clock::now();
      if (now >= deadline) return std::nullopt;
      const auto left = std::chrono::duration_cast<milliseconds>(deadline - now) + milliseconds(1);
      auto woke = waitset.Wait(left);
      if (!woke.ok()) fail("wait: " + woke.error());
      const auto t_wake = Clock::now();
      auto batch = Take<ProofReply>(reply_reader, 16, t);
      if (!batch.ok()) fail("take: " + batch.error());
      if (batch->second > 0) fail("a reply did not decode or open");
      const auto t_taken = Clock::now();
      if (batch->first.empty()) ++spurious_wakes;
      for (const ProofReply& r : batch->first) {
        if (r.from != o.prover_id || r.to != o.verifier_id || r.query_id != id) {
          ++stale;
          continue;
        }
        if (r.root != tree->root() || r.proof.inclusion.index != start) fail("reply for the wrong root or operation");
        if (Status s = tree->Verify(hasher, r.proof); !s.ok()) fail("proof did not verify: " + s.error());
        const auto t_verified = Clock::now();
        reply_bytes = WireSize(PeerMessage{r});
        path_length_sum += r.proof.inclusion.path.size();
        return Sample{Ns(t_verified - t0), Ns(t_sent - t0), Ns(t_wake - t_sent), Ns(t_taken - t_wake),
                      Ns(t_verified - t_taken)};
      }
    }
  };

  // Warm-up: the first samples after matching pay for the remote side's
  // discovery finishing (a reliable writer retransmits after a heartbeat)
  // and for cold caches and page faults on both sides.
  uint32_t warmup_timeouts = 0;
  for (uint32_t i = 0; i < o.warmup; ++i) {
    if (!round_trip(pick(rng), next_id++, milliseconds(2000))) ++warmup_timeouts;
    if (warmup_timeouts >= 5) fail("5 warm-up queries went unanswered for 2 s each");
  }

  std::vector<Sample> samples;
  samples.reserve(o.queries);
  path_length_sum = 0;
  uint32_t timeouts = 0;
  const auto t_run = Clock::now();
  uint32_t timeouts_in_a_row = 0;
  for (uint32_t i = 0; i < o.queries; ++i) {
    std::optional<Sample> s = round_trip(pick(rng), next_id++, milliseconds(o.timeout_ms));
    if (s) {
      samples.push_back(*s);
      timeouts_in_a_row = 0;
      continue;
    }
    // Bounded however long the run: a dead prover or three silent queries in
    // a row end it at once, and more than 1% lost is refused below anyway.
    int status = 0;
    if (waitpid(child.pid, &status, WNOHANG) == child.pid) {
      child.pid = -1;
      fail("the prover exited during the run");
    }
    if (++timeouts > o.queries / 100 || ++timeouts_in_a_row >= 3) break;
  }
  const double run_s = static_cast<double>(Ns(Clock::now() - t_run)) / 1e9;
  // Lost replies on a reliable loopback link mean something is broken, not
  // slow: refuse to report a median over what survived.
  if (samples.empty() || timeouts > o.queries / 100 || samples.size() + timeouts < o.queries) {
    fail(std::to_string(timeouts) + " of " + std::to_string(o.queries) + " queries timed out");
  }

  // What Cyclone actually serialised for one reply (its CDR payload with the
  // 4-byte encapsulation header), as a check on WireSize: taken with
  // dds_takecdr, outside the timed loop, as it bypasses the codec.
  std::optional<uint32_t> serdata_bytes;
  {
    query.start = 0;
    query.query_id = kProbeQueryId;
    if (Send(query_writer, query, t).ok()) {
      const auto deadline = Clock::now() + std::chrono::seconds(2);
      while (!serdata_bytes && Clock::now() < deadline) {
        (void)waitset.Wait(milliseconds(100));
        struct ddsi_serdata* sd = nullptr;
        dds_sample_info_t info;
        while (dds_takecdr(reply_reader.handle(), &sd, 1, &info, DDS_ANY_STATE) == 1) {
          if (info.valid_data) serdata_bytes = ddsi_serdata_size(sd);
          ddsi_serdata_unref(sd);
          sd = nullptr;
        }
      }
    }
  }

  const std::string prover_report = StopProver(child);
  nlohmann::ordered_json prover = nlohmann::ordered_json::parse(prover_report, nullptr, /*allow_exceptions=*/false);

  std::vector<int64_t> total, write_ns, wait_ns, take_ns, verify_ns;
  for (const Sample& s : samples) {
    total.push_back(s.total_ns);
    write_ns.push_back(s.write_ns);
    wait_ns.push_back(s.wait_ns);
    take_ns.push_back(s.take_ns);
    verify_ns.push_back(s.verify_ns);
  }
  const Summary rtt = Summarise(total);
  const Summary s_write = Summarise(write_ns), s_wait = Summarise(wait_ns), s_take = Summarise(take_ns),
                s_verify = Summarise(verify_ns);
  const size_t query_bytes = WireSize(PeerMessage{query});
  const double mean_path = static_cast<double>(path_length_sum) / static_cast<double>(samples.size());
  const bool have_prover = !prover.is_discarded() && prover.contains("service");
  ProofReply example{o.prover_id, o.verifier_id, tree->root(), 1, {}, kHere};
  {
    MissionState full(tree);
    for (const OperationHashes& e : evidence) (void)full.Complete(hasher, e, Origin::kPerformed, o.prover_id);
    example.proof = full.Prove(o.ops / 2);
  }
  const Costs costs = TimePrimitives(o, example, Beacon{o.verifier_id, tree->root(), o.ops, kHere});

  if (o.json) {
    nlohmann::ordered_json out = {
        {"benchmark", "swarmproof_dds_bench"},
        {"domain", o.domain},
        {"ops", o.ops},
        {"scheme", std::string(TreeSchemeName(kScheme))},
        {"hash", std::string(HashAlgorithmName(kAlgorithm))},
        {"queries", o.queries},
        {"warmup", o.warmup},
        {"timeouts", timeouts},
        {"warmup_timeouts", warmup_timeouts},
        {"stale_replies", stale},
        {"spurious_wakes", spurious_wakes},
        {"discovery_ms", discovery_ms},
        {"run_s", run_s},
        {"rtt", ToJson(rtt)},
        {"breakdown", {{"write", ToJson(s_write)}, {"wait", ToJson(s_wait)}, {"take_decode", ToJson(s_take)},
                       {"verify", ToJson(s_verify)}}},
        {"wire", {{"reply_bytes", reply_bytes}, {"query_bytes", query_bytes}, {"mean_path_hashes", mean_path}}},
        {"auth", o.auth},
        {"primitives",
         {{"ed25519_sign", ToJson(costs.sign)}, {"ed25519_check", ToJson(costs.check_signature)},
          {"mac_reply", ToJson(costs.mac)}, {"check_mac_reply", ToJson(costs.check_mac)},
          {"box_perception_600B", ToJson(costs.box_perception)}, {"open_perception_600B", ToJson(costs.open_perception)},
          {"forged_box_new_session", ToJson(costs.forged_box)},
          {"x25519_agreement", ToJson(costs.agreement)},
          {"beacon_seal_bytes", costs.beacon_seal_bytes}, {"reply_seal_bytes", costs.reply_seal_bytes}}},
    };
    out["wire"]["reply_serdata_bytes"] = serdata_bytes ? nlohmann::ordered_json(*serdata_bytes) : nlohmann::ordered_json(nullptr);
    out["prover"] = have_prover ? prover : nlohmann::ordered_json(nullptr);
    std::printf("%s\n", out.dump(2).c_str());
  } else {
    std::printf("swarmproof_dds_bench: proof query round trip over Cyclone DDS, loopback, domain %u\n", o.domain);
    std::printf("  mission     %" PRIu64 " operations (%s, %s), all complete on the prover; mean path %.2f hashes\n",
                o.ops, std::string(TreeSchemeName(kScheme)).c_str(), std::string(HashAlgorithmName(kAlgorithm)).c_str(),
                mean_path);
    std::printf("  queries     %u timed (count=1, random start) after %u warm-up; %u timed out, %" PRIu64
                " stale, %" PRIu64 " spurious wake-ups; discovery %.1f ms, run %.2f s\n",
                o.queries, o.warmup, timeouts, stale, spurious_wakes, discovery_ms, run_s);
    std::printf("  round trip  median %.1f us  p90 %.1f us  p99 %.1f us  mean %.1f us  (min %.1f, max %.1f)\n",
                rtt.median_us, rtt.p90_us, rtt.p99_us, rtt.mean_us, rtt.min_us, rtt.max_us);
    std::printf("  breakdown   medians: encode+write %.1f us, wait for reply %.1f us, take+decode %.1f us, verify %.1f us\n",
                s_write.median_us, s_wait.median_us, s_take.median_us, s_verify.median_us);
    if (have_prover) {
      std::printf("  prover      %s answered; wake-up -> reply written median %.1f us, p99 %.1f us\n",
                  prover["answered"].dump().c_str(), prover["service"]["median_us"].get<double>(),
                  prover["service"]["p99_us"].get<double>());
    } else {
      std::printf("  prover      no report\n");
    }
    std::printf("  wire        ProofReply %zu B (XCDR1 sample", reply_bytes);
    if (serdata_bytes) std::printf("; Cyclone serialised %u B incl. encapsulation", *serdata_bytes);
    std::printf("), ProofQuery %zu B\n", query_bytes);
    std::printf("  auth        %s\n", o.auth ? "on: every query and reply MACed and opened (sealed codec)" : "off");
    std::printf("  primitives  medians: Ed25519 sign %.1f us, check %.1f us; reply MAC %.1f us, check %.1f us; "
                "600 B box seal %.1f us, open %.1f us; seals add %zu B (beacon) and %zu B (reply)\n",
                costs.sign.median_us, costs.check_signature.median_us, costs.mac.median_us, costs.check_mac.median_us,
                costs.box_perception.median_us, costs.open_perception.median_us, costs.beacon_seal_bytes,
                costs.reply_seal_bytes);
    std::printf("  forgeries   a box under a known serial and a new session, refused: median %.1f us; with an X25519"
                " agreement per session as well (%.1f us), it cost %.1f us: x%.3f of that\n",
                costs.forged_box.median_us, costs.agreement.median_us,
                costs.forged_box.median_us + costs.agreement.median_us,
                costs.forged_box.median_us / std::max(costs.forged_box.median_us + costs.agreement.median_us, 1e-9));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Proof query round trip over Cyclone DDS on loopback (see tools/bench/dds_rtt.sh)"};
  app.add_option("--domain", o.domain, "DDS domain id (200..210)")->check(CLI::Range(kMinDomain, kMaxDomain));
  app.add_option("--ops", o.ops, "operations in the mission")->check(CLI::Range(uint64_t{1}, uint64_t{1} << 20));
  app.add_option("--queries", o.queries, "timed queries")->check(CLI::Range(1u, 1'000'000u));
  app.add_option("--warmup", o.warmup, "untimed queries first")->check(CLI::Range(0u, 1'000'000u));
  app.add_option("--seed", o.seed, "mission and query-start seed");
  app.add_option("--timeout-ms", o.timeout_ms, "per timed query")->check(CLI::Range(10u, 60'000u));
  app.add_flag("--json", o.json, "JSON output");
  app.add_flag("!--no-auth", o.auth, "Unsealed queries and replies (the path before authentication), for the ratio");
  // For the spawned prover.
  app.add_option("--role", o.role)->check(CLI::IsMember({"verifier", "prover"}))->group("");
  app.add_option("--prover-id", o.prover_id)->group("");
  app.add_option("--verifier-id", o.verifier_id)->group("");
  app.add_option("--report-fd", o.report_fd)->group("");
  app.add_option("--max-seconds", o.max_seconds)->group("");
  CLI11_PARSE(app, argc, argv);
  return o.role == "prover" ? RunProver(o) : RunVerifier(o);
}
