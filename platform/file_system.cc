#include "platform/file_system.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace swarmproof {
namespace {

// "cannot open x: No such file or directory", with the code errno implies.
Error ErrnoError(const std::string& what, int err) {
  std::string message = what + ": " + std::strerror(err);
  if (err == ENOENT || err == ENOTDIR) return Error::NotFound(std::move(message));
  return Error::IoError(std::move(message));
}

class PosixWritableFile final : public WritableFile {
 public:
  PosixWritableFile(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  ~PosixWritableFile() override {
    if (fd_ >= 0) ::close(fd_);
  }

  Status Append(std::span<const uint8_t> bytes) override {
    size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t put = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (put < 0) {
        if (errno == EINTR) continue;
        return ErrnoError("cannot write " + path_, errno);
      }
      done += static_cast<size_t>(put);
    }
    return OkStatus();
  }

  Status Sync() override {
    if (::fsync(fd_) != 0) return ErrnoError("cannot fsync " + path_, errno);
    return OkStatus();
  }

  Status Close() override {
    const int fd = fd_;
    fd_ = -1;
    // Linux closes the descriptor even when close() fails: never retry.
    if (::close(fd) != 0) return ErrnoError("cannot close " + path_, errno);
    return OkStatus();
  }

 private:
  std::string path_;
  int fd_;
};

class PosixFileSystem final : public FileSystem {
 public:
  Result<std::vector<uint8_t>> ReadFile(const std::string& path, size_t max_bytes) override {
    const bool from_stdin = path == "-";
    const int fd = from_stdin ? STDIN_FILENO : ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) {
      const int err = errno;
      // The messages are the ones swarmctl has always printed after the path.
      std::string message = std::string("cannot open: ") + std::strerror(err);
      if (err == ENOENT || err == ENOTDIR) return Error::NotFound(std::move(message));
      return Error::IoError(std::move(message));
    }
    Result<std::vector<uint8_t>> out = ReadAll(fd, max_bytes);
    if (!from_stdin) ::close(fd);
    return out;
  }

  Result<std::unique_ptr<WritableFile>> NewWritableFile(const std::string& path) override {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) return ErrnoError("cannot create " + path, errno);
    return std::unique_ptr<WritableFile>(new PosixWritableFile(path, fd));
  }

  Status Rename(const std::string& from, const std::string& to) override {
    if (::rename(from.c_str(), to.c_str()) != 0) return ErrnoError("cannot rename " + from + " to " + to, errno);
    return OkStatus();
  }

  Status SyncDir(const std::string& dir) override {
    const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0) return ErrnoError("cannot open the directory " + dir, errno);
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    if (rc != 0) return ErrnoError("cannot fsync the directory " + dir, err);
    return OkStatus();
  }

  Status Remove(const std::string& path) override {
    if (::unlink(path.c_str()) != 0) return ErrnoError("cannot remove " + path, errno);
    return OkStatus();
  }

  Status CreateDir(const std::string& path) override {
    if (::mkdir(path.c_str(), 0755) == 0) return OkStatus();
    const int err = errno;
    struct stat st;
    if (err == EEXIST && ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) return OkStatus();
    if (err == EEXIST) return Error::IoError("cannot create the directory " + path + ": it exists and is not a directory");
    return ErrnoError("cannot create the directory " + path, err);
  }

  Result<bool> Exists(const std::string& path) override {
    struct stat st;
    if (::stat(path.c_str(), &st) == 0) return true;
    if (errno == ENOENT || errno == ENOTDIR) return false;
    return ErrnoError("cannot look at " + path, errno);
  }

 private:
  static Result<std::vector<uint8_t>> ReadAll(int fd, size_t max_bytes) {
    std::vector<uint8_t> out;
    uint8_t buf[65536];
    for (;;) {
      const ssize_t got = ::read(fd, buf, sizeof buf);
      if (got < 0) {
        if (errno == EINTR) continue;
        return Error::IoError(std::string("cannot read: ") + std::strerror(errno));
      }
      if (got == 0) return out;
      if (out.size() + static_cast<size_t>(got) > max_bytes) {
        return Error::Corruption("larger than " + std::to_string(max_bytes) + " bytes, refused");
      }
      out.insert(out.end(), buf, buf + got);
    }
  }
};

}  // namespace

FileSystem* FileSystem::Default() {
  static PosixFileSystem* const fs = new PosixFileSystem;  // never destroyed: usable until exit
  return fs;
}

}  // namespace swarmproof
