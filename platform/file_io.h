// File I/O for the shells (swarmctl, swarmd, sim-bridge). The core in lib/
// never touches files; these helpers move bytes between files and it.
#ifndef SWARMPROOF_PLATFORM_FILE_IO_H_
#define SWARMPROOF_PLATFORM_FILE_IO_H_

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "util/result.h"

namespace swarmproof {

// Reads a whole file, or standard input when path is "-". Files larger than
// max_bytes are refused rather than read.
Result<std::vector<uint8_t>> ReadFileBytes(const std::string& path, size_t max_bytes = size_t{1} << 30);
Result<std::string> ReadFileText(const std::string& path, size_t max_bytes = size_t{1} << 30);

// Replaces `path` atomically: writes a temporary file beside it, fsyncs it,
// renames it over `path` and fsyncs the directory, so a crash at any moment
// leaves either the old or the new content, never a mix.
Status WriteFileAtomic(const std::string& path, std::span<const uint8_t> bytes);
Status WriteFileAtomic(const std::string& path, const std::string& text);

}  // namespace swarmproof

#endif  // SWARMPROOF_PLATFORM_FILE_IO_H_
