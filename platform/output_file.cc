#include "platform/output_file.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "platform/file_io.h"

namespace swarmproof {
namespace {

std::string KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISCHR(mode) || S_ISBLK(mode)) return "a device";
  if (S_ISSOCK(mode)) return "a socket";
  if (S_ISLNK(mode)) return "a symbolic link";
  return "not a regular file";
}

Status Check(const OutputFile& out) {
  const std::string& path = out.path;
  struct stat target {};
  if (::lstat(path.c_str(), &target) != 0) {
    if (errno != ENOENT) return Error::IoError(path + ": " + std::strerror(errno));
    const std::filesystem::path parent = std::filesystem::path(path).parent_path();
    const std::string dir = parent.empty() ? "." : parent.string();
    struct stat d {};
    if (::stat(dir.c_str(), &d) != 0 || !S_ISDIR(d.st_mode)) {
      return Error::NotFound(path + ": directory " + dir + " does not exist");
    }
    return OkStatus();
  }
  if (!S_ISREG(target.st_mode)) {
    return Error::InvalidArgument(path + ": is " + KindOf(target.st_mode) +
                                  "; refusing to replace it (name a regular file, or - for standard output)");
  }
  for (const std::string& input : out.inputs) {
    struct stat in {};
    if (input == "-" || ::stat(input.c_str(), &in) != 0) continue;
    if (in.st_dev == target.st_dev && in.st_ino == target.st_ino) {
      return Error::InvalidArgument(path + ": is this command's input " + input + "; refusing to overwrite it");
    }
  }
  if (!out.force) return Error::InvalidArgument(path + ": exists; pass --force to replace it");
  return OkStatus();
}

}  // namespace

Result<OutputFile> CheckOutputFile(const std::string& path, bool force, std::vector<std::string> inputs) {
  OutputFile out{path, force, std::move(inputs)};
  if (path.empty()) return Error::InvalidArgument("an output path is empty");
  if (out.to_stdout()) return out;
  if (Status s = Check(out); !s.ok()) return s.failure();
  return out;
}

Status WriteOutputFile(const OutputFile& out, std::span<const uint8_t> bytes) {
  if (out.to_stdout()) {
    if (std::fwrite(bytes.data(), 1, bytes.size(), stdout) != bytes.size() || std::fflush(stdout) != 0) {
      return Error::IoError(std::string("standard output: ") + std::strerror(errno));
    }
    return OkStatus();
  }
  if (Status s = Check(out); !s.ok()) return s;
  if (Status s = WriteFileAtomic(out.path, bytes); !s.ok()) return s.failure().Wrapped(out.path + ": ");
  return OkStatus();
}

Status WriteOutputFile(const OutputFile& out, const std::string& text) {
  return WriteOutputFile(out, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

Result<OutputDir> PrepareOutputDir(const std::string& path, const std::string& tool, bool force) {
  namespace fs = std::filesystem;
  if (path.empty()) return Error::InvalidArgument("an output directory is empty");
  const std::string marker = (fs::path(path) / kOutputDirMarker).string();
  OutputDir out{path, false};
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) {
    if (errno != ENOENT) return Error::IoError(path + ": " + std::strerror(errno));
    std::error_code ec;
    fs::create_directories(path, ec);
    if (ec) return Error::IoError(path + ": cannot create the directory: " + ec.message());
  } else if (!S_ISDIR(st.st_mode)) {
    return Error::InvalidArgument(path + ": is " + KindOf(st.st_mode) + ", not a directory; refusing to use it");
  } else {
    auto text = ReadFileText(marker, 4096);
    if (text.ok()) {
      if (*text != tool + "\n") {
        return Error::InvalidArgument(path + ": holds the output of another command (" + marker +
                                      "); name another directory");
      }
      out.reused = true;
    } else {
      std::error_code ec;
      const bool empty = fs::is_empty(path, ec);
      if (ec) return Error::IoError(path + ": " + ec.message());
      if (!empty && !force) {
        return Error::InvalidArgument(path + ": is a directory that is not empty and was not made by " + tool +
                                      "; pass --force to write into it (nothing in it is removed) or name another");
      }
    }
  }
  if (!out.reused) {
    if (Status s = WriteFileAtomic(marker, tool + "\n"); !s.ok()) return s.failure().Wrapped(path + ": ");
  }
  return out;
}

}  // namespace swarmproof
