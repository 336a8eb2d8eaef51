#include "tests/outsider/outsider.h"

#include <nlohmann/json.hpp>

namespace swarmproof::outsider {

std::vector<std::string> EveryPartition(dds::PartitionRule rule, const Target& target) {
  switch (rule) {
    case dds::PartitionRule::kCell: {
      // The arena is 2.5 m; the daemons' cells are at least 0.5 m, so cells
      // -2..7 cover it and a margin on every side (robots near an edge
      // listen one cell beyond it).
      std::vector<std::string> cells;
      for (int64_t x = -2; x <= 7; ++x) {
        for (int64_t y = -2; y <= 7; ++y) cells.push_back(dds::CellPartition(x, y));
      }
      return cells;
    }
    case dds::PartitionRule::kRobot: {
      std::vector<std::string> robots;
      for (uint32_t r = 1; r <= target.robots; ++r) robots.push_back(dds::RobotPartition(r));
      return robots;
    }
    case dds::PartitionRule::kPeers:
      return {dds::kPeersPartition};
    case dds::PartitionRule::kMission:
      return {dds::kMissionPartition};
    case dds::PartitionRule::kStatus:
      return {dds::kStatusPartition};
    case dds::PartitionRule::kAsker: {
      // Robots' serials are their ids (`swarmctl run` enrolls them so).
      std::vector<std::string> askers;
      for (uint64_t r = 1; r <= target.robots; ++r) askers.push_back(dds::AskerPartition(r));
      return askers;
    }
  }
  return {};
}

void Tally::Count(const std::string& kind, const Status& s) {
  if (s.ok()) {
    ++written_[kind];
  } else {
    ++failed_[kind];
    last_error_ = s.error();
  }
}

uint64_t Tally::total() const {
  uint64_t t = 0;
  for (const auto& [kind, n] : written_) t += n;
  return t;
}

std::string Tally::Json(const std::string& attack, double seconds) const {
  nlohmann::json j;
  j["attack"] = attack;
  j["seconds"] = seconds;
  j["written"] = written_;
  j["written_total"] = total();
  j["failed"] = failed_;
  if (!last_error_.empty()) j["last_error"] = last_error_;
  for (const auto& [key, value] : notes_) j[key] = value;
  return j.dump();
}

std::vector<uint8_t> Noise::Bytes(size_t n) {
  std::vector<uint8_t> b(n);
  for (auto& x : b) x = static_cast<uint8_t>(rng_());
  return b;
}

uint64_t NowUnixMs() {
  return static_cast<uint64_t>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::system_clock::now().time_since_epoch())
          .count());
}

}  // namespace swarmproof::outsider
