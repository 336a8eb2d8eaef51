// libFuzzer target: the proof JSON `swarmctl mission verify --proof` reads
// (lib/mission/proof_json.h), parsed, printed back, and verified against the
// root it states and against the fixture trees (as `--tree` does).
// Invariants: nothing crashes or throws; every refusal is one line; a parsed
// document has hashes of its algorithm's size and a bounded path; printing
// it and parsing the print gives the same document and the same print; a
// proof that verifies against a fixture tree (size bound) is the genuine
// proof of that tree's operation. The same text is also read as a job
// receipt (lib/receipt/receipt.h): a parsed receipt prints and parses back
// to the same print, and verifying it against a fixture tree never crashes
// and never calls a receipt valid that holds no record of some operation.
#include <cstdint>
#include <string>
#include <string_view>

#include "fixtures.h"
#include "fuzz_check.h"
#include "mission/proof_json.h"
#include "mission/tree_file.h"
#include "receipt/receipt.h"

namespace swarmproof::fuzz {
namespace {

bool SameDocument(const ProofDocument& a, const ProofDocument& b) {
  return a.scheme == b.scheme && a.hash == b.hash && a.root == b.root && a.leaf == b.leaf &&
         a.proof.evidence == b.proof.evidence && a.proof.inclusion.index == b.proof.inclusion.index &&
         a.proof.inclusion.size == b.proof.inclusion.size && a.proof.inclusion.path == b.proof.inclusion.path;
}

void RunReceipt(std::string_view text) {
  Result<Receipt> receipt = ParseReceipt(text);
  if (!receipt.ok()) return CheckRefusal(receipt.error());
  const std::string printed = ReceiptToJson(*receipt);
  Result<Receipt> reparsed = ParseReceipt(printed);
  FUZZ_CHECK(reparsed.ok(), "a parsed receipt, printed, does not parse: " + reparsed.error());
  FUZZ_CHECK(ReceiptToJson(*reparsed) == printed, "printing a receipt is not stable");
  const Fixture& fixture = GetFixture(0);
  const ReceiptReport report =
      VerifyReceipt(*receipt, *fixture.tree, EncodeTreeFile(*fixture.tree), receipt->operator_key);
  FUZZ_CHECK(!report.valid() || (report.missing.empty() && report.proven == fixture.tree->size()),
             "a receipt called valid without a record of every operation");
}

void Run(std::string_view text) {
  RunReceipt(text);
  Result<ProofDocument> doc = ParseProofDocument(text);
  if (!doc.ok()) return CheckRefusal(doc.error());

  const size_t h = DigestSize(doc->hash);
  const OperationProof& proof = doc->proof;
  FUZZ_CHECK(doc->root.size() == h && proof.evidence.h_s.size() == h && proof.evidence.h_a.size() == h,
             "a parsed proof holds a hash of the wrong size");
  FUZZ_CHECK(!proof.evidence.h_l || proof.evidence.h_l->size() == h, "a parsed h_l of the wrong size");
  FUZZ_CHECK(doc->leaf.empty() || doc->leaf.size() == h, "a parsed leaf of the wrong size");
  FUZZ_CHECK(proof.inclusion.path.size() <= 64, "a parsed path longer than any tree needs");
  for (const Digest& d : proof.inclusion.path) FUZZ_CHECK(d.size() == h, "a parsed path element of the wrong size");

  const std::string printed = ProofDocumentToJson(*doc);
  Result<ProofDocument> reparsed = ParseProofDocument(printed);
  FUZZ_CHECK(reparsed.ok(), "a parsed proof, printed, does not parse: " + reparsed.error());
  FUZZ_CHECK(SameDocument(*doc, *reparsed), "printing and parsing changed the proof");
  FUZZ_CHECK(ProofDocumentToJson(*reparsed) == printed, "printing is not stable");

  TreeHasher th(doc->scheme, doc->hash);
  if (Status s = VerifyOperationProof(th, proof, doc->root); !s.ok()) CheckRefusal(s.error());
  for (size_t f = 0; f < kFixtureCount; ++f) {
    const Fixture& fixture = GetFixture(f);
    if (fixture.tree->scheme() != doc->scheme || fixture.tree->algorithm() != doc->hash) continue;
    const Status s = fixture.tree->Verify(th, proof);
    if (!s.ok()) {
      CheckRefusal(s.error());
      continue;
    }
    const uint64_t i = proof.inclusion.index;
    FUZZ_CHECK(i < fixture.tree->size() && proof.evidence == fixture.evidence[i],
               "a proof verified against fixture " + std::to_string(f) + " for evidence that is not operation " +
                   std::to_string(i));
  }
}

}  // namespace
}  // namespace swarmproof::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  swarmproof::fuzz::Run(std::string_view(reinterpret_cast<const char*>(data), size));
  return 0;
}
