// Job receipts: what a customer, who encoded a mission and kept its
// plaintext, receives from the swarm to check, offline, that the job was
// done. The paper's marketplace stores "the complete set of proofs with
// their correspondent h_a, h_s values" on a blockchain and never checks
// them; here the customer checks them.
//
// A receipt holds, for the mission with root R:
//   - the operator's announcement of R: its form, version, update (if any)
//     and signature. The operator signs either the tree file
//     (MissionAnnouncement, form "tree") or the tree's head
//     (HeadAnnouncement, form "head": the tree was handed over in chunks);
//     the tree file or head it signed is the customer's own tree's, so it
//     is not carried, but an update is (the signature covers it),
//   - the credentials of the robots that signed records,
//   - for every operation k: a PerformanceRecord (receipt/
//     performance_record.h) and the inclusion proof of its leaf.
// VerifyReceipt accepts it only if all of these hold, and lists every one
// that does not:
//   1. it is for the customer's tree: root, size, scheme and hash;
//   2. the operator's key signed the announcement of that tree (its tree
//      file, or its head: scheme, hash, n and root), with its update;
//   3. every credential is the operator's (signature only: validity periods
//      are wall-clock times and records carry the bridge's clock, and a
//      receipt carries no revocation list: see docs/security.md);
//   4. every record is for this root and size, signed by the robot
//      credential it names (role robot, its id and serial), and its leaf
//      H(h_s, h_a [, h_l]) leads along its proof to the root;
//   5. every operation 0..n-1 has exactly one record;
//   6. given the plaintext mission: it encodes to this tree, and each h_s,
//      h_a (and h_l) is the hash of operation k's sensor input and action.
//
// JSON form (lowercase hex for every hash, key and signature):
//   {"format": "swarmproof-receipt-v1", "scheme", "hash", "root", "size",
//    "operator_key", "announcement": {"form": "tree" | "head", "version",
//                                     ["update": hex of EncodeUpdate],
//                                     "signature"},
//    "credentials": [hex of the credential's binary form, ...],
//    "operations": [{"index", "root", "size", "robot", "serial", "at_ms",
//                    "h_s", "h_a", ["h_l"], "signature", "path": [...]}, ...]}
// Each record's root and size are kept with it, since its signature covers
// them: a record for another mission is then refused as such. A receipt
// without "form" (written before heads existed) is of form "tree".
//
// Thread-safety: value types and pure functions.
#ifndef SWARMPROOF_RECEIPT_RECEIPT_H_
#define SWARMPROOF_RECEIPT_RECEIPT_H_

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "crypto/ed25519.h"
#include "merkle/inclusion_proof.h"
#include "mission/announcement.h"
#include "mission/mission.h"
#include "mission/mission_tree.h"
#include "mission/mission_update.h"
#include "receipt/performance_record.h"
#include "trust/credential.h"
#include "util/result.h"

namespace swarmproof {

struct ReceiptEntry {
  PerformanceRecord record;
  InclusionProof proof;
};

// What the operator's signature in a receipt is over (announcement.h).
enum class AnnouncementForm : uint8_t {
  kTreeFile,  // MissionAnnouncement: the tree file's SHA-256 (v2, or v1 with no update)
  kHead,      // HeadAnnouncement: scheme, hash, n and root (v3)
};

struct Receipt {
  TreeScheme scheme = TreeScheme::kRfc9162;
  HashAlgorithm hash = HashAlgorithm::kSha256;
  Digest root;
  uint64_t size = 0;
  // The operator's public key as the collector trusted it: what a customer
  // who brings no key of their own is told the receipt was checked against.
  Ed25519PublicKey operator_key{};
  AnnouncementForm announcement_form = AnnouncementForm::kTreeFile;
  uint64_t announcement_version = 0;
  std::optional<MissionUpdate> announcement_update;
  std::vector<uint8_t> announcement_signature;
  std::vector<Credential> credentials;
  std::vector<ReceiptEntry> entries;  // in operation order when assembled
};

// What a collector gathered from the swarm, made into a receipt: for each
// operation the first record that passes checks 4 (with `credentials`
// checked by `operator_key`), the credentials of the records chosen, and the
// operations that have none. Records that fail are skipped, counted in
// `refused` (an honest swarm has none).
struct AssembledReceipt {
  Receipt receipt;
  std::vector<uint64_t> missing;
  size_t refused = 0;
  std::string last_refusal;
};
// REQUIRES: announcement.root == tree.root()
AssembledReceipt AssembleReceipt(const MissionTree& tree, const MissionAnnouncement& announcement,
                                 std::span<const PerformanceRecord> records,
                                 std::span<const Credential> credentials, const Ed25519PublicKey& operator_key);
// The same for a tree announced by its head.
// REQUIRES: announcement.head == HeadOf(tree)
AssembledReceipt AssembleReceipt(const MissionTree& tree, const HeadAnnouncement& announcement,
                                 std::span<const PerformanceRecord> records,
                                 std::span<const Credential> credentials, const Ed25519PublicKey& operator_key);

// Whether a record is one to collect: check 4 against `tree` and the
// credential (already believed) it names.
Status CheckRecordForTree(const PerformanceRecord& r, const MissionTree& tree, const Credential& performer);

struct ReceiptReport {
  std::vector<std::string> problems;  // empty: every check holds
  uint64_t operations = 0;            // n, the tree's
  uint64_t proven = 0;                // operations with one record that passes checks 2-4
  std::vector<uint64_t> missing;      // no record
  std::vector<uint64_t> doubled;      // more than one record
  bool mission_checked = false;       // check 6 was made
  std::map<uint32_t, uint64_t> by_robot;  // operations each robot signed
  uint64_t first_ms = 0, last_ms = 0;     // the records' times
  bool valid() const { return problems.empty(); }
};

// Checks 1-5, and 6 when `mission` is given. `tree_file` is the customer's
// tree file (what the operator's announcement signed) and `tree` its
// decoding.
ReceiptReport VerifyReceipt(const Receipt& receipt, const MissionTree& tree, std::span<const uint8_t> tree_file,
                            const Ed25519PublicKey& operator_key, const Mission* mission = nullptr);

std::string ReceiptToJson(const Receipt& receipt, int indent = 2);
// Parses the shape (fields, types, hex, sizes); checks nothing else.
Result<Receipt> ParseReceipt(std::string_view json_text);

}  // namespace swarmproof

#endif  // SWARMPROOF_RECEIPT_RECEIPT_H_
