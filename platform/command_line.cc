#include "platform/command_line.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

namespace swarmproof {

CLI::Validator UnsignedRange(uint64_t min, uint64_t max) {
  const std::string range = "[" + std::to_string(min) + " - " + std::to_string(max) + "]";
  return CLI::Validator(
      [min, max, range](std::string& word) -> std::string {
        const bool digits = !word.empty() && word.find_first_not_of("0123456789") == std::string::npos;
        errno = 0;
        const unsigned long long v = digits ? std::strtoull(word.c_str(), nullptr, 10) : 0;
        if (!digits || errno == ERANGE || v < min || v > max) return "\"" + word + "\" is not a whole number in " + range;
        return "";
      },
      range);
}

CLI::Validator RealRange(double min, double max) {
  std::ostringstream range;
  range << "[" << min << " - " << max << "]";
  return CLI::Validator(
      [min, max, r = range.str()](std::string& word) -> std::string {
        char* end = nullptr;
        const double v = word.empty() ? NAN : std::strtod(word.c_str(), &end);
        if (word.empty() || end != word.c_str() + word.size() || !std::isfinite(v) || v < min || v > max) {
          return "\"" + word + "\" is not a number in " + r;
        }
        return "";
      },
      range.str());
}

namespace {

// CLI11 answers a mistyped subcommand with "A subcommand is required" or
// "The following arguments were not expected": neither names the word. The
// words before the first option must walk down the tree of subcommands.
std::optional<std::string> UnknownSubcommand(CLI::App& app, int argc, char** argv) {
  CLI::App* at = &app;
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word.empty() || word[0] == '-') return std::nullopt;
    const auto subs = at->get_subcommands([](CLI::App*) { return true; });
    if (subs.empty()) return std::nullopt;
    CLI::App* next = nullptr;
    std::string known;
    for (CLI::App* sub : subs) {
      if (sub->check_name(word)) next = sub;
      known += (known.empty() ? "" : ", ") + sub->get_name();
    }
    if (next == nullptr) {
      const std::string where = at == &app ? "" : " of " + at->get_name();
      return "unknown subcommand \"" + word + "\"" + where + " (one of: " + known + ")";
    }
    at = next;
  }
  return std::nullopt;
}

}  // namespace

std::optional<int> ParseCommandLine(CLI::App& app, const std::string& program, int argc, char** argv) {
  if (auto unknown = UnknownSubcommand(app, argc, argv)) {
    std::cerr << program << ": " << *unknown << "\n";
    return kExitUsage;
  }
  app.set_version_flag("--version", program + " " + SWARMPROOF_VERSION, "Print the version and exit");
  app.failure_message([program](const CLI::App*, const CLI::Error& e) { return program + ": " + e.what() + "\n"; });
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // app.exit prints help, the version, or the error, each to the stream it
    // belongs on; its codes (105 for a validation error, ...) are CLI11's
    // own and mean nothing to a script.
    const int rc = app.exit(e);
    return rc == 0 ? kExitOk : kExitUsage;
  }
  return std::nullopt;
}

}  // namespace swarmproof
