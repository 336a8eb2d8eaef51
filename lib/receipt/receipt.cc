#include "receipt/receipt.h"

#include <algorithm>
#include <optional>
#include <set>

#include <nlohmann/json.hpp>

#include "mission/strict_json.h"

namespace swarmproof {
namespace {

using nlohmann::json;

constexpr char kFormat[] = "swarmproof-receipt-v1";

// A string from a file as a JSON string: quoted, escaped, on one line.
std::string Quoted(const std::string& s) { return json(s).dump(-1, ' ', false, json::error_handler_t::replace); }

std::string Hex(std::span<const uint8_t> b) { return Digest(b.first(std::min(b.size(), kMaxDigestSize))).hex(); }

std::string BytesHex(std::span<const uint8_t> b) {
  std::string out;
  for (size_t at = 0; at < b.size(); at += kMaxDigestSize) out += Hex(b.subspan(at));
  return out;
}

std::optional<std::vector<uint8_t>> BytesFromHex(const std::string& hex) {
  if (hex.size() % 2 != 0) return std::nullopt;
  std::vector<uint8_t> out;
  for (size_t at = 0; at < hex.size(); at += 2 * kMaxDigestSize) {
    auto d = Digest::FromHex(std::string_view(hex).substr(at, 2 * kMaxDigestSize));
    if (!d) return std::nullopt;
    out.insert(out.end(), d->data(), d->data() + d->size());
  }
  return out;
}

// Reads the fields of one JSON object, remembering the first problem; every
// read after it returns a default, so a parser reads everything and checks
// once.
class Fields {
 public:
  Fields(const json& j, std::string where, std::string* error) : j_(j), where_(std::move(where)), error_(error) {
    if (!j_.is_object()) Fail("must be an object");
  }
  bool ok() const { return error_->empty(); }
  void Fail(const std::string& what) {
    if (error_->empty()) *error_ = where_ + ": " + what;
  }
  const json* Get(const char* key, bool required = true) {
    seen_.insert(key);
    if (!ok() || !j_.contains(key)) {
      if (required) Fail(std::string("lacks \"") + key + "\"");
      return nullptr;
    }
    return &j_[key];
  }
  uint64_t Uint(const char* key) {
    const json* v = Get(key);
    if (v == nullptr) return 0;
    if (!v->is_number_unsigned()) Fail(std::string("\"") + key + "\" must be a non-negative integer");
    return ok() ? v->get<uint64_t>() : 0;
  }
  std::string String(const char* key) {
    const json* v = Get(key);
    if (v == nullptr) return "";
    if (!v->is_string()) Fail(std::string("\"") + key + "\" must be a string");
    return ok() ? v->get<std::string>() : "";
  }
  Digest Hash(const char* key, size_t size, bool required = true) {
    const json* v = Get(key, required);
    if (v == nullptr) return Digest();
    return HashOf(*v, std::string("\"") + key + "\"", size);
  }
  Digest HashOf(const json& v, const std::string& what, size_t size) {
    std::optional<Digest> d;
    if (v.is_string()) d = Digest::FromHex(v.get<std::string>());
    if (!d || d->size() != size) Fail(what + " is not a " + std::to_string(size) + "-byte hash in hex");
    return ok() ? *d : Digest();
  }
  std::vector<uint8_t> Bytes(const char* key) {
    std::optional<std::vector<uint8_t>> b;
    if (const json* v = Get(key); v != nullptr && v->is_string()) b = BytesFromHex(v->get<std::string>());
    if (!b) Fail(std::string("\"") + key + "\" must be hex bytes");
    return ok() && b ? *b : std::vector<uint8_t>();
  }
  // A misspelt field must not be silently ignored.
  void NoOthers() {
    if (!ok()) return;
    for (const auto& [key, value] : j_.items()) {
      if (!seen_.contains(key)) Fail("unknown field " + Quoted(key));
    }
  }

