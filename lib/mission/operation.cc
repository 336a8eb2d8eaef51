#include "mission/operation.h"

#include <cstring>

namespace swarmproof {
namespace {

// Leaf data is at most three hex-encoded 64-byte digests.
struct LeafDataBuffer {
  uint8_t bytes[6 * kMaxDigestSize];
  size_t size = 0;
  void Raw(const Digest& d) {
    std::memcpy(bytes + size, d.data(), d.size());
    size += d.size();
  }
  void Hex(const Digest& d) {
    static constexpr char kDigits[] = "0123456789abcdef";
    for (size_t i = 0; i < d.size(); ++i) {
      bytes[size++] = static_cast<uint8_t>(kDigits[d.data()[i] >> 4]);
      bytes[size++] = static_cast<uint8_t>(kDigits[d.data()[i] & 0xf]);
    }
  }
};

void Fill(TreeScheme scheme, const OperationHashes& op, LeafDataBuffer* b) {
  if (scheme == TreeScheme::kRfc9162) {
    b->Raw(op.h_s);
    b->Raw(op.h_a);
    if (op.h_l) b->Raw(*op.h_l);
  } else {
    b->Hex(op.h_a);
    b->Hex(op.h_s);
    if (op.h_l) b->Hex(*op.h_l);
  }
}

}  // namespace

OperationHashes HashOperation(Hasher& hasher, const Operation& op) {
  OperationHashes h;
  h.h_s = hasher.Hash(op.sensor);
  h.h_a = hasher.Hash(op.action);
  if (op.location) h.h_l = hasher.Hash(*op.location);
  return h;
}

std::vector<uint8_t> OperationLeafData(TreeScheme scheme, const OperationHashes& op) {
  LeafDataBuffer b;
  Fill(scheme, op, &b);
  return std::vector<uint8_t>(b.bytes, b.bytes + b.size);
}

void OperationLeafHash(TreeHasher& hasher, const OperationHashes& op, uint8_t* out) {
  LeafDataBuffer b;
  Fill(hasher.scheme(), op, &b);
  hasher.LeafHash(std::span<const uint8_t>(b.bytes, b.size), out);
}

Digest OperationLeafHash(TreeHasher& hasher, const OperationHashes& op) {
  uint8_t out[kMaxDigestSize];
  OperationLeafHash(hasher, op, out);
  return Digest(std::span<const uint8_t>(out, hasher.digest_size()));
}

}  // namespace swarmproof
