// Performance records: a robot's signed statement "I performed operation k of
// the mission with root R, with evidence (h_s, h_a [, h_l]), at time t". The
// pieces of a job receipt (receipt/receipt.h), which a customer checks
// offline against the tree they encoded.
//
// Signed bytes (Ed25519, by the performer's credential signing key):
//   "swarmproof-performance-record-v1" 0x00 | body
// and the binary form (files, the wire) is
//   "SPR1" | body | signature (64)
// (a frame of crypto/framed_file.h with neither version nor checksum)
// with body, integers little-endian, digests length-prefixed (1 byte):
//   root | size u64 | index u64 | robot u32 | serial u64 | at_ms u64 |
//   h_s | h_a | has_l u8 [| h_l]
// The context string keeps a record's signature from passing for a seal, a
// credential or an announcement (each starts with its own), and the size
// binds which tree the index is of, as inclusion proofs do.
//
// at_ms is the performer's clock when it performed: the bridge's (simulated
// or tracker) time once the robot follows the bridge, its own uptime before
// (a robot fed by `swarmctl inject` alone never follows one). It orders the
// work and dates it on the world's clock; it is not a wall-clock timestamp.
//
// Where records live (daemon/swarmd): the performer signs a record when it
// performs, keeps it in its state directory (records.bin, beside state.bin,
// so older state directories without one still load) and publishes it with
// its own credential beside it (SignedRecord); every robot keeps and
// republishes every record it checked (signature against an operator-issued
// robot credential, for the mission it holds), credential included. So a
// record, and what checks it, outlive the performer while any robot that
// heard it lives, and outlive every process in their state directories.
// Why not inside every proof instead: a proof reply would grow by a record
// (about 250 bytes, and a signature check for each verifier) on every
// exchange, for a statement only the customer needs once; relaying costs one
// sample per robot per operation, once. What is lost otherwise: a
// record heard by nobody before its performer's state directory is lost is
// gone for good, since only the performer's key can make it; the receipt
// then names that operation missing (the work may have been done, but no
// one can show it).
//
// Thread-safety: value types and pure functions.
#ifndef SWARMPROOF_RECEIPT_PERFORMANCE_RECORD_H_
#define SWARMPROOF_RECEIPT_PERFORMANCE_RECORD_H_

#include <cstdint>
#include <span>
#include <vector>

#include "crypto/digest.h"
#include "crypto/ed25519.h"
#include "mission/operation.h"
#include "trust/credential.h"
#include "util/result.h"

namespace swarmproof {

struct PerformanceRecord {
  Digest root;
  uint64_t size = 0;   // the tree's number of operations
  uint64_t index = 0;  // operation k, from 0
  uint32_t robot = 0;  // the performer's id
  uint64_t serial = 0; // the performer's credential serial
  uint64_t at_ms = 0;  // see the file comment
  OperationHashes evidence;
  std::vector<uint8_t> signature;  // kEd25519SignatureSize bytes once signed

  friend bool operator==(const PerformanceRecord&, const PerformanceRecord&) = default;
};

std::vector<uint8_t> PerformanceRecordSignedBytes(const PerformanceRecord& r);

// `r` with its signature by `key` (the performer's credential signing key).
Result<PerformanceRecord> SignPerformanceRecord(PerformanceRecord r, const Ed25519PrivateKey& key);

// Whether `r` is `performer`'s: a robot credential naming r.robot and
// r.serial, whose signing key made r.signature. kMismatch with the reason.
// Does not check `performer` itself (CheckCredential does).
Status CheckPerformanceRecord(const PerformanceRecord& r, const Credential& performer);

// The largest binary record: SHA-512 digests and a location.
inline constexpr size_t kMaxPerformanceRecordSize = 4 + 5 * (1 + 64) + 8 * 4 + 4 + 1 + 64;

std::vector<uint8_t> EncodePerformanceRecord(const PerformanceRecord& r);
// kCorruption for a wrong magic, size or digest length; does not check the
// signature.
Result<PerformanceRecord> DecodePerformanceRecord(std::span<const uint8_t> bytes);

// A record with the credential of its signer, as robots keep and relay it:
// the signer's own Credential sample dies with it, the record must not.
struct SignedRecord {
  PerformanceRecord record;
  Credential signer;

  friend bool operator==(const SignedRecord& a, const SignedRecord& b) {
    return a.record == b.record && EncodeCredential(a.signer) == EncodeCredential(b.signer);
  }
};

// A robot's records.bin: "SWPRECS1" | count u32 | count x (length u32 |
// record | credential) | SHA-256 of all bytes before it, length counting
// both (framed as crypto/framed_file.h says). Decoding refuses the whole file on any error (checksum,
// truncation, a bad record or credential), with the reason; it checks no
// signature (the daemon checks them again).
std::vector<uint8_t> EncodeRecordFile(std::span<const SignedRecord> records);
Result<std::vector<SignedRecord>> DecodeRecordFile(std::span<const uint8_t> bytes);

}  // namespace swarmproof

#endif  // SWARMPROOF_RECEIPT_PERFORMANCE_RECORD_H_