 private:
  const json& j_;
  std::string where_;
  std::string* error_;
  std::set<std::string> seen_;
};

std::string List(const std::vector<uint64_t>& v) {
  std::string out;
  for (size_t i = 0; i < v.size(); ++i) {
    if (i == 8) return out + ", ... (" + std::to_string(v.size()) + " in all)";
    out += (i ? ", " : "") + std::to_string(v[i]);
  }
  return out;
}

// Check 4 for one record, with the credential found and believed.
Status CheckRecordAgainst(const PerformanceRecord& r, const Digest& root, uint64_t size, TreeHasher& hasher,
                          const InclusionProof& proof, const Credential& performer) {
  if (!(r.root == root) || r.size != size) {
    return Error::Mismatch("is a record for root " + r.root.hex().substr(0, 16) + " (" + std::to_string(r.size) +
                           " operations), not this tree's " + root.hex().substr(0, 16) + " (" + std::to_string(size) +
                           ")");
  }
  if (auto s = CheckPerformanceRecord(r, performer); !s.ok()) return s;
  if (proof.index != r.index || proof.size != r.size) {
    return Error::Mismatch("its inclusion proof is for operation " + std::to_string(proof.index) + " of " +
                           std::to_string(proof.size));
  }
  if (r.evidence.h_s.size() != hasher.hasher().digest_size() || r.evidence.h_a.size() != r.evidence.h_s.size()) {
    return Error::Mismatch("its hashes are not of the mission's size");
  }
  const Digest leaf = OperationLeafHash(hasher, r.evidence);
  if (auto s = VerifyInclusion(hasher, leaf, proof, root); !s.ok()) {
    return Error::Mismatch("its leaf H(h_s, h_a) does not lead to the root: " + s.error());
  }
  return OkStatus();
}

}  // namespace

Status CheckRecordForTree(const PerformanceRecord& r, const MissionTree& tree, const Credential& performer) {
  if (r.index >= tree.size()) {
    return Error::Mismatch("operation " + std::to_string(r.index) + " is not in a tree of " +
                           std::to_string(tree.size()));
  }
  TreeHasher hasher(tree.scheme(), tree.algorithm());
  return CheckRecordAgainst(r, tree.root(), tree.size(), hasher, tree.Prove(r.index, r.evidence).inclusion, performer);
}

namespace {

// The receipt of either form: `signed_by` has its announcement fields set.
AssembledReceipt Assemble(const MissionTree& tree, Receipt signed_by, std::span<const PerformanceRecord> records,
                          std::span<const Credential> credentials, const Ed25519PublicKey& operator_key) {
  AssembledReceipt out;
  out.receipt = std::move(signed_by);
  Receipt& rc = out.receipt;
  rc.scheme = tree.scheme();
  rc.hash = tree.algorithm();
  rc.root = tree.root();
  rc.size = tree.size();
  rc.operator_key = operator_key;
  std::map<uint64_t, const Credential*> believed;
  for (const Credential& c : credentials) {
    if (Ed25519Verify(operator_key, CredentialSignedBytes(c), c.signature)) believed[c.serial] = &c;
  }
  std::vector<std::optional<PerformanceRecord>> chosen(tree.size());
  std::set<uint64_t> used;
  for (const PerformanceRecord& r : records) {
    if (r.index < chosen.size() && chosen[r.index] && *chosen[r.index] == r) continue;  // the same, heard twice
    auto c = believed.find(r.serial);
    Status s = c == believed.end() ? Status(Error::Mismatch("no credential the operator signed has serial " +
                                                            std::to_string(r.serial)))
                                   : CheckRecordForTree(r, tree, *c->second);
    if (!s.ok()) {
      ++out.refused;
      out.last_refusal = "record of operation " + std::to_string(r.index) + " by robot " + std::to_string(r.robot) +
                         ": " + s.error();
      continue;
    }
    // The earliest performance of an operation, when two robots both did it.
    if (!chosen[r.index] || r.at_ms < chosen[r.index]->at_ms) chosen[r.index] = r;
  }
  for (uint64_t k = 0; k < chosen.size(); ++k) {
    if (!chosen[k]) {
      out.missing.push_back(k);
      continue;
    }
    rc.entries.push_back({*chosen[k], tree.Prove(k, chosen[k]->evidence).inclusion});
    if (used.insert(chosen[k]->serial).second) rc.credentials.push_back(*believed[chosen[k]->serial]);
  }
  return out;
}

// The announcement's part of a receipt.
Receipt AnnouncedBy(AnnouncementForm form, uint64_t version, const std::optional<MissionUpdate>& update,
                    const std::vector<uint8_t>& signature) {
  Receipt rc;
  rc.announcement_form = form;
  rc.announcement_version = version;
  rc.announcement_update = update;
  rc.announcement_signature = signature;
  return rc;
}

}  // namespace

AssembledReceipt AssembleReceipt(const MissionTree& tree, const MissionAnnouncement& a,
                                 std::span<const PerformanceRecord> records, std::span<const Credential> credentials,
                                 const Ed25519PublicKey& operator_key) {
  return Assemble(tree, AnnouncedBy(AnnouncementForm::kTreeFile, a.version, a.update, a.signature), records,
                  credentials, operator_key);
}

AssembledReceipt AssembleReceipt(const MissionTree& tree, const HeadAnnouncement& a,
                                 std::span<const PerformanceRecord> records, std::span<const Credential> credentials,
                                 const Ed25519PublicKey& operator_key) {
  return Assemble(tree, AnnouncedBy(AnnouncementForm::kHead, a.version, a.update, a.signature), records, credentials,
                  operator_key);
}

ReceiptReport VerifyReceipt(const Receipt& receipt, const MissionTree& tree, std::span<const uint8_t> tree_file,
                            const Ed25519PublicKey& operator_key, const Mission* mission) {
  ReceiptReport report;
  report.operations = tree.size();
  auto problem = [&](std::string p) { report.problems.push_back(std::move(p)); };
  // 1. The customer's tree.
  if (!(receipt.root == tree.root()) || receipt.size != tree.size() || receipt.scheme != tree.scheme() ||
      receipt.hash != tree.algorithm()) {
    problem("the receipt is for root " + receipt.root.hex() + " (" + std::to_string(receipt.size) + " operations, " +
            std::string(TreeSchemeName(receipt.scheme)) + ", " + std::string(HashAlgorithmName(receipt.hash)) +
            "), not the tree's " + tree.root().hex() + " (" + std::to_string(tree.size()) + ", " +
            std::string(TreeSchemeName(tree.scheme())) + ", " + std::string(HashAlgorithmName(tree.algorithm())) + ")");
  }
  // 2. The operator announced this very tree: its file, or its head.
  const uint64_t v = receipt.announcement_version;
  const std::optional<MissionUpdate>& update = receipt.announcement_update;
  const std::vector<uint8_t>& sig = receipt.announcement_signature;
  const bool announced = receipt.announcement_form == AnnouncementForm::kHead
                             ? HeadSignatureHolds(HeadAnnouncement{v, HeadOf(tree), update, sig}, operator_key)
                             : TreeFileSignatureHolds(v, tree.root(), tree_file, update, sig, operator_key);
  if (!announced) {
    problem("the announcement (version " + std::to_string(v) + ", by " +
            (receipt.announcement_form == AnnouncementForm::kHead ? "head" : "tree file") +
            (update ? ", with an update" : "") + ") is not signed by the operator's key for this tree");
  }
  // 3. The credentials.
  std::map<uint64_t, const Credential*> believed;
  for (const Credential& c : receipt.credentials) {
    if (!Ed25519Verify(operator_key, CredentialSignedBytes(c), c.signature)) {
      problem("credential of " + c.Describe() + " is not issued by the operator's key");
    } else {
      believed[c.serial] = &c;
    }
  }
  // 4 and 5. Every record, every operation once.
  TreeHasher hasher(tree.scheme(), tree.algorithm());
  std::vector<uint32_t> count(tree.size(), 0);
  std::optional<Hasher> field_hasher;
  std::optional<MissionTree> encoded;
  if (mission != nullptr) {
    report.mission_checked = true;
    if (mission->operations.empty()) {
      problem("the mission file has no operations");
      mission = nullptr;
    } else {
      encoded.emplace(MissionTree::Encode(*mission));
      if (!(encoded->root() == tree.root())) {
        problem("the mission file does not encode to this tree (its root is " + encoded->root().hex() + ")");
        mission = nullptr;
      } else {
        field_hasher.emplace(mission->hash);
      }
    }
  }
  bool first = true;
  for (const ReceiptEntry& e : receipt.entries) {
    const PerformanceRecord& r = e.record;
    const std::string what = "operation " + std::to_string(r.index) + " (robot " + std::to_string(r.robot) + ")";
    if (r.index >= tree.size()) {
      problem(what + ": not an operation of a tree of " + std::to_string(tree.size()));
      continue;
    }
    ++count[r.index];
    auto c = believed.find(r.serial);
    if (c == believed.end()) {
      problem(what + ": signed under serial " + std::to_string(r.serial) +
              ", which no credential issued by the operator's key in the receipt has (an unenrolled key)");
      continue;
    }
    const Status checked = CheckRecordAgainst(r, tree.root(), tree.size(), hasher, e.proof, *c->second);
    if (!checked.ok()) problem(what + ": " + checked.error());
    // Against the plaintext even when the leaf already failed: a forged h_s
    // is then named as such.
    bool bad = !checked.ok();
    if (mission != nullptr) {
      const OperationHashes want = HashOperation(*field_hasher, mission->operations[r.index]);
      if (!(want.h_s == r.evidence.h_s)) {
        problem(what + ": h_s is not the hash of its sensor input " + Quoted(mission->operations[r.index].sensor));
        bad = true;
      }
      if (!(want.h_a == r.evidence.h_a)) {
        problem(what + ": h_a is not the hash of its action " + Quoted(mission->operations[r.index].action));
        bad = true;
      }
      if (want.h_l != r.evidence.h_l) {
        problem(what + ": h_l is not the hash of its location");
        bad = true;
      }
    }
    if (bad) continue;
    if (count[r.index] == 1) ++report.proven;
    ++report.by_robot[r.robot];
    report.first_ms = first ? r.at_ms : std::min(report.first_ms, r.at_ms);
    report.last_ms = first ? r.at_ms : std::max(report.last_ms, r.at_ms);
    first = false;
  }
  for (uint64_t k = 0; k < count.size(); ++k) {
    if (count[k] == 0) report.missing.push_back(k);
    if (count[k] > 1) report.doubled.push_back(k);
  }
  if (!report.missing.empty()) {
    problem(std::to_string(report.missing.size()) + " operation(s) missing (the mission is not shown complete): " +
            List(report.missing));
  }
  if (!report.doubled.empty()) {
    problem("operation(s) with more than one record: " + List(report.doubled));
    report.proven -= std::min<uint64_t>(report.proven, report.doubled.size());
  }
  return report;
}

std::string ReceiptToJson(const Receipt& rc, int indent) {
  json j;
  j["format"] = kFormat;
  j["scheme"] = TreeSchemeName(rc.scheme);
  j["hash"] = HashAlgorithmName(rc.hash);
  j["root"] = rc.root.hex();
  j["size"] = rc.size;
  j["operator_key"] = BytesHex(rc.operator_key);
  j["announcement"] = {{"form", rc.announcement_form == AnnouncementForm::kHead ? "head" : "tree"},
                       {"version", rc.announcement_version},
                       {"signature", BytesHex(rc.announcement_signature)}};
  if (rc.announcement_update) j["announcement"]["update"] = BytesHex(EncodeUpdate(*rc.announcement_update));
  j["credentials"] = json::array();
  for (const Credential& c : rc.credentials) j["credentials"].push_back(BytesHex(EncodeCredential(c)));
  j["operations"] = json::array();
  for (const ReceiptEntry& e : rc.entries) {
    const PerformanceRecord& r = e.record;
    json o = {{"index", r.index},   {"root", r.root.hex()},          {"size", r.size},
              {"robot", r.robot},   {"serial", r.serial},            {"at_ms", r.at_ms},
              {"h_s", r.evidence.h_s.hex()}, {"h_a", r.evidence.h_a.hex()}, {"signature", BytesHex(r.signature)}};
    if (r.evidence.h_l) o["h_l"] = r.evidence.h_l->hex();
    o["path"] = json::array();
    for (const Digest& d : e.proof.path) o["path"].push_back(d.hex());
    j["operations"].push_back(std::move(o));
  }
  return j.dump(indent);
}

Result<Receipt> ParseReceipt(std::string_view text) {
  auto parsed = ParseStrictJson(text);
  if (!parsed.ok()) return Error::InvalidArgument("receipt: " + parsed.error());
  const json& j = *parsed;
  std::string error;
  Fields top(j, "receipt", &error);
  Receipt rc;
  if (top.ok() && top.String("format") != kFormat) top.Fail(std::string("\"format\" is not \"") + kFormat + "\"");
  const std::string scheme = top.String("scheme"), hash = top.String("hash");
  if (top.ok()) {
    auto s = ParseTreeScheme(scheme);
    auto h = ParseHashAlgorithm(hash);
    if (!s || !h) top.Fail("unknown scheme " + Quoted(scheme) + " or hash " + Quoted(hash));
    if (s) rc.scheme = *s;
    if (h) rc.hash = *h;
  }
  const size_t n = top.ok() ? Hasher(rc.hash).digest_size() : 32;
  rc.root = top.Hash("root", n);
  rc.size = top.Uint("size");
  if (const std::vector<uint8_t> key = top.Bytes("operator_key"); top.ok()) {
    if (key.size() != rc.operator_key.size()) top.Fail("\"operator_key\" is not a 32-byte key");
    else std::copy(key.begin(), key.end(), rc.operator_key.begin());
  }
  if (const json* a = top.Get("announcement")) {
    Fields f(*a, "receipt: announcement", &error);
    if (const json* form = f.Get("form", false)) {
      if (*form == "head") rc.announcement_form = AnnouncementForm::kHead;
      else if (*form != "tree") f.Fail("\"form\" must be \"tree\" or \"head\"");
    }
    rc.announcement_version = f.Uint("version");
    rc.announcement_signature = f.Bytes("signature");
    if (f.Get("update", false) != nullptr) {
      const std::vector<uint8_t> u = f.Bytes("update");
      if (f.ok()) {
        auto decoded = DecodeUpdate(u);
        if (!decoded.ok()) f.Fail("\"update\": " + decoded.error());
        else rc.announcement_update = std::move(decoded).value();
      }
    }
    f.NoOthers();
  }
  if (const json* cs = top.Get("credentials"); cs != nullptr) {
    if (!cs->is_array()) top.Fail("\"credentials\" must be an array");
    for (size_t i = 0; top.ok() && i < cs->size(); ++i) {
      std::optional<std::vector<uint8_t>> b;
      if ((*cs)[i].is_string()) b = BytesFromHex((*cs)[i].get<std::string>());
      auto c = b ? DecodeCredential(*b) : Result<Credential>(Error::InvalidArgument("not hex"));
      if (!c.ok()) top.Fail("credential " + std::to_string(i) + ": " + c.error());
      else rc.credentials.push_back(std::move(c).value());
    }
  }
  if (const json* ops = top.Get("operations"); ops != nullptr) {
    if (!ops->is_array()) top.Fail("\"operations\" must be an array");
    for (size_t i = 0; top.ok() && i < ops->size(); ++i) {
      Fields f((*ops)[i], "receipt: operation entry " + std::to_string(i), &error);
      ReceiptEntry e;
      PerformanceRecord& r = e.record;
      r.index = f.Uint("index");
      r.root = f.Hash("root", n);
      r.size = f.Uint("size");
      const uint64_t robot = f.Uint("robot");
      if (robot > UINT32_MAX) f.Fail("\"robot\" is out of range");
      r.robot = static_cast<uint32_t>(robot);
      r.serial = f.Uint("serial");
      r.at_ms = f.Uint("at_ms");
      r.evidence.h_s = f.Hash("h_s", n);
      r.evidence.h_a = f.Hash("h_a", n);
      if (const json* l = f.Get("h_l", false)) r.evidence.h_l = f.HashOf(*l, "\"h_l\"", n);
      r.signature = f.Bytes("signature");
      if (f.ok() && r.signature.size() != kEd25519SignatureSize) f.Fail("\"signature\" is not 64 bytes");
      if (const json* p = f.Get("path")) {
        if (!p->is_array() || p->size() > 64) f.Fail("\"path\" must be an array of at most 64 hashes");
        for (size_t k = 0; f.ok() && k < p->size(); ++k) {
          e.proof.path.push_back(f.HashOf((*p)[k], "path element " + std::to_string(k), n));
        }
      }
      f.NoOthers();
      // The proof is of the record's operation in the record's tree; a record
      // with another index or size gets a proof that fails, with the reason.
      e.proof.index = r.index;
      e.proof.size = r.size;
      rc.entries.push_back(std::move(e));
    }
  }
  top.NoOthers();
  if (!error.empty()) return Error::InvalidArgument(error);
  return rc;
}

}  // namespace swarmproof
