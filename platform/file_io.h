// File I/O for the shells (swarmctl, swarmd, sim-bridge). The core in lib/
// never touches files; these helpers move bytes between files and it, through
// a FileSystem (platform/file_system.h): the operating system's unless a
// test passes another.
//
// Errors carry the FileSystem's codes: kNotFound, kIoError, and kCorruption
// for a file larger than the caller's bound.
#ifndef SWARMPROOF_PLATFORM_FILE_IO_H_
#define SWARMPROOF_PLATFORM_FILE_IO_H_

#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <vector>

#include "platform/file_system.h"
#include "util/result.h"

namespace swarmproof {

// Reads a whole file, or standard input when path is "-". Files larger than
// max_bytes are refused rather than read.
Result<std::vector<uint8_t>> ReadFileBytes(const std::string& path, size_t max_bytes = size_t{1} << 30);
Result<std::string> ReadFileText(const std::string& path, size_t max_bytes = size_t{1} << 30);

// Replaces `path` atomically and durably: writes a temporary file beside it,
// fsyncs it, renames it over `path` and fsyncs the directory, so a crash at
// any moment leaves either the old or the new content, never a mix, and once
// it returns OK the new content survives a crash. On an error the temporary
// file is removed (as far as the file system still lets it) and `path` holds
// the old or, if the error came from the directory's fsync, the new content.
Status WriteFileAtomic(FileSystem& fs, const std::string& path, std::span<const uint8_t> bytes);
// The same, with the content given in parts (written in order), so that a
// large part need not be copied next to the others first.
Status WriteFileAtomic(FileSystem& fs, const std::string& path, std::initializer_list<std::span<const uint8_t>> parts);
Status WriteFileAtomic(const std::string& path, std::span<const uint8_t> bytes);
Status WriteFileAtomic(const std::string& path, const std::string& text);

// Creates the directory `path` and any missing parents, each followed by an
// fsync of the directory that holds it, so that a crash cannot lose a
// directory (and every file written durably in it) once this returned OK.
Status CreateDirDurably(FileSystem& fs, const std::string& path);

// An exclusive advisory lock (flock(2)) on a file, held until the FileLock
// is destroyed or the process ends, however it ends: what keeps two daemons
// off one state directory. The file holds the holder's pid, for the message
// the next one prints.
class FileLock {
 public:
  // Creates `path` if needed. kMismatch (naming the holder) when another
  // process holds the lock; kIoError when the file cannot be opened.
  static Result<FileLock> Acquire(const std::string& path);

  FileLock(FileLock&& other) noexcept : fd_(other.fd_) { other.fd_ = -1; }
  FileLock& operator=(FileLock&&) = delete;
  ~FileLock();

 private:
  explicit FileLock(int fd) : fd_(fd) {}
  int fd_;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_PLATFORM_FILE_IO_H_
