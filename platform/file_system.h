// FileSystem: the file operations the durable writers (the atomic writer in
// platform/file_io.h, swarmd's StateStore, the sim-bridge's checkpoint) are
// built of, behind an interface, so that a test can put a file system under
// them that fails or "loses power" at any step (tests/support/) and check
// what the real code reads back afterwards.
//
// The operations are exactly the steps whose order makes a write durable:
// create and append to a file, fsync it, rename it, fsync its directory. What
// each promises is POSIX's, no more: data appended is durable only after
// Sync(); a new, renamed or removed directory entry only after SyncDir() of
// the directory that holds it.
//
// Errors: kNotFound when a path (or the directory it would be in) does not
// exist; kIoError for every other failure of the operating system; every
// message is one line naming the path.
//
// Thread-safety: Default() is safe to use from any thread; a WritableFile is
// used by one thread at a time.
#ifndef SWARMPROOF_PLATFORM_FILE_SYSTEM_H_
#define SWARMPROOF_PLATFORM_FILE_SYSTEM_H_

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "util/result.h"

namespace swarmproof {

// A file open for writing from its start (it was created or truncated).
class WritableFile {
 public:
  virtual ~WritableFile() = default;
  virtual Status Append(std::span<const uint8_t> bytes) = 0;
  // Makes everything appended so far durable (fsync).
  virtual Status Sync() = 0;
  // After Close() only the destructor may be called; destroying an open
  // file closes it, ignoring errors.
  virtual Status Close() = 0;
};

class FileSystem {
 public:
  virtual ~FileSystem() = default;

  // The operating system's (POSIX) file system. Never null; lives for the
  // whole process.
  static FileSystem* Default();

  // The whole file ("-": standard input, for the POSIX one). Files larger
  // than max_bytes are refused (kCorruption: the caller's bound is what a
  // sound file of its kind can be) rather than read.
  virtual Result<std::vector<uint8_t>> ReadFile(const std::string& path, size_t max_bytes) = 0;
  // Creates `path`, or truncates it if it exists; mode 0644 less the umask.
  virtual Result<std::unique_ptr<WritableFile>> NewWritableFile(const std::string& path) = 0;
  // Replaces `to` if it exists, atomically (rename(2)).
  virtual Status Rename(const std::string& from, const std::string& to) = 0;
  // Makes the directory's entries (files created, renamed or removed in it)
  // durable.
  virtual Status SyncDir(const std::string& dir) = 0;
  virtual Status Remove(const std::string& path) = 0;
  // One directory, whose parent exists; already being a directory is fine.
  virtual Status CreateDir(const std::string& path) = 0;
  virtual Result<bool> Exists(const std::string& path) = 0;
};

}  // namespace swarmproof

#endif  // SWARMPROOF_PLATFORM_FILE_SYSTEM_H_
