#include "tests/support/fault_injecting_file_system.h"

#include <algorithm>
#include <cassert>

namespace swarmproof::test_support {

class FaultInjectingFileSystem::File final : public WritableFile {
 public:
  File(FaultInjectingFileSystem* fs, int node, std::string path)
      : fs_(fs), node_(node), path_(std::move(path)), generation_(fs->generation_) {}

  Status Append(std::span<const uint8_t> bytes) override {
    if (Status s = Usable("write"); !s.ok()) return s;
    if (Status s = fs_->Step(); !s.ok()) return s;
    fs_->nodes_[node_].data.append(bytes.begin(), bytes.end());
    return OkStatus();
  }

  Status Sync() override {
    if (Status s = Usable("fsync"); !s.ok()) return s;
    if (Status s = fs_->Step(); !s.ok()) return s;
    fs_->nodes_[node_].synced = fs_->nodes_[node_].data;
    return OkStatus();
  }

  Status Close() override {
    if (Status s = Usable("close"); !s.ok()) return s;
    closed_ = true;
    return OkStatus();
  }

 private:
  Status Usable(const char* what) const {
    if (fs_->crashed_) return fs_->Dead();
    if (closed_ || generation_ != fs_->generation_) {
      return Error::IoError("cannot " + std::string(what) + " " + path_ + ": closed (or from before a power loss)");
    }
    return OkStatus();
  }

