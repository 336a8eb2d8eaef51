// What the command lines of swarmctl, swarmd and sim-bridge share: one
// scheme of exit codes, so that a script can tell "the answer is no" from
// "you asked wrongly", the parse that holds CLI11's own errors to it, and
// --version.
#ifndef SWARMPROOF_PLATFORM_COMMAND_LINE_H_
#define SWARMPROOF_PLATFORM_COMMAND_LINE_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>

namespace swarmproof {

// The command did what was asked and the answer is yes.
inline constexpr int kExitOk = 0;
// The command ran and the answer is no: a proof is invalid, a mission was
// not finished, a robot refused a push.
inline constexpr int kExitNegative = 1;
// The command could not be run as asked: a bad option (CLI11's errors
// included), a file that cannot be read, is malformed or is refused as an
// output, a network that cannot be joined.
inline constexpr int kExitUsage = 2;
// SIGINT or SIGTERM stopped the command before it had its answer (128 + 2,
// the shell's convention). The daemons, whose normal end is a signal, exit 0
// for it.
inline constexpr int kExitInterrupted = 130;

// Range checks, run by CLI11 on the word itself, before the option's value
// is set and so before anything is allocated from it. UnsignedRange exists
// because CLI11 2.1 reads "-1" into an unsigned option as 2^64 - 1 (strtoull)
// and then compares that; it refuses any sign. RealRange refuses NaN and the
// infinities, which CLI::Range lets through.
CLI::Validator UnsignedRange(uint64_t min, uint64_t max);
CLI::Validator RealRange(double min, double max);

// Adds --version ("PROGRAM VERSION") to `app` and parses argv into it
// (running the callbacks of the subcommands given). nullopt: go on.
// Otherwise the process's exit code: 0 after --help or --version, kExitUsage
// after one line "PROGRAM: what is wrong" for any parse or validation error.
std::optional<int> ParseCommandLine(CLI::App& app, const std::string& program, int argc, char** argv);

}  // namespace swarmproof

#endif  // SWARMPROOF_PLATFORM_COMMAND_LINE_H_
