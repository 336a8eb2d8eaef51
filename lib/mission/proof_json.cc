#include "mission/proof_json.h"

#include <algorithm>
#include <nlohmann/json.hpp>

namespace swarmproof {
namespace {

using nlohmann::json;

Result<Digest> HexField(const json& j, const char* key, size_t size) {
  if (!j.contains(key)) return Error::InvalidArgument(std::string("proof lacks \"") + key + "\"");
  if (!j[key].is_string()) return Error::InvalidArgument(std::string("\"") + key + "\" must be a hex string");
  auto d = Digest::FromHex(j[key].get<std::string>());
  if (!d || d->size() != size) {
    return Error::InvalidArgument(std::string("\"") + key + "\" is not a " + std::to_string(size) + "-byte hash in hex");
  }
  return *d;
}

Result<uint64_t> UintField(const json& j, const char* key) {
  if (!j.contains(key)) return Error::InvalidArgument(std::string("proof lacks \"") + key + "\"");
  if (!j[key].is_number_unsigned()) return Error::InvalidArgument(std::string("\"") + key + "\" must be a non-negative integer");
  return j[key].get<uint64_t>();
}

}  // namespace

ProofDocument MakeProofDocument(const MissionTree& tree, uint64_t index, const OperationHashes& evidence) {
  ProofDocument doc;
  doc.scheme = tree.scheme();
  doc.hash = tree.algorithm();
  doc.root = tree.root();
  doc.leaf = tree.tree().leaf(index);
  doc.proof = tree.Prove(index, evidence);
  return doc;
}

std::string ProofDocumentToJson(const ProofDocument& doc, int indent) {
  json j;
  j["scheme"] = TreeSchemeName(doc.scheme);
  j["hash"] = HashAlgorithmName(doc.hash);
  j["root"] = doc.root.hex();
  j["size"] = doc.proof.inclusion.size;
  j["index"] = doc.proof.inclusion.index;
  j["h_s"] = doc.proof.evidence.h_s.hex();
  j["h_a"] = doc.proof.evidence.h_a.hex();
  if (doc.proof.evidence.h_l) j["h_l"] = doc.proof.evidence.h_l->hex();
  // A document parsed without "leaf" prints without it: "" would not parse.
  if (!doc.leaf.empty()) j["leaf"] = doc.leaf.hex();
  j["path"] = json::array();
  for (const Digest& d : doc.proof.inclusion.path) j["path"].push_back(d.hex());
  return j.dump(indent);
}

Result<ProofDocument> ParseProofDocument(std::string_view json_text) {
  json j = json::parse(json_text.begin(), json_text.end(), nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Error::InvalidArgument("proof is not valid JSON");
  if (!j.is_object()) return Error::InvalidArgument("proof must be a JSON object");
  // As in mission files, a misspelt field ("inde") must not be silently ignored.
  static constexpr const char* kFields[] = {"scheme", "hash", "root", "size", "index", "h_s", "h_a", "h_l", "leaf", "path"};
  for (const auto& item : j.items()) {
    if (std::find(std::begin(kFields), std::end(kFields), item.key()) == std::end(kFields)) {
      return Error::InvalidArgument("proof has unknown field \"" + item.key() + "\"");
    }
  }
  ProofDocument doc;
  if (!j.contains("scheme") || !j["scheme"].is_string()) return Error::InvalidArgument("proof lacks \"scheme\"");
  auto scheme = ParseTreeScheme(j["scheme"].get<std::string>());
  if (!scheme) return Error::InvalidArgument("proof names unknown scheme \"" + j["scheme"].get<std::string>() + "\"");
  doc.scheme = *scheme;
  if (!j.contains("hash") || !j["hash"].is_string()) return Error::InvalidArgument("proof lacks \"hash\"");
  auto hash = ParseHashAlgorithm(j["hash"].get<std::string>());
  if (!hash) return Error::InvalidArgument("proof names unknown hash \"" + j["hash"].get<std::string>() + "\"");
  doc.hash = *hash;
  const size_t h = DigestSize(doc.hash);

  auto size = UintField(j, "size");
  if (!size.ok()) return Error::InvalidArgument(size.error());
  auto index = UintField(j, "index");
  if (!index.ok()) return Error::InvalidArgument(index.error());
  auto root = HexField(j, "root", h);
  if (!root.ok()) return Error::InvalidArgument(root.error());
  auto h_s = HexField(j, "h_s", h);
  if (!h_s.ok()) return Error::InvalidArgument(h_s.error());
  auto h_a = HexField(j, "h_a", h);
  if (!h_a.ok()) return Error::InvalidArgument(h_a.error());
  doc.root = *root;
  doc.proof.inclusion.size = *size;
  doc.proof.inclusion.index = *index;
  doc.proof.evidence.h_s = *h_s;
  doc.proof.evidence.h_a = *h_a;
  if (j.contains("h_l")) {
    auto h_l = HexField(j, "h_l", h);
    if (!h_l.ok()) return Error::InvalidArgument(h_l.error());
    doc.proof.evidence.h_l = *h_l;
  }
  if (j.contains("leaf")) {
    auto leaf = HexField(j, "leaf", h);
    if (!leaf.ok()) return Error::InvalidArgument(leaf.error());
    doc.leaf = *leaf;
  }
  if (!j.contains("path") || !j["path"].is_array()) return Error::InvalidArgument("proof lacks \"path\", an array of hex hashes");
  // A path longer than 64 cannot belong to any tree of 2^64 leaves.
  if (j["path"].size() > 64) return Error::InvalidArgument("\"path\" has " + std::to_string(j["path"].size()) + " hashes, more than any tree needs");
  for (const json& e : j["path"]) {
    auto d = e.is_string() ? Digest::FromHex(e.get<std::string>()) : std::nullopt;
    if (!d || d->size() != h) return Error::InvalidArgument("\"path\" holds an element that is not a " + std::to_string(h) + "-byte hash in hex");
    doc.proof.inclusion.path.push_back(*d);
  }
  return doc;
}

}  // namespace swarmproof
