// Where the operator's commands put what they make, so that no command ever
// deletes or truncates a path it did not create. Every file a command writes
// on the operator's behalf (a tree, a key, a mission, a record) goes through
// CheckOutputFile before any work is done and WriteOutputFile at the end;
// every directory it fills goes through PrepareOutputDir.
//
// The rules, the same for swarmctl, swarmd and sim-bridge:
//   - "-" is standard output;
//   - a symlink is refused (renaming over it would replace the link, and
//     writing through it would reach a file the operator did not name);
//   - anything not a regular file (directory, FIFO, device, socket) is
//     refused: the atomic writer would replace it with a regular file;
//   - an existing regular file is replaced only with --force;
//   - a command's own input (the same device and inode) is refused even with
//     --force: the input would be lost the moment the output is written;
//   - a file is written atomically (platform/file_io.h): a temporary in the
//     same directory, renamed over the target.
//
// Errors are kInvalidArgument (the operator asked for something refused),
// kNotFound or kIoError, each one line that names the path.
#ifndef SWARMPROOF_PLATFORM_OUTPUT_FILE_H_
#define SWARMPROOF_PLATFORM_OUTPUT_FILE_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "util/result.h"

namespace swarmproof {

// A target CheckOutputFile accepted.
struct OutputFile {
  std::string path;  // "-" for standard output
  bool force = false;
  std::vector<std::string> inputs;

  bool to_stdout() const { return path == "-"; }
};

// Checks `path` by the rules above; `inputs` are the files the command reads.
Result<OutputFile> CheckOutputFile(const std::string& path, bool force, std::vector<std::string> inputs = {});

// Writes the bytes to standard output, or atomically to the file after
// checking it again (it may have appeared since CheckOutputFile).
Status WriteOutputFile(const OutputFile& out, std::span<const uint8_t> bytes);
Status WriteOutputFile(const OutputFile& out, const std::string& text);

// The file that marks a directory as made by `tool`: such a directory is
// the tool's to refill.
inline constexpr const char* kOutputDirMarker = ".swarmproof-output";

struct OutputDir {
  std::string path;
  bool reused = false;  // it held the tool's marker: what the tool made before may be replaced
};

// Makes `path` ready to take `tool`'s output: creates it (and its parents)
// if it does not exist; reuses it if it is empty or holds the marker written
// by the same tool; otherwise (a non-empty directory without the marker)
// refuses unless `force`. Refuses anything that is not a directory, and a
// symlink, even with `force`. Writes the marker, so the next run may reuse it.
Result<OutputDir> PrepareOutputDir(const std::string& path, const std::string& tool, bool force);

}  // namespace swarmproof

#endif  // SWARMPROOF_PLATFORM_OUTPUT_FILE_H_
