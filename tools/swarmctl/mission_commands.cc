// swarmctl mission encode | show | prove | verify | diff | update
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include <nlohmann/json.hpp>

#include "platform/file_io.h"
#include "platform/output_file.h"
#include "metrics/communication.h"
#include "mission/mission_update.h"
#include "mission/proof_json.h"
#include "mission/announcement.h"
#include "mission/tree_file.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"

namespace swarmproof::swarmctl {
namespace {

using nlohmann::json;

struct EncodeOptions {
  std::string mission_path;
  std::string tree_path;
  bool force = false;
  bool json = false;
};

struct ShowOptions {
  std::string path;
  bool json = false;
};

struct ProveOptions {
  std::string mission_path;
  uint64_t op = 0;
  bool json = false;
};

struct VerifyOptions {
  std::string proof_path;
  std::string root_hex;
  std::string tree_path;
  bool force = false;
  bool json = false;
};

struct DiffOptions {
  std::string old_path;
  std::string new_path;
  bool json = false;
};

struct UpdateOptions {
  std::string old_path;
  std::string new_path;
  std::string tree_path;
  uint64_t from_version = 1;
  std::optional<uint64_t> carry;
  bool force = false;
  bool json = false;
};

// "sensor -> action" of operation k, when the file was a mission file.
std::string Describe(const LoadedMission& m, uint64_t k) {
  if (!m.mission) return "";
  const Operation& op = m.mission->operations[k];
  return op.sensor + " -> " + op.action + (op.location ? " at " + *op.location : "");
}

// What changes past the common prefix, index by index: an operation added,
// removed, replaced, or (the same leaf elsewhere in the old tree) moved.
json Changes(const LoadedMission& o, const LoadedMission& n, const TreeDiff& d) {
  std::map<std::string, uint64_t> old_at;
  if (d.same_encoding) {
    for (uint64_t k = d.common_prefix; k < d.old_size; ++k) old_at.emplace(o.tree.tree().leaf(k).hex(), k);
  }
  json out = json::array();
  for (uint64_t k = d.common_prefix; k < std::max(d.old_size, d.new_size); ++k) {
    json c{{"index", k}};
    if (k >= d.new_size) {
      c["change"] = "removed";
    } else {
      auto moved = old_at.find(n.tree.tree().leaf(k).hex());
      if (k >= d.old_size) {
        c["change"] = moved == old_at.end() ? "added" : "moved";
      } else {
        c["change"] = moved == old_at.end() ? "replaced" : "moved";
      }
      if (moved != old_at.end()) c["from_index"] = moved->second;
      if (n.mission) c["new"] = Describe(n, k);
    }
    if (k < d.old_size && o.mission) c["old"] = Describe(o, k);
    out.push_back(c);
  }
  return out;
}

Result<std::pair<LoadedMission, LoadedMission>> LoadPair(const std::string& a, const std::string& b) {
  auto o = LoadTreeOrMission(a);
  if (!o.ok()) return o.failure();
  auto n = LoadTreeOrMission(b);
  if (!n.ok()) return n.failure();
  return std::make_pair(std::move(o).value(), std::move(n).value());
}

int RunDiff(const DiffOptions& o) {
  auto pair = LoadPair(o.old_path, o.new_path);
  if (!pair.ok()) {
    PrintError(pair.error());
    return kExitUsage;
  }
  const auto& [before, after] = *pair;
  const TreeDiff d = DiffTrees(before.tree, after.tree);
  const json changes = Changes(before, after, d);
  if (o.json) {
    std::cout << json{{"kind", TreeDiffKindName(d.kind)},
                      {"old", {{"size", d.old_size}, {"root", before.tree.root().hex()}}},
                      {"new", {{"size", d.new_size}, {"root", after.tree.root().hex()}}},
                      {"same_encoding", d.same_encoding},
                      {"common_prefix", d.common_prefix},
                      {"changes", changes}}
                     .dump(2)
              << "\n";
    return kExitOk;
  }
  std::cout << TreeDiffKindName(d.kind) << ": " << d.old_size << " -> " << d.new_size << " operations; the first "
            << d.common_prefix << " are the same";
  if (!d.same_encoding) std::cout << " (the trees use different schemes or hashes: nothing carries over)";
  std::cout << "\n";
  if (d.kind == TreeDiff::Kind::kAppend) {
    std::cout << "robots keep every operation they hold (pushed with a consistency proof)\n";
  } else if (d.kind == TreeDiff::Kind::kEdit) {
    std::cout << "an edit: robots keep at most the first " << d.common_prefix << " operations, and redo the rest\n";
  }
  for (const json& c : changes) {
    std::cout << "  " << c["index"].get<uint64_t>() << ": " << c["change"].get<std::string>();
    if (c.contains("from_index")) std::cout << " from " << c["from_index"].get<uint64_t>();
    if (c.contains("old")) std::cout << "  old: " << c["old"].get<std::string>();
    if (c.contains("new")) std::cout << "  new: " << c["new"].get<std::string>();
    std::cout << "\n";
  }
  return kExitOk;
}

int RunUpdate(const UpdateOptions& o) {
  auto pair = LoadPair(o.old_path, o.new_path);
  if (!pair.ok()) {
    PrintError(pair.error());
    return kExitUsage;
  }
  const auto& [before, after] = *pair;
  std::string out = o.tree_path;
  if (out.empty()) out = std::filesystem::path(o.new_path).replace_extension(".tree").string();
  auto target = CheckOutputFile(out, o.force, {o.old_path, o.new_path});
  if (!target.ok()) {
    PrintError(target.error());
    return kExitUsage;
  }
  if (target->to_stdout()) {
    PrintError("-o - is not supported here: the report goes to standard output");
    return kExitUsage;
  }
  auto update = MakeUpdate(before.tree, after.tree, o.from_version, o.carry);
  if (!update.ok()) {
    PrintError(update.error());
    return kExitUsage;
  }
  WarnIfPaperScheme(after.tree.scheme());
  if (auto s = WriteOutputFile(*target, EncodeTreeFile(after.tree)); !s.ok()) {
    PrintError(s.error());
    return kExitUsage;
  }
  const MissionUpdate& u = *update;
  json proof = json::array();
  for (const Digest& h : u.consistency) proof.push_back(h.hex());
  if (o.json) {
    std::cout << json{{"kind", UpdateKindName(u.kind)},
                      {"old", {{"size", u.old_size}, {"root", u.old_root.hex()}, {"version", u.from_version}}},
                      {"new", {{"size", after.tree.size()}, {"root", after.tree.root().hex()}}},
                      {"carried", u.carried},
                      {"consistency_proof", proof},
                      {"tree_file", out}}
                     .dump(2)
              << "\n";
    return kExitOk;
  }
  std::cout << UpdateKindName(u.kind) << ": " << u.old_size << " -> " << after.tree.size() << " operations, "
            << u.carried << " carried over\n"
            << "old root  " << u.old_root.hex() << " (version " << u.from_version << ")\n"
            << "new root  " << after.tree.root().hex() << "\n";
  for (size_t i = 0; i < u.consistency.size(); ++i) std::cout << "proof[" << i << "] " << u.consistency[i].hex() << "\n";
  std::cerr << "wrote " << out << "; push it with: swarmctl push " << out << " --from " << o.old_path << " --version "
            << u.from_version + 1 << " --key KEY\n";
  return kExitOk;
}

int RunEncode(const EncodeOptions& o) {
  auto mission = LoadMission(o.mission_path);
  if (!mission.ok()) {
    PrintError(mission.error());
    return kExitUsage;
  }
  std::string out = o.tree_path;
  if (out.empty()) out = std::filesystem::path(o.mission_path).replace_extension(".tree").string();
  // Before the work, so that a refused target costs nothing.
  auto target = CheckOutputFile(out, o.force, {o.mission_path});
  if (!target.ok()) {
    PrintError(target.error());
    return kExitUsage;
  }
  if (out == "-" && !o.json) {
    PrintError("-o - writes the tree to standard output, where the root would go too: add --json to have it on stderr");
    return kExitUsage;
  }
  WarnIfPaperScheme(mission->scheme);
  const MissionTree tree = MissionTree::Encode(*mission, 0);
  if (auto s = WriteOutputFile(*target, EncodeTreeFile(tree)); !s.ok()) {
    PrintError(s.error());
    return kExitUsage;
  }
  if (o.json) {
    json j{{"root", tree.root().hex()},
           {"size", tree.size()},
           {"scheme", TreeSchemeName(tree.scheme())},
           {"hash", HashAlgorithmName(tree.algorithm())},
           {"tree_file", out}};
    (target->to_stdout() ? std::cerr : std::cout) << j.dump(2) << "\n";
  } else {
    std::cout << tree.root().hex() << "\n";
    std::cerr << "wrote " << out << " (" << tree.size() << " operations, " << TreeSchemeName(tree.scheme()) << ", "
              << HashAlgorithmName(tree.algorithm()) << ")\n";
  }
  return 0;
}

int RunShow(const ShowOptions& o) {
  auto loaded = LoadTreeOrMission(o.path);
  if (!loaded.ok()) {
    PrintError(loaded.error());
    return kExitUsage;
  }
  const MissionTree& t = loaded->tree;
  WarnIfPaperScheme(t.scheme());
  const size_t h = DigestSize(t.algorithm());
  const uint64_t leaves_bytes = t.size() * h;
  json j{{"source", loaded->mission ? "mission file" : "tree file"},
         {"size", t.size()},
         {"scheme", TreeSchemeName(t.scheme())},
         {"hash", HashAlgorithmName(t.algorithm())},
         {"root", t.root().hex()},
         {"depth", t.depth()},
         {"leaves_bytes", leaves_bytes},
         {"tree_bytes", t.tree().memory_bytes()},
         {"proof_hashes", PaperProofHashes(t.size())},
         {"proof_bytes", PaperProofBytes(t.size(), h)}};
  if (loaded->mission && !loaded->mission->name.empty()) j["name"] = loaded->mission->name;
  if (o.json) {
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  if (j.contains("name")) std::cout << "name:    " << loaded->mission->name << "\n";
  std::cout << "source:  " << j["source"].get<std::string>() << "\n"
            << "n:       " << t.size() << " operations\n"
            << "scheme:  " << TreeSchemeName(t.scheme()) << "\n"
            << "hash:    " << HashAlgorithmName(t.algorithm()) << " (" << h << "-byte digests)\n"
            << "root:    " << t.root().hex() << "\n"
            << "depth:   " << t.depth() << " levels above the leaves\n"
            << "memory:  " << leaves_bytes << " bytes of leaf hashes (the paper's figure), " << t.tree().memory_bytes()
            << " bytes for the whole tree a robot holds\n"
            << "proof:   " << PaperProofHashes(t.size()) << " hashes = " << PaperProofBytes(t.size(), h)
            << " bytes by the paper's accounting\n";
  return 0;
}

int RunProve(const ProveOptions& o) {
  auto mission = LoadMission(o.mission_path);
  if (!mission.ok()) {
    PrintError(mission.error());
    return kExitUsage;
  }
  WarnIfPaperScheme(mission->scheme);
  if (o.op >= mission->operations.size()) {
    PrintError(o.mission_path + ": --op " + std::to_string(o.op) + " is out of range: the mission has " +
               std::to_string(mission->operations.size()) + " operations, numbered from 0");
    return kExitUsage;
  }
  const MissionTree tree = MissionTree::Encode(*mission, 0);
  Hasher hasher(mission->hash);
  const ProofDocument doc = MakeProofDocument(tree, o.op, HashOperation(hasher, mission->operations[o.op]));
  if (o.json) {
    std::cout << ProofDocumentToJson(doc) << "\n";
    return 0;
  }
  const auto& p = doc.proof;
  std::cout << "operation " << p.inclusion.index << " of " << p.inclusion.size << " (" << TreeSchemeName(doc.scheme)
            << ", " << HashAlgorithmName(doc.hash) << ")\n"
            << "root  " << doc.root.hex() << "\n"
            << "h_s   " << p.evidence.h_s.hex() << "\n"
            << "h_a   " << p.evidence.h_a.hex() << "\n";
  if (p.evidence.h_l) std::cout << "h_l   " << p.evidence.h_l->hex() << "\n";
  std::cout << "leaf  " << doc.leaf.hex() << "\n";
  for (size_t i = 0; i < p.inclusion.path.size(); ++i) {
    std::cout << "path[" << i << "] " << p.inclusion.path[i].hex() << "\n";
  }
  return 0;
}

int RunVerify(const VerifyOptions& o) {
  auto report = [&](bool valid, const std::string& message) {
    if (o.json) {
      std::cout << json{{"valid", valid}, {"reason", message}}.dump() << "\n";
    } else {
      (valid ? std::cout : std::cerr) << (valid ? "valid: " : "invalid: ") << message << "\n";
    }
    return valid ? kExitOk : kExitNegative;
  };
  // A file that cannot be read or parsed is no answer about the proof: it is
  // an error (exit 2, {"error": ...}), never "valid": false.
  auto fail = [&](const std::string& message) {
    if (o.json) std::cout << json{{"error", message}}.dump() << "\n";
    PrintError(message);
    return kExitUsage;
  };
  auto text = ReadFileText(o.proof_path, size_t{16} << 20);
  if (!text.ok()) return fail(o.proof_path + ": " + text.error());
  auto doc = ParseProofDocument(*text);
  if (!doc.ok()) return fail(o.proof_path + ": " + doc.error());
  WarnIfPaperScheme(doc->scheme);
  TreeHasher hasher(doc->scheme, doc->hash);
  const OperationProof& proof = doc->proof;

  if (!doc->leaf.empty() && !(OperationLeafHash(hasher, proof.evidence) == doc->leaf)) {
    return report(false, "the stated leaf is not the leaf hash of h_s and h_a");
  }
  Status status = OkStatus();
  if (!o.tree_path.empty()) {
    auto loaded = LoadTreeOrMission(o.tree_path);
    if (!loaded.ok()) return fail(loaded.error());
    if (loaded->tree.scheme() != doc->scheme || loaded->tree.algorithm() != doc->hash) {
      return report(false, "the proof's scheme or hash is not the tree's");
    }
    status = loaded->tree.Verify(hasher, proof);
  } else {
    Digest root = doc->root;
    if (!o.root_hex.empty()) {
      auto parsed = Digest::FromHex(o.root_hex);
      if (!parsed || parsed->size() != hasher.digest_size()) {
        return fail("--root is not a " + std::to_string(hasher.digest_size()) + "-byte hash in hex");
      }
      root = *parsed;
    } else {
      std::cerr << "swarmctl: warning: no --root or --tree given: checking against the root the proof itself "
                   "states, which shows only that the proof is consistent\n";
    }
    status = VerifyOperationProof(hasher, proof, root);
  }
  if (!status.ok()) return report(false, status.error());
  return report(true, "operation " + std::to_string(proof.inclusion.index) + " of " +
                          std::to_string(proof.inclusion.size));
}

}  // namespace

void RegisterMissionCommands(CLI::App& app) {
  CLI::App* mission = app.add_subcommand("mission", "Encode, inspect, prove and verify missions");
  mission->require_subcommand(1);

  auto enc = std::make_shared<EncodeOptions>();
  CLI::App* encode = mission->add_subcommand(
      "encode", "Encode a mission file into the tree file robots receive (hashes only); prints the root in hex");
  encode->add_option("FILE", enc->mission_path, "Mission file (JSON)")->required();
  encode->add_option("-o,--output", enc->tree_path,
                     "Tree file to write (default: FILE with extension .tree; - for standard output, with --json)");
  encode->add_flag("--force", enc->force, "Replace an existing tree file");
  encode->add_flag("--json", enc->json, "Print a JSON object instead of the bare root");
  OnRun(encode, [enc] { return RunEncode(*enc); });

  auto sh = std::make_shared<ShowOptions>();
  CLI::App* show = mission->add_subcommand("show", "Print n, scheme, hash, root, depth and memory of a tree or mission");
  show->add_option("FILE", sh->path, "Tree file or mission file")->required();
  show->add_flag("--json", sh->json, "Print JSON");
  OnRun(show, [sh] { return RunShow(*sh); });

  auto pr = std::make_shared<ProveOptions>();
  CLI::App* prove = mission->add_subcommand("prove", "Print the inclusion proof of one operation (needs the mission file)");
  prove->add_option("FILE", pr->mission_path, "Mission file (JSON)")->required();
  prove->add_option("--op", pr->op, "Operation index, from 0")->required()->check(UnsignedRange(0, UINT64_MAX));
  prove->add_flag("--json", pr->json, "Print the proof as JSON, the form `mission verify` reads");
  OnRun(prove, [pr] { return RunProve(*pr); });

  auto di = std::make_shared<DiffOptions>();
  CLI::App* diff = mission->add_subcommand(
      "diff", "Compare two versions of a mission: append, edit or identical, the longest common prefix of operations "
              "(what robots may keep) and what changes after it");
  diff->add_option("OLD", di->old_path, "The version robots hold (tree or mission file)")->required();
  diff->add_option("NEW", di->new_path, "The next version (tree or mission file)")->required();
  diff->add_flag("--json", di->json, "Print {kind, old, new, common_prefix, changes: [{index, change, ...}]} as JSON");
  OnRun(diff, [di] { return RunDiff(*di); });

  auto up = std::make_shared<UpdateOptions>();
  CLI::App* update = mission->add_subcommand(
      "update", "Encode the next version of a mission and print how it updates the old one: an append with its RFC "
                "9162 consistency proof, or an edit with the operations carried over");
  update->add_option("OLD", up->old_path, "The version robots hold (tree or mission file)")->required();
  update->add_option("NEW", up->new_path, "The next version (mission or tree file)")->required();
  update->add_option("-o,--output", up->tree_path, "Tree file to write (default: NEW with extension .tree)");
  update->add_option("--from-version", up->from_version, "The version OLD was pushed as")
      ->capture_default_str()
      ->check(UnsignedRange(1, kMaxAnnouncementVersion - 1));
  update->add_option("--carry", up->carry, "For an edit: how many leading operations carry over (default: the whole "
                                           "common prefix)")
      ->check(UnsignedRange(0, UINT64_MAX));
  update->add_flag("--force", up->force, "Replace an existing tree file");
  update->add_flag("--json", up->json, "Print {kind, old, new, carried, consistency_proof, tree_file} as JSON");
  OnRun(update, [up] { return RunUpdate(*up); });

  auto ve = std::make_shared<VerifyOptions>();
  CLI::App* verify = mission->add_subcommand(
      "verify", "Verify a JSON proof; exits 0 if valid, 1 with the reason if not, 2 if it cannot be read");
  verify->add_option("--proof", ve->proof_path, "Proof file, or - for standard input")->required();
  auto* root = verify->add_option("--root", ve->root_hex, "The root to verify against, in hex (trusted)");
  verify->add_option("--tree", ve->tree_path, "A tree or mission file whose root and size to verify against")
      ->excludes(root);
  verify->add_flag("--json", ve->json, "Print {\"valid\", \"reason\"} as JSON, or {\"error\"} when there is no answer");
  OnRun(verify, [ve] { return RunVerify(*ve); });
}

}  // namespace swarmproof::swarmctl
