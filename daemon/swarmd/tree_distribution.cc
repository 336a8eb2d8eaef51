// The daemon's side of tree distribution (daemon.h says what it does; the
// policies are the core's: sync/tree_fetch.h whom to ask, sync/chunk_server.h
// whom to answer, merkle/chunk_proof.h what a chunk proves).
#include <spdlog/spdlog.h>

#include <algorithm>
#include <bit>

#include "daemon/swarmd/daemon.h"
#include "platform/credentials.h"
#include "platform/dds/contract.h"

namespace swarmproof {
namespace {

std::string Short(const Digest& d) { return d.empty() ? "-" : d.hex().substr(0, 12); }

// As wide as one sample comfortably carries (2^10 leaves, 32 KiB of
// SHA-256), so a tree of up to 1,024 operations comes in one chunk. Cutting
// small trees into ~16 chunks to share them among holders cost more than it
// saved: each holder asked makes a writer for the asker (kAsker), and with
// 100 robots fetching at once those writers' discovery made requests time
// out (docs/scale.md, "Tree distribution").
unsigned FetchChunkLog2(uint64_t size) {
  const int w = static_cast<int>(std::bit_width(size > 0 ? size - 1 : 0));
  return static_cast<unsigned>(std::clamp(w, 0, 10));
}

}  // namespace

Status Daemon::InitTreeDistribution(const dds::Place& here) {
  const auto& p = domain_.participant();
  using dds::Emplace;
  using dds::ContractReader;
  using dds::ContractWriter;
  // Chunks come to this robot's own partition (kAsker); it writes to each
  // asker's (chunk_reply_writers_).
  dds::Place mine = here;
  mine.serial = options_.identity.credential.serial;
  for (Status s : {Emplace(head_topic_, dds::Topic<swarmproof_wire_MissionHead>::Create(p), "head topic"),
                   Emplace(chunk_request_topic_, dds::Topic<swarmproof_wire_ChunkRequest>::Create(p), "chunk request topic"),
                   Emplace(chunk_reply_topic_, dds::Topic<swarmproof_wire_ChunkReply>::Create(p), "chunk reply topic")}) {
    if (!s.ok()) return s;
  }
  for (Status s : {Emplace(head_writer_, ContractWriter(*head_topic_, here), "head writer"),
                   Emplace(head_reader_, ContractReader(*head_topic_, here), "head reader"),
                   Emplace(chunk_request_writer_, ContractWriter(*chunk_request_topic_, here), "chunk request writer"),
                   Emplace(chunk_request_reader_, ContractReader(*chunk_request_topic_, here), "chunk request reader"),
                   Emplace(chunk_reply_reader_, ContractReader(*chunk_reply_topic_, mine), "chunk reply reader")}) {
    if (!s.ok()) return s;
  }
  for (Status s : {waitset_->Attach(*head_reader_), waitset_->Attach(*chunk_request_reader_),
                   waitset_->Attach(*chunk_reply_reader_)}) {
    if (!s.ok()) return s;
  }
  chunk_reply_writers_.emplace(*chunk_reply_topic_);
  return OkStatus();
}

Status Daemon::RestoreHead() {
  auto file = store_.LoadHead();
  if (!file.ok() && !file.Is(ErrorCode::kCorruption)) return file.failure();
  if (!file.ok()) {
    spdlog::error("{}", file.error());
    return OkStatus();
  }
  if (!file->has_value()) return OkStatus();
  const HeadAnnouncement a = (*file)->head;  // a copy: the file is dropped once the tree is built
  // Checked again, as a held announcement is: the file's bytes are no
  // signature, and the tree must be the one the head names.
  auto refuse = [&](const std::string& why) {
    spdlog::error("held head refused on restart: {}", why);
    store_.Quarantine("mission.head");
    return OkStatus();
  };
  auto kind = CheckHeadAnnouncement(a, options_.operator_key, std::nullopt);
  if (!kind.ok()) return refuse(kind.error());
  auto tree = std::make_shared<const MissionTree>(
      MissionTree::FromLeafHashes(a.head.scheme, a.head.algorithm, (*file)->leaves));
  file->reset();  // the file's copy of the leaves: the tree holds them now
  auto verdict = AcceptFetchedTree(a, std::move(tree), std::nullopt);
  if (!verdict.ok()) return refuse(verdict.error());
  std::optional<MissionState> state;
  auto loaded = store_.LoadState(verdict->tree);
  if (!loaded.ok() && !loaded.Is(ErrorCode::kCorruption)) return loaded.failure();
  if (!loaded.ok()) {
    spdlog::error("{}; starting the mission clean, peers will prove what was lost", loaded.error());
  } else if (loaded->has_value()) {
    state = std::move(**loaded);
  }
  held_head_ = a;
  robot_.SetMission(verdict->tree, std::move(state));
  spdlog::info("resumed mission {} version {} (fetched in chunks, held whole): i = {}/{}", Short(a.head.root),
               a.version, robot_.state().index(), robot_.state().size());
  Republish();
  return OkStatus();
}

void Daemon::TakeHeads() {
  auto batch = dds::TakeDecoded(*head_reader_, 4);
  if (!batch.ok()) {
    spdlog::warn("{}", batch.error());
    return;
  }
  if (batch->refused > 0) drops_.Garbled(batch->refused, "mission head", batch->last_refusal, NowMs());
  const uint64_t now = NowMs();
  for (const HeadAnnouncement& a : batch->messages) {
    const std::optional<HeldMission> held = Held();
    auto kind = CheckHeadAnnouncement(a, options_.operator_key, held);
    if (!kind.ok()) {
      if (rejected_log_.Allow(NowMs())) {
        spdlog::warn("mission head {} version {} rejected ({} announcements and heads so far): {}",
                     Short(a.head.root), a.version, rejected_ + 1, kind.error());
      }
      Refused(a.version, a.head.root, kind.error());
      continue;
    }
    if (*kind == AnnouncementVerdict::Kind::kAlreadyHeld) continue;
    if (fetching_) {
      const HeadAnnouncement& f = fetching_->head;
      if (f.head == a.head && f.version == a.version) continue;  // being fetched
      if (f.version > a.version) continue;                        // a newer one is being fetched
    }
    StartFetch(a, held, now);
  }
}

void Daemon::StartFetch(const HeadAnnouncement& a, std::optional<HeldMission> held, uint64_t wall_ms) {
  const ChunkTarget target{a.head.root, a.head.size, FetchChunkLog2(a.head.size)};
  // The tree's storage (2n - 1 digests) is reserved here, once the
  // operator's signature over n has checked.
  fetching_.emplace(Fetching{a, std::move(held), TreeFetch(a.head.scheme, a.head.algorithm, target), wall_ms});
  // Sources are offered as they show up: the push process's credential
  // (PollFetch) and each peer's next beacon of this root (OfferSource).
  spdlog::info("fetching mission {} version {} ({} operations) in {} chunk(s) of {} leaves", Short(a.head.root),
               a.version, a.head.size, fetching_->fetch.chunks(), uint64_t{1} << target.chunk_log2);
}

void Daemon::OfferSource(uint64_t serial, const Digest& root) {
  if (!fetching_ || !(root == fetching_->head.head.root)) return;
  fetching_->fetch.Offer(serial);
}

void Daemon::PollFetch(uint64_t wall_ms) {
  if (!fetching_) return;
  // The operator's push process serves the tree it announced; every robot
  // believed may hold it (asked only when no claiming source can be: a
  // robot that joins late and hears no holder, sync/tree_fetch.h).
  if (const Credential* op = keyring_.Find(Role::kOperator, 0); op != nullptr) fetching_->fetch.Offer(op->serial);
  for (uint64_t serial : keyring_.Serials(Role::kRobot)) {
    if (serial != options_.identity.credential.serial) fetching_->fetch.OfferCandidate(serial);
  }
  const Digest& root = fetching_->head.head.root;
  const unsigned w = fetching_->fetch.target().chunk_log2;
  for (const TreeFetch::Request& r : fetching_->fetch.Poll(wall_ms)) {
    const Credential* to = keyring_.BySerial(r.source);
    if (to == nullptr) continue;  // revoked meanwhile: the request times out, others are asked
    const dds::ChunkRequest q{options_.identity.credential.serial, r.source, root, w, r.chunk};
    if (auto s = dds::WriteSealed(*chunk_request_writer_, q, sealer_, *to); !s.ok()) {
      spdlog::warn("cannot ask for chunk {}: {}", r.chunk, s.error());
    }
  }
}

void Daemon::TakeChunkReplies(uint64_t wall_ms) {
  auto batch = dds::TakeOpened(*chunk_reply_reader_, 64, keyring_, Me());
  if (!batch.ok()) {
    spdlog::warn("{}", batch.error());
    return;
  }
  drops_.Count(*batch, "chunk reply", NowMs());
  if (!fetching_) return;  // late answers to a fetch done
  for (const auto& m : batch->messages) {
    const TreeFetch::Answer answer = fetching_->fetch.Take(m.sender.serial, m.message.chunk);
    if (answer.kind != TreeFetch::Answer::Kind::kForged) continue;
    ++forged_chunks_;
    status_->NoteSuspension();
    const Credential* c = keyring_.BySerial(m.sender.serial);
    spdlog::warn("forged chunk {} of mission {} from {}: {} ({}); not asking it again for this tree",
                 m.message.chunk.index, Short(fetching_->head.head.root),
                 c ? c->Describe() : "serial " + std::to_string(m.sender.serial),
                 ChunkFailureName(answer.error->failure), answer.error->message);
  }
  if (!fetching_->fetch.complete()) return;
  Fetching done = std::move(*fetching_);
  fetching_.reset();
  const TreeFetch::Counters& c = done.fetch.counters();
  auto merkle = done.fetch.Finish();
  if (!merkle.ok()) {
    spdlog::error("the fetched tree of {} does not close: {}", Short(done.head.head.root), merkle.error());
    return;
  }
  auto tree = std::make_shared<const MissionTree>(MissionTree::FromTree(std::move(merkle).value()));
  auto verdict = AcceptFetchedTree(done.head, tree, done.held);
  if (!verdict.ok()) {
    spdlog::warn("fetched mission {} version {} rejected: {}", Short(done.head.head.root), done.head.version,
                 verdict.error());
    Refused(done.head.version, done.head.head.root, verdict.error());
    return;
  }
  spdlog::info("fetched mission {} in {} ms: {} chunk(s) kept ({} late) of {} request(s) ({} to peers not heard "
               "holding it), {} forged, {} timed out, {} unsolicited",
               Short(done.head.head.root), wall_ms - done.started_ms, c.kept, c.late, c.requests,
               c.candidate_requests, c.forged, c.timed_out, c.unsolicited);
  AcceptHead(done.head, *verdict);
}

void Daemon::AcceptHead(const HeadAnnouncement& a, const AnnouncementVerdict& verdict) {
  if (auto s = store_.SaveHead(a, *verdict.tree); !s.ok()) spdlog::error("cannot persist the mission: {}", s.error());
  held_head_ = a;
  held_.reset();
  AdoptTree(a.version, verdict);
  Republish();
  PublishStatus();
}

void Daemon::ServeChunks(uint64_t wall_ms) {
  auto batch = dds::TakeOpened(*chunk_request_reader_, 64, keyring_, Me());
  if (!batch.ok()) {
    spdlog::warn("{}", batch.error());
    return;
  }
  drops_.Count(*batch, "chunk request", NowMs());
  if (!robot_.has_mission()) return;
  const MerkleTree& tree = robot_.state().tree().tree();
  std::function<void(TreeChunk*)> tamper;
  if (options_.tampering) tamper = [&](TreeChunk* c) { options_.tampering->TamperChunk(tree, c); };
  dds::AnswerChunkRequests(std::move(batch->messages), tree, chunk_server_, *chunk_reply_writers_, sealer_, keyring_,
                           wall_ms, tamper);
}

}  // namespace swarmproof
