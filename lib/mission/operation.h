// Operations: one atomic step of a mission, as the operator writes it (raw
// strings, which only the operator and the robot that performs the step ever
// see) and as every robot holds it (hashes only).
//
// An operation's leaf data is built from its field hashes, sensor first:
//   rfc9162  h_s || h_a [|| h_l]            (raw digests, 64 or 96 bytes for SHA-256)
//   paper    hex(h_a) || hex(h_s) [|| hex(h_l)]   (lowercase ASCII hex, action first)
// h_l, the optional location hash the paper suggests, extends both forms.
#ifndef SWARMPROOF_MISSION_OPERATION_H_
#define SWARMPROOF_MISSION_OPERATION_H_

#include <optional>
#include <string>
#include <vector>

#include "crypto/digest.h"
#include "crypto/hasher.h"
#include "merkle/tree_hasher.h"

namespace swarmproof {

struct Operation {
  std::string sensor;
  std::string action;
  std::optional<std::string> location;
};

struct OperationHashes {
  Digest h_s;
  Digest h_a;
  std::optional<Digest> h_l;

  friend bool operator==(const OperationHashes&, const OperationHashes&) = default;
};

// h_s = H(sensor), h_a = H(action), h_l = H(location) over the UTF-8 bytes.
OperationHashes HashOperation(Hasher& hasher, const Operation& op);

// The leaf data of an operation under `scheme` (see the file comment).
std::vector<uint8_t> OperationLeafData(TreeScheme scheme, const OperationHashes& op);

// The leaf hash H_i robots compare against operation i of their tree. Writes
// hasher.digest_size() bytes; does not allocate.
void OperationLeafHash(TreeHasher& hasher, const OperationHashes& op, uint8_t* out);
Digest OperationLeafHash(TreeHasher& hasher, const OperationHashes& op);

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_OPERATION_H_
