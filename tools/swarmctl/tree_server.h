// TreeServer: the operator's side of tree distribution, for `swarmctl push`
// and `swarmctl run`: while the operator's tool listens, it serves the tree
// it announced by its signed head (MissionHead) in chunks to the robots
// that ask (docs/security.md, "Tree distribution").
//
// To seal its replies it needs a credential, and it holds the operator key,
// which is the swarm's certificate authority: it mints itself one at start
// (role operator, a fresh serial, valid for `valid_for_ms`, its keys in
// memory only), publishes it as every participant publishes its own, and
// reads the robots' credentials to box each reply to its asker. The seal
// only says who sent a chunk (robots check every chunk against the signed
// root anyway); a robot believes the credential because the operator key
// signed it, as every other.
//
// Thread-safety: none; one owner, on the thread that calls Serve.
#ifndef SWARMPROOF_TOOLS_SWARMCTL_TREE_SERVER_H_
#define SWARMPROOF_TOOLS_SWARMCTL_TREE_SERVER_H_

#include <cstdint>
#include <memory>
#include <optional>
#include <set>

#include "crypto/ed25519.h"
#include "mission/mission_tree.h"
#include "platform/dds/chunk_reply_writers.h"
#include "platform/dds/entities.h"
#include "platform/dds/sealed_codec.h"
#include "platform/dds/trust_link.h"
#include "sync/chunk_server.h"
#include "trust/seal.h"

namespace swarmproof {

class TreeServer {
 public:
  // REQUIRES: tree not null; participant outlives the server.
  static Result<std::unique_ptr<TreeServer>> Create(const dds::Participant& participant,
                                                    const Ed25519PrivateKey& operator_key,
                                                    std::shared_ptr<const MissionTree> tree, uint64_t valid_for_ms);

  // Takes the credentials and the chunk requests that arrived and answers
  // those for this tree, within the budgets. Cheap when nothing arrived.
  void Serve();

  const ChunkServer::Counters& counters() const { return server_.counters(); }
  const dds::ChunkReplyWriters::Counters& writer_counters() const { return reply_writers_->counters(); }
  uint64_t serial() const { return identity_.credential.serial; }
  // Robots whose credentials it holds: it can answer no other.
  size_t robots_known() const { return robots_known_.size(); }

 private:
  TreeServer(Identity identity, const Ed25519PublicKey& operator_public, uint32_t domain,
             std::shared_ptr<const MissionTree> tree);

  Identity identity_;
  Sealer sealer_;
  Keyring keyring_;
  std::shared_ptr<const MissionTree> tree_;
  ChunkServer server_;
  std::set<uint64_t> robots_known_;  // serials
  std::optional<dds::TrustLink> trust_;
  std::optional<dds::Topic<swarmproof_wire_ChunkRequest>> request_topic_;
  std::optional<dds::Topic<swarmproof_wire_ChunkReply>> reply_topic_;
  std::optional<dds::Reader<swarmproof_wire_ChunkRequest>> request_reader_;
  std::optional<dds::ChunkReplyWriters> reply_writers_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_TOOLS_SWARMCTL_TREE_SERVER_H_
