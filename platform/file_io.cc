#include "platform/file_io.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <filesystem>

namespace swarmproof {
namespace {

std::filesystem::path DirOf(const std::filesystem::path& p) {
  return p.has_parent_path() ? p.parent_path() : std::filesystem::path(".");
}

}  // namespace

Result<std::vector<uint8_t>> ReadFileBytes(const std::string& path, size_t max_bytes) {
  return FileSystem::Default()->ReadFile(path, max_bytes);
}

Result<std::string> ReadFileText(const std::string& path, size_t max_bytes) {
  auto bytes = ReadFileBytes(path, max_bytes);
  if (!bytes.ok()) return bytes.failure();
  return std::string(bytes->begin(), bytes->end());
}

Status WriteFileAtomic(FileSystem& fs, const std::string& path, std::span<const uint8_t> bytes) {
  return WriteFileAtomic(fs, path, {bytes});
}

Status WriteFileAtomic(FileSystem& fs, const std::string& path, std::initializer_list<std::span<const uint8_t>> parts) {
  const std::filesystem::path target(path);
  const std::string dir = DirOf(target).string();
  // One writer per process: the pid keeps two processes' temporaries apart.
  const std::string tmp =
      (DirOf(target) / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()))).string();
  auto file = fs.NewWritableFile(tmp);
  if (!file.ok()) return file.failure();
  Status s = OkStatus();
  for (std::span<const uint8_t> part : parts) {
    if (s.ok()) s = (*file)->Append(part);
  }
  if (s.ok()) s = (*file)->Sync();
  if (s.ok()) s = (*file)->Close();
  if (s.ok()) s = fs.Rename(tmp, path);
  if (!s.ok()) {
    file->reset();
    (void)fs.Remove(tmp);  // best effort: a stray temporary is harmless, the next write truncates it
    return s;
  }
  // Without this the rename itself may not survive a crash, though the
  // caller was told the new content is there.
  return fs.SyncDir(dir);
}

Status WriteFileAtomic(const std::string& path, std::span<const uint8_t> bytes) {
  return WriteFileAtomic(*FileSystem::Default(), path, bytes);
}

Status WriteFileAtomic(const std::string& path, const std::string& text) {
  return WriteFileAtomic(path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(text.data()), text.size()));
}

Status CreateDirDurably(FileSystem& fs, const std::string& path) {
  // The missing directories, outermost first.
  std::vector<std::filesystem::path> missing;
  for (std::filesystem::path p = std::filesystem::path(path).lexically_normal(); !p.empty();) {
    if (p.filename().empty()) p = p.parent_path();  // "a/b/" names "a/b"
    auto exists = fs.Exists(p.string());
    if (!exists.ok()) return exists.failure();
    if (*exists) break;
    missing.push_back(p);
    if (!p.has_parent_path()) break;
    p = p.parent_path();
  }
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (Status s = fs.CreateDir(it->string()); !s.ok()) return s;
    if (Status s = fs.SyncDir(DirOf(*it).string()); !s.ok()) return s;
  }
  return OkStatus();
}

Result<FileLock> FileLock::Acquire(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd < 0) return Error::IoError("cannot open " + path + ": " + std::strerror(errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    char holder[32] = {0};
    const ssize_t got = ::pread(fd, holder, sizeof holder - 1, 0);
    ::close(fd);
    if (err != EWOULDBLOCK) return Error::IoError("cannot lock " + path + ": " + std::strerror(err));
    std::string pid = got > 0 ? std::string(holder, static_cast<size_t>(got)) : "";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    return Error::Mismatch(path + " is locked by another process" + (pid.empty() ? "" : " (pid " + pid + ")"));
  }
  // The pid is only for that message: a failure to write it changes nothing.
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) == 0) (void)!::pwrite(fd, pid.data(), pid.size(), 0);
  return FileLock(fd);
}

FileLock::~FileLock() {
  if (fd_ >= 0) ::close(fd_);  // closing the last descriptor releases the lock
}

}  // namespace swarmproof
