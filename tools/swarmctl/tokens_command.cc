// swarmctl mission tokens: writes a copy of a foraging mission in which every
// task carries a fresh 128-bit token (mission/mission_token.h), so that what
// a robot reads at a task cannot be guessed from the colours alone. The
// tokens come from OpenSSL's RAND_bytes, here in the operator's tool: the
// core in lib/ has no source of randomness and only checks their spelling.
#include <openssl/rand.h>

#include <iostream>
#include <memory>

#include <nlohmann/json.hpp>

#include "platform/file_io.h"
#include "platform/output_file.h"
#include "platform/dds/codec.h"
#include "mission/mission_token.h"
#include "tools/swarmctl/commands.h"
#include "tools/swarmctl/mission_io.h"

namespace swarmproof::swarmctl {
namespace {

struct TokensOptions {
  std::string mission_path;
  std::string out_path;
  std::string name;
  bool force = false;
  bool json = false;
};

int RunTokens(const TokensOptions& o) {
  if (o.json && o.out_path == "-") {
    PrintError("--json and -o - would both write to standard output; pick one");
    return kExitUsage;
  }
  auto target = CheckOutputFile(o.out_path, o.force, {o.mission_path});
  if (!target.ok()) {
    PrintError(target.error());
    return kExitUsage;
  }
  auto mission = LoadMission(o.mission_path);
  if (!mission.ok()) {
    PrintError(mission.error());
    return kExitUsage;
  }
  if (mission->kind != MissionKind::kForaging) {
    PrintError(o.mission_path +
               ": tokens are for foraging missions, whose tasks can show one; a maze robot reads its cell from where "
               "it stands");
    return kExitUsage;
  }
  // The text is valid (it just parsed); ordered_json keeps its field order.
  auto text = ReadFileText(o.mission_path, size_t{256} << 20);
  if (!text.ok()) {
    PrintError(o.mission_path + ": " + text.error());
    return kExitUsage;
  }
  nlohmann::ordered_json doc = nlohmann::ordered_json::parse(*text);
  nlohmann::ordered_json tokens = nlohmann::ordered_json::array();
  for (size_t k = 0; k < mission->operations.size(); ++k) {
    MissionTokenBytes bytes;
    if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) {
      PrintError("OpenSSL's RAND_bytes failed: no tokens written");
      return kExitUsage;
    }
    tokens.push_back(EncodeMissionToken(bytes));
  }
  doc["foraging"]["tokens"] = tokens;
  if (!o.name.empty()) doc["name"] = o.name;
  const std::string out_text = doc.dump(2) + "\n";
  // What is written must be a mission the tools accept.
  auto check = ParseMission(out_text);
  if (!check.ok()) {
    PrintError(o.mission_path + ": the mission with tokens would not parse: " + check.error());
    return kExitUsage;
  }
  if (auto s = WriteOutputFile(*target, out_text); !s.ok()) {
    PrintError(s.error());
    return kExitUsage;
  }
  if (o.json) {
    std::cout << nlohmann::json{{"output", o.out_path}, {"labels", check->colours}}.dump() << "\n";
  } else {
    std::cerr << "wrote " << o.out_path << " (" << check->operations.size() << " tasks, each with a fresh "
              << kMissionTokenBits << "-bit token); show each task's label at its task:\n";
    for (size_t k = 0; k < check->colours.size(); ++k) {
      (target->to_stdout() ? std::cerr : std::cout) << "task " << k << "  " << check->colours[k] << "\n";
    }
  }
  for (const std::string& label : check->colours) {
    if (label.size() > dds::kMaxColourLength) {
      std::cerr << "swarmctl: warning: task label \"" << label << "\" is " << label.size() << " bytes; the DDS wire "
                << "carries at most " << dds::kMaxColourLength << ", so swarmctl run cannot show it (use a shorter "
                << "colour name)\n";
    }
  }
  return 0;
}

}  // namespace

void RegisterMissionTokensCommand(CLI::App& mission) {
  auto o = std::make_shared<TokensOptions>();
  CLI::App* tokens = mission.add_subcommand(
      "tokens", "Write a copy of a foraging mission with a fresh random 128-bit token at every task (COLOUR#TOKEN)");
  tokens->add_option("FILE", o->mission_path, "Foraging mission file (JSON); existing tokens are replaced")->required();
  tokens->add_option("-o,--output", o->out_path, "Mission file to write (- for standard output)")->required();
  tokens->add_flag("--force", o->force, "Replace an existing file");
  tokens->add_flag("--json", o->json, "Print the output path and the task labels as JSON");
  tokens->add_option("--name", o->name, "Name of the new mission (default: the input's)");
  OnRun(tokens, [o] { return RunTokens(*o); });
}

}  // namespace swarmproof::swarmctl
