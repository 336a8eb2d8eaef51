// swarmctl completion bash: a bash completion script made from swarmctl's
// own command-line definition (every subcommand and option CLI11 knows), so
// that it cannot fall behind the commands.
#include <iostream>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tools/swarmctl/commands.h"

namespace swarmproof::swarmctl {
namespace {

// The words that may follow each subcommand path ("swarmctl",
// "swarmctl mission encode", ...; bash's associative arrays have no empty
// key): its subcommands and its long options.
void Collect(const CLI::App* app, const std::string& path, std::map<std::string, std::vector<std::string>>* words) {
  std::vector<std::string>& here = (*words)[path];
  for (const CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; })) {
    here.push_back(sub->get_name());
    Collect(sub, path + " " + sub->get_name(), words);
  }
  for (const CLI::Option* opt : app->get_options()) {
    for (const std::string& name : opt->get_lnames()) here.push_back("--" + name);
  }
}

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\' || c == '$' || c == '`') out += '\\';
    out += c;
  }
  return out + "\"";
}

int PrintBash(const CLI::App* root) {
  std::map<std::string, std::vector<std::string>> words;
  Collect(root, "swarmctl", &words);
  std::cout << "# bash completion for swarmctl, made by `swarmctl completion bash` from its command line.\n"
               "# Use: source <(swarmctl completion bash)\n"
               "declare -gA _swarmctl_words=(\n";
  for (const auto& [path, list] : words) {
    std::string joined;
    for (const std::string& w : list) joined += (joined.empty() ? "" : " ") + w;
    std::cout << "  [" << Quoted(path) << "]=" << Quoted(joined) << "\n";
  }
  std::cout << ")\n"
               "_swarmctl() {\n"
               "  local cur=\"${COMP_WORDS[COMP_CWORD]}\" path=swarmctl word next i\n"
               "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
               "    word=\"${COMP_WORDS[i]}\"\n"
               "    next=\"$path $word\"\n"
               "    [[ $word != -* && -n ${_swarmctl_words[$next]+set} ]] && path=\"$next\"\n"
               "  done\n"
               "  COMPREPLY=($(compgen -W \"${_swarmctl_words[$path]}\" -- \"$cur\"))\n"
               "  [[ ${#COMPREPLY[@]} -eq 0 ]] && COMPREPLY=($(compgen -f -- \"$cur\"))\n"
               "  return 0\n"
               "}\n"
               "complete -F _swarmctl swarmctl\n";
  return kExitOk;
}

}  // namespace

void RegisterCompletionCommand(CLI::App& app) {
  CLI::App* completion = app.add_subcommand("completion", "Print a shell completion script for swarmctl");
  completion->require_subcommand(1);
  CLI::App* bash = completion->add_subcommand("bash", "The bash script: source <(swarmctl completion bash)");
  const CLI::App* root = &app;
  OnRun(bash, [root] { return PrintBash(root); });
}

}  // namespace swarmproof::swarmctl
