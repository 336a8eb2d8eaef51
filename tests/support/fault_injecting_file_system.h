// FaultInjectingFileSystem: an in-memory FileSystem (platform/file_system.h)
// that models what a power loss keeps, for crash tests of the durable
// writers. Test-only.
//
// The model is POSIX's promise, no more:
//   - a file's data is durable as of its last Sync(); what was appended (or
//     truncated) since can survive whole, be lost, or survive torn (a prefix
//     of it);
//   - a directory's entries are durable as of its last SyncDir(); each entry
//     created, renamed over, renamed away or removed since can survive or be
//     lost, each independently of the others;
//   - a directory whose own entry is lost takes everything in it along.
//
// Every call that changes something (NewWritableFile, Append, Sync, Rename,
// SyncDir, Remove, CreateDir) is one step, counted from 0 by steps().
// CrashAtStep(n) makes step n not happen: it fails with kIoError "injected
// crash", as does every call after it, reads included (the machine is off).
// Then PowerLossOutcomes() counts the states the disk may come back in and
// PowerLoss(k) brings back the k-th: the enumeration covers every
// combination of the choices above, so a test that tries them all has tried
// every state POSIX allows.
//
// Paths: "/"-separated, absolute or not (both from one root, which always
// exists); "." and empty components are ignored; ".." is not supported.
//
// Thread-safety: none; one test thread.
#ifndef SWARMPROOF_TESTS_SUPPORT_FAULT_INJECTING_FILE_SYSTEM_H_
#define SWARMPROOF_TESTS_SUPPORT_FAULT_INJECTING_FILE_SYSTEM_H_

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "platform/file_system.h"

namespace swarmproof::test_support {

class FaultInjectingFileSystem final : public FileSystem {
 public:
  FaultInjectingFileSystem();

  Result<std::vector<uint8_t>> ReadFile(const std::string& path, size_t max_bytes) override;
  Result<std::unique_ptr<WritableFile>> NewWritableFile(const std::string& path) override;
  Status Rename(const std::string& from, const std::string& to) override;
  Status SyncDir(const std::string& dir) override;
  Status Remove(const std::string& path) override;
  Status CreateDir(const std::string& path) override;
  Result<bool> Exists(const std::string& path) override;

  // Steps taken since construction (or the last PowerLoss).
  uint64_t steps() const { return steps_; }
  // REQUIRES: not crashed.
  void CrashAtStep(uint64_t step) { crash_at_ = step; }
  bool crashed() const { return crashed_; }

  // How many states a power loss now may leave (crashed or not: the power
  // may go at any moment).
  uint64_t PowerLossOutcomes() const;
  // REQUIRES: outcome < PowerLossOutcomes(). The machine comes back up:
  // everything is durable, files opened before are dead for good, steps()
  // is 0 and no crash is set.
  void PowerLoss(uint64_t outcome);
  // What the outcome chose, for a failure message.
  std::string DescribeOutcome(uint64_t outcome) const;
  // Everything as it is now becomes durable (the page cache written back),
  // as after a clean shutdown; resets steps() to 0.
  void Settle();

  // ReadFile(path) fails with kIoError from now on, without a crash: a bad
  // sector under one file.
  void FailReadsOf(const std::string& path) { unreadable_.push_back(Normal(path)); }
  // The names in a directory, sorted; empty if it is none.
  std::vector<std::string> List(const std::string& dir) const;

 private:
  class File;
  struct Node {
    bool is_dir = false;
    std::string data, synced;                     // files
    std::map<std::string, int> entries, synced_entries;  // directories: name -> node
  };
  // One choice a power loss makes: keep, lose or tear a node's data; keep
  // or lose a directory's entry.
  struct Volatile {
    int node;
    std::string name;  // empty: the node's data; else the entry of that name
    int choices;
  };

  static std::string Normal(const std::string& path);
  static std::vector<std::string> Split(const std::string& path);
  // The node at path, or -1.
  int Find(const std::string& path) const;
  // The directory node that holds path's last component, and that name.
  Result<std::pair<int, std::string>> Parent(const std::string& path) const;
  // Counts a step; the crash if it is this one, or one was before.
  Status Step();
  Status Dead() const;
  std::vector<Volatile> Pending() const;
  void Collect(int node, std::vector<bool>* seen) const;

  std::vector<Node> nodes_;
  uint64_t steps_ = 0;
  std::optional<uint64_t> crash_at_;
  bool crashed_ = false;
  uint64_t generation_ = 0;  // bumped by a power loss: older files are dead
  std::vector<std::string> unreadable_;
};

}  // namespace swarmproof::test_support

#endif  // SWARMPROOF_TESTS_SUPPORT_FAULT_INJECTING_FILE_SYSTEM_H_