  FaultInjectingFileSystem* fs_;
  int node_;
  std::string path_;
  uint64_t generation_;
  bool closed_ = false;
};

FaultInjectingFileSystem::FaultInjectingFileSystem() {
  nodes_.emplace_back();
  nodes_[0].is_dir = true;
}

std::vector<std::string> FaultInjectingFileSystem::Split(const std::string& path) {
  std::vector<std::string> parts;
  size_t at = 0;
  while (at <= path.size()) {
    const size_t slash = std::min(path.find('/', at), path.size());
    std::string part = path.substr(at, slash - at);
    if (!part.empty() && part != ".") parts.push_back(std::move(part));
    at = slash + 1;
  }
  return parts;
}

std::string FaultInjectingFileSystem::Normal(const std::string& path) {
  std::string out;
  for (const std::string& part : Split(path)) out += "/" + part;
  return out.empty() ? "/" : out;
}

int FaultInjectingFileSystem::Find(const std::string& path) const {
  int node = 0;
  for (const std::string& part : Split(path)) {
    if (!nodes_[node].is_dir) return -1;
    const auto it = nodes_[node].entries.find(part);
    if (it == nodes_[node].entries.end()) return -1;
    node = it->second;
  }
  return node;
}

Result<std::pair<int, std::string>> FaultInjectingFileSystem::Parent(const std::string& path) const {
  std::vector<std::string> parts = Split(path);
  if (parts.empty()) return Error::InvalidArgument(path + ": the root has no parent");
  std::string name = std::move(parts.back());
  parts.pop_back();
  std::string dir;
  for (const std::string& part : parts) dir += "/" + part;
  const int node = Find(dir);
  if (node < 0 || !nodes_[node].is_dir) return Error::NotFound(path + ": No such file or directory");
  return std::make_pair(node, std::move(name));
}

Status FaultInjectingFileSystem::Dead() const { return Error::IoError("injected crash: the machine is off"); }

Status FaultInjectingFileSystem::Step() {
  if (crashed_) return Dead();
  if (crash_at_ && steps_ == *crash_at_) {
    crashed_ = true;
    return Dead();
  }
  ++steps_;
  return OkStatus();
}

Result<std::vector<uint8_t>> FaultInjectingFileSystem::ReadFile(const std::string& path, size_t max_bytes) {
  if (crashed_) return Dead().failure();
  const int node = Find(path);
  if (node < 0) return Error::NotFound("cannot open: No such file or directory");
  if (nodes_[node].is_dir) return Error::IoError("cannot read: Is a directory");
  if (std::find(unreadable_.begin(), unreadable_.end(), Normal(path)) != unreadable_.end()) {
    return Error::IoError("cannot read: Input/output error (injected)");
  }
  const std::string& data = nodes_[node].data;
  if (data.size() > max_bytes) return Error::Corruption("larger than " + std::to_string(max_bytes) + " bytes, refused");
  return std::vector<uint8_t>(data.begin(), data.end());
}

Result<std::unique_ptr<WritableFile>> FaultInjectingFileSystem::NewWritableFile(const std::string& path) {
  if (crashed_) return Dead().failure();
  auto parent = Parent(path);
  if (!parent.ok()) return parent.failure().Wrapped("cannot create ");
  auto [dir, name] = *parent;
  const auto it = nodes_[dir].entries.find(name);
  if (it != nodes_[dir].entries.end() && nodes_[it->second].is_dir) {
    return Error::IoError("cannot create " + path + ": Is a directory");
  }
  if (Status s = Step(); !s.ok()) return s.failure();
  int node;
  if (it != nodes_[dir].entries.end()) {
    node = it->second;
    nodes_[node].data.clear();  // O_TRUNC: the synced data stays what it was
  } else {
    node = static_cast<int>(nodes_.size());
    nodes_.emplace_back();
    nodes_[dir].entries[name] = node;
  }
  return std::unique_ptr<WritableFile>(new File(this, node, path));
}

Status FaultInjectingFileSystem::Rename(const std::string& from, const std::string& to) {
  if (crashed_) return Dead();
  const std::string what = "cannot rename " + from + " to " + to;
  auto source = Parent(from);
  auto target = Parent(to);
  if (!source.ok()) return source.failure().Wrapped(what + ": ");
  if (!target.ok()) return target.failure().Wrapped(what + ": ");
  const auto& [from_dir, from_name] = *source;
  const auto& [to_dir, to_name] = *target;
  const auto it = nodes_[from_dir].entries.find(from_name);
  if (it == nodes_[from_dir].entries.end()) return Error::NotFound(what + ": No such file or directory");
  const int node = it->second;
  const auto old = nodes_[to_dir].entries.find(to_name);
  if (old != nodes_[to_dir].entries.end() && nodes_[old->second].is_dir) return Error::IoError(what + ": Is a directory");
  if (Status s = Step(); !s.ok()) return s;
  if (from_dir == to_dir && from_name == to_name) return OkStatus();
  nodes_[to_dir].entries[to_name] = node;
  nodes_[from_dir].entries.erase(from_name);
  return OkStatus();
}

Status FaultInjectingFileSystem::SyncDir(const std::string& dir) {
  if (crashed_) return Dead();
  const int node = Find(dir);
  if (node < 0 || !nodes_[node].is_dir) return Error::NotFound("cannot open the directory " + dir + ": No such file or directory");
  if (Status s = Step(); !s.ok()) return s;
  nodes_[node].synced_entries = nodes_[node].entries;
  return OkStatus();
}

Status FaultInjectingFileSystem::Remove(const std::string& path) {
  if (crashed_) return Dead();
  auto parent = Parent(path);
  if (!parent.ok()) return parent.failure().Wrapped("cannot remove ");
  const auto& [dir, name] = *parent;
  const auto it = nodes_[dir].entries.find(name);
  if (it == nodes_[dir].entries.end()) return Error::NotFound("cannot remove " + path + ": No such file or directory");
  if (nodes_[it->second].is_dir) return Error::IoError("cannot remove " + path + ": Is a directory");
  if (Status s = Step(); !s.ok()) return s;
  nodes_[dir].entries.erase(name);
  return OkStatus();
}

Status FaultInjectingFileSystem::CreateDir(const std::string& path) {
  if (crashed_) return Dead();
  auto parent = Parent(path);
  if (!parent.ok()) return parent.failure().Wrapped("cannot create the directory ");
  const auto& [dir, name] = *parent;
  const auto it = nodes_[dir].entries.find(name);
  if (it != nodes_[dir].entries.end()) {
    if (nodes_[it->second].is_dir) return OkStatus();
    return Error::IoError("cannot create the directory " + path + ": it exists and is not a directory");
  }
  if (Status s = Step(); !s.ok()) return s;
  const int node = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  nodes_[node].is_dir = true;
  nodes_[dir].entries[name] = node;
  return OkStatus();
}

Result<bool> FaultInjectingFileSystem::Exists(const std::string& path) {
  if (crashed_) return Dead().failure();
  return Find(path) >= 0;
}

std::vector<std::string> FaultInjectingFileSystem::List(const std::string& dir) const {
  std::vector<std::string> names;
  const int node = Find(dir);
  if (node < 0 || !nodes_[node].is_dir) return names;
  for (const auto& [name, child] : nodes_[node].entries) names.push_back(name);
  return names;
}

void FaultInjectingFileSystem::Collect(int node, std::vector<bool>* seen) const {
  if ((*seen)[node]) return;
  (*seen)[node] = true;
  // Both what is there now and what is durable: either may come back.
  for (const auto* entries : {&nodes_[node].entries, &nodes_[node].synced_entries}) {
    for (const auto& [name, child] : *entries) Collect(child, seen);
  }
}

std::vector<FaultInjectingFileSystem::Volatile> FaultInjectingFileSystem::Pending() const {
  std::vector<bool> seen(nodes_.size(), false);
  Collect(0, &seen);
  std::vector<Volatile> out;
  for (int n = 0; n < static_cast<int>(nodes_.size()); ++n) {
    if (!seen[n]) continue;
    const Node& node = nodes_[n];
    if (!node.is_dir) {
      if (node.data != node.synced) out.push_back({n, "", node.data.size() > 1 ? 3 : 2});
      continue;
    }
    std::vector<std::string> names;
    for (const auto* entries : {&node.entries, &node.synced_entries}) {
      for (const auto& [name, child] : *entries) names.push_back(name);
    }
    std::sort(names.begin(), names.end());
    names.erase(std::unique(names.begin(), names.end()), names.end());
    for (const std::string& name : names) {
      const auto now = node.entries.find(name);
      const auto durable = node.synced_entries.find(name);
      const bool same = (now == node.entries.end()) == (durable == node.synced_entries.end()) &&
                        (now == node.entries.end() || now->second == durable->second);
      if (!same) out.push_back({n, name, 2});
    }
  }
  return out;
}

uint64_t FaultInjectingFileSystem::PowerLossOutcomes() const {
  uint64_t n = 1;
  for (const Volatile& v : Pending()) {
    n *= static_cast<uint64_t>(v.choices);
    assert(n < (uint64_t{1} << 32) && "too many volatile changes to enumerate");
  }
  return n;
}

std::string FaultInjectingFileSystem::DescribeOutcome(uint64_t outcome) const {
  std::string out;
  for (const Volatile& v : Pending()) {
    const uint64_t choice = outcome % static_cast<uint64_t>(v.choices);
    outcome /= static_cast<uint64_t>(v.choices);
    if (!out.empty()) out += ", ";
    if (v.name.empty()) {
      out += "data of node " + std::to_string(v.node) + (choice == 0 ? " kept" : choice == 1 ? " lost" : " torn");
    } else {
      out += "entry " + v.name + " of directory node " + std::to_string(v.node) + (choice == 0 ? " kept" : " lost");
    }
  }
  return out.empty() ? "nothing was volatile" : out;
}

void FaultInjectingFileSystem::PowerLoss(uint64_t outcome) {
  assert(outcome < PowerLossOutcomes());
  for (const Volatile& v : Pending()) {
    const uint64_t choice = outcome % static_cast<uint64_t>(v.choices);
    outcome /= static_cast<uint64_t>(v.choices);
    Node& node = nodes_[v.node];
    if (v.name.empty()) {
      if (choice == 1) node.data = node.synced;
      if (choice == 2) node.data.resize(node.data.size() / 2);
    } else if (choice == 1) {
      const auto durable = node.synced_entries.find(v.name);
      if (durable == node.synced_entries.end()) node.entries.erase(v.name);
      else node.entries[v.name] = durable->second;
    }
  }
  crashed_ = false;
  crash_at_.reset();
  ++generation_;
  Settle();
}

void FaultInjectingFileSystem::Settle() {
  for (Node& node : nodes_) {
    node.synced = node.data;
    node.synced_entries = node.entries;
  }
  steps_ = 0;
}

}  // namespace swarmproof::test_support
