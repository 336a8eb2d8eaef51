// The JSON form of an operation proof, as `swarmctl mission prove --json`
// prints it and `swarmctl mission verify` reads it:
//   {"scheme", "hash", "root", "size", "index" (0-based), "h_s", "h_a",
//    "h_l" (only when the operation has a location), "leaf", "path"}
// with every hash in lowercase hex and "path" the siblings from leaf to root.
#ifndef SWARMPROOF_MISSION_PROOF_JSON_H_
#define SWARMPROOF_MISSION_PROOF_JSON_H_

#include <string>
#include <string_view>

#include "mission/mission_tree.h"
#include "util/result.h"

namespace swarmproof {

struct ProofDocument {
  TreeScheme scheme = TreeScheme::kRfc9162;
  HashAlgorithm hash = HashAlgorithm::kSha256;
  Digest root;  // the root the prover claims; a verifier should bring its own
  Digest leaf;  // the leaf hash the prover claims; recomputed by verifiers
  OperationProof proof;
};

// Builds the document for operation `index` of `tree`.
// REQUIRES: index < tree.size()
ProofDocument MakeProofDocument(const MissionTree& tree, uint64_t index, const OperationHashes& evidence);

std::string ProofDocumentToJson(const ProofDocument& doc, int indent = 2);
// Parses and checks the shape of a document (hex, sizes, types); does not
// verify the proof.
Result<ProofDocument> ParseProofDocument(std::string_view json_text);

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_PROOF_JSON_H_
