#include "tools/swarmctl/tree_server.h"

#include <chrono>
#include <variant>

#include "platform/credentials.h"
#include "platform/dds/contract.h"

namespace swarmproof {
namespace {

// The operator's workstation sends the first copy to every robot at once:
// a larger budget than a robot's (sync/chunk_server.h's defaults).
ChunkServeConfig OperatorBudget() {
  ChunkServeConfig c;
  c.chunks_per_second_per_asker = 200;
  c.bytes_per_second_total = 64.0 * 1024 * 1024;
  return c;
}

uint64_t SteadyMs() {
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                   std::chrono::steady_clock::now().time_since_epoch())
                                   .count());
}

}  // namespace

TreeServer::TreeServer(Identity identity, const Ed25519PublicKey& operator_public, uint32_t domain,
                       std::shared_ptr<const MissionTree> tree)
    : identity_(identity),
      sealer_(identity, domain, NewSession()),
      keyring_(operator_public, domain, identity),
      tree_(std::move(tree)),
      server_(OperatorBudget()) {}

Result<std::unique_ptr<TreeServer>> TreeServer::Create(const dds::Participant& participant,
                                                       const Ed25519PrivateKey& operator_key,
                                                       std::shared_ptr<const MissionTree> tree,
                                                       uint64_t valid_for_ms) {
  auto operator_public = Ed25519PublicKeyOf(operator_key);
  if (!operator_public.ok()) return operator_public.failure();
  const uint64_t now = UnixNowMs();
  // A serial of its own: the high bit keeps it clear of the serials
  // `swarmctl enroll` is given, the session's bits make two pushes differ.
  EnrollRequest request{Role::kOperator, 0, (uint64_t{1} << 63) | (NewSession() >> 1), now - 60000,
                        now + valid_for_ms};
  auto identity = MintIdentity(request, operator_key);
  if (!identity.ok()) return identity.failure();
  std::unique_ptr<TreeServer> s(new TreeServer(*identity, *operator_public, participant.domain_id(), std::move(tree)));
  using dds::Emplace;
  using dds::ContractReader;
  for (Status st : {Emplace(s->trust_, dds::TrustLink::Open(participant, s->keyring_, {s->identity_.credential}, now),
                            "trust link"),
                    Emplace(s->request_topic_, dds::Topic<swarmproof_wire_ChunkRequest>::Create(participant), "chunk request topic"),
                    Emplace(s->reply_topic_, dds::Topic<swarmproof_wire_ChunkReply>::Create(participant), "chunk reply topic")}) {
    if (!st.ok()) return st.failure();
  }
  if (Status st = Emplace(s->request_reader_, ContractReader(*s->request_topic_), "chunk request reader"); !st.ok()) {
    return st.failure();
  }
  s->reply_writers_.emplace(*s->reply_topic_, 256);
  return s;
}

void TreeServer::Serve() {
  const uint64_t now_unix = UnixNowMs();
  const dds::TrustUpdates trust = trust_->Take(keyring_, now_unix);
  // A writer to each robot as soon as its credential is in: the robot
  // discovers it before asking, so the first answer is not held up by
  // discovery (100 writers made when 100 robots asked at once took up to
  // 15 s to be discovered).
  for (const Credential& c : trust.admitted) {
    if (c.role != Role::kRobot) continue;
    robots_known_.insert(c.serial);
    (void)reply_writers_->For(c.serial);
  }
  const dds::Receiver me{0, identity_.credential.serial, now_unix};
  auto batch = dds::TakeOpened(*request_reader_, 256, keyring_, me);
  if (!batch.ok()) return;
  dds::AnswerChunkRequests(std::move(batch->messages), tree_->tree(), server_, *reply_writers_, sealer_, keyring_,
                           SteadyMs());
}

}  // namespace swarmproof
