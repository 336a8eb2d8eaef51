// swarmctl mission encode | show | prove | verify
#include <filesystem>
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "platform/file_io.h"
#include "platform/output_file.h"
#include "metrics/communication.h"
#include "mission/proof_json.h"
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
  encode->callback([enc] { ExitCode() = RunEncode(*enc); });

  auto sh = std::make_shared<ShowOptions>();
  CLI::App* show = mission->add_subcommand("show", "Print n, scheme, hash, root, depth and memory of a tree or mission");
  show->add_option("FILE", sh->path, "Tree file or mission file")->required();
  show->add_flag("--json", sh->json, "Print JSON");
  show->callback([sh] { ExitCode() = RunShow(*sh); });

  auto pr = std::make_shared<ProveOptions>();
  CLI::App* prove = mission->add_subcommand("prove", "Print the inclusion proof of one operation (needs the mission file)");
  prove->add_option("FILE", pr->mission_path, "Mission file (JSON)")->required();
  prove->add_option("--op", pr->op, "Operation index, from 0")->required()->check(UnsignedRange(0, UINT64_MAX));
  prove->add_flag("--json", pr->json, "Print the proof as JSON, the form `mission verify` reads");
  prove->callback([pr] { ExitCode() = RunProve(*pr); });

  auto ve = std::make_shared<VerifyOptions>();
  CLI::App* verify = mission->add_subcommand(
      "verify", "Verify a JSON proof; exits 0 if valid, 1 with the reason if not, 2 if it cannot be read");
  verify->add_option("--proof", ve->proof_path, "Proof file, or - for standard input")->required();
  auto* root = verify->add_option("--root", ve->root_hex, "The root to verify against, in hex (trusted)");
  verify->add_option("--tree", ve->tree_path, "A tree or mission file whose root and size to verify against")
      ->excludes(root);
  verify->add_flag("--json", ve->json, "Print {\"valid\", \"reason\"} as JSON, or {\"error\"} when there is no answer");
  verify->callback([ve] { ExitCode() = RunVerify(*ve); });
}

}  // namespace swarmproof::swarmctl
