#include "sync/messages.h"

namespace swarmproof {
namespace {

// Sizes of XCDR1 encodings: primitives aligned to their size, relative to the
// start of the payload, after a 4-byte encapsulation header.
class CdrSize {
 public:
  void Align(size_t a) { n_ = (n_ + a - 1) / a * a; }
  void U8() { n_ += 1; }
  void U32() { Align(4); n_ += 4; }
  void U64() { Align(8); n_ += 8; }
  void F64() { U64(); }
  void Octets(size_t len) { U32(); n_ += len; }
  void Hash(const Digest& d) { Octets(d.size()); }
  size_t total() const { return 4 + n_; }

 private:
  size_t n_ = 0;
};

}  // namespace

RobotId SenderOf(const PeerMessage& m) {
  return std::visit([](const auto& v) { return v.from; }, m);
}

const Position& PositionOf(const PeerMessage& m) {
  return std::visit([](const auto& v) -> const Position& { return v.position; }, m);
}

namespace {

void AddMessage(CdrSize& c, const PeerMessage& m) {
  if (const auto* b = std::get_if<Beacon>(&m)) {
    c.U32();
    c.Hash(b->root);
    c.U64();
    c.F64();
    c.F64();
  } else if (const auto* q = std::get_if<ProofQuery>(&m)) {
    c.U32();
    c.U32();
    c.Hash(q->root);
    c.U32();
    c.U64();
    c.U32();
    c.F64();
    c.F64();
    c.U8();  // want_paths
  } else if (const auto* r = std::get_if<ProofReply>(&m)) {
    c.U32();
    c.U32();
    c.Hash(r->root);
    c.U32();
    c.U64();
    c.U64();
    c.Hash(r->proof.evidence.h_s);
    c.Hash(r->proof.evidence.h_a);
    c.Octets(r->proof.evidence.h_l ? r->proof.evidence.h_l->size() : 0);
    c.U32();
    for (const Digest& d : r->proof.inclusion.path) c.Hash(d);
    c.F64();
    c.F64();
    c.U8();   // kind
    c.U32();  // retry_after_ms
  }
}

}  // namespace

size_t WireSize(const PeerMessage& m) {
  CdrSize c;
  AddMessage(c, m);
  return c.total();
}

size_t SealedWireSize(const PeerMessage& m, size_t tag_bytes) {
  CdrSize c;
  AddMessage(c, m);
  c.U64();  // signer
  c.U64();  // session
  c.U64();  // seq
  c.Octets(tag_bytes);
  return c.total();
}

size_t ProofBytes(const ProofReply& r) {
  if (r.kind != ReplyKind::kProof) return 0;
  const OperationHashes& e = r.proof.evidence;
  size_t bytes = e.h_s.size() + e.h_a.size() + (e.h_l ? e.h_l->size() : 0);
  for (const Digest& d : r.proof.inclusion.path) bytes += d.size();
  return bytes;
}

}  // namespace swarmproof
