// swarmctl keygen: the operator's Ed25519 key pair, which signs mission
// announcements; swarmd is started with the public half.
#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "platform/keys.h"
#include "platform/output_file.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"

namespace swarmproof::swarmctl {
namespace {

struct KeygenOptions {
  std::string out = "operator";
  bool force = false;
  bool json = false;
};

int RunKeygen(const KeygenOptions& o) {
  const std::string priv = o.out + ".key", pub = o.out + ".pub";
  // Both checked before either is written: a half-replaced pair would be
  // worse than none.
  for (const std::string& path : {priv, pub}) {
    if (auto target = CheckOutputFile(path, o.force); !target.ok()) {
      PrintError(target.error());
      return kExitUsage;
    }
  }
  auto key = GenerateEd25519Key();
  if (!key.ok()) {
    PrintError(key.error());
    return kExitUsage;
  }
  auto public_key = Ed25519PublicKeyOf(*key);
  if (!public_key.ok()) {
    PrintError(public_key.error());
    return kExitUsage;
  }
  if (auto s = WritePrivateKeyPem(priv, *key); !s.ok()) {
    PrintError(priv + ": " + s.error());
    return kExitUsage;
  }
  if (auto s = WritePublicKeyPem(pub, *public_key); !s.ok()) {
    PrintError(pub + ": " + s.error());
    return kExitUsage;
  }
  if (o.json) {
    std::cout << nlohmann::json{{"private_key", priv}, {"public_key", pub}}.dump() << "\n";
  } else {
    std::cout << "wrote " << priv << " (private, keep it; signs announcements and credentials) and " << pub
              << " (public: what observers check against; `swarmctl enroll` puts it in every credential)\n";
  }
  return 0;
}

}  // namespace

void RegisterKeyCommands(CLI::App& app) {
  auto o = std::make_shared<KeygenOptions>();
  CLI::App* keygen = app.add_subcommand("keygen", "Make the operator's Ed25519 key pair (NAME.key and NAME.pub)");
  keygen->add_option("-o,--output", o->out, "Path prefix of the two files (default: operator)");
  keygen->add_flag("--force", o->force, "Replace existing files");
  keygen->add_flag("--json", o->json, "Print the two paths as JSON");
  OnRun(keygen, [o] { return RunKeygen(*o); });
}

}  // namespace swarmproof::swarmctl
