#include "platform/dds/topics.h"

namespace swarmproof::dds {

std::string CellPartition(int64_t x, int64_t y) { return "cell." + std::to_string(x) + "." + std::to_string(y); }

std::vector<std::string> NeighbourhoodPartitions(int64_t x, int64_t y) {
  std::vector<std::string> cells;
  cells.reserve(9);
  cells.push_back(CellPartition(x, y));
  for (int64_t dy = -1; dy <= 1; ++dy) {
    for (int64_t dx = -1; dx <= 1; ++dx) {
      if (dx != 0 || dy != 0) cells.push_back(CellPartition(x + dx, y + dy));
    }
  }
  return cells;
}

std::string RobotPartition(RobotId robot) { return "robot." + std::to_string(robot); }

std::string AskerPartition(uint64_t serial) { return "chunks." + std::to_string(serial); }

std::vector<std::string> WriterPartitions(PartitionRule rule, const Place& place) {
  switch (rule) {
    case PartitionRule::kCell: return {CellPartition(place.cell_x, place.cell_y)};
    case PartitionRule::kPeers: return {kPeersPartition};
    case PartitionRule::kRobot: return {RobotPartition(place.robot)};
    case PartitionRule::kMission: return {kMissionPartition};
    case PartitionRule::kStatus: return {kStatusPartition};
    case PartitionRule::kAsker: return {AskerPartition(place.serial)};
  }
  return {};
}

std::vector<std::string> ReaderPartitions(PartitionRule rule, const Place& place) {
  if (rule == PartitionRule::kCell) return NeighbourhoodPartitions(place.cell_x, place.cell_y);
  // Every other rule is symmetric: both sides in the same one partition.
  return WriterPartitions(rule, place);
}

std::string_view PartitionRuleName(PartitionRule rule) {
  switch (rule) {
    case PartitionRule::kCell: return "cell";
    case PartitionRule::kPeers: return "peers";
    case PartitionRule::kRobot: return "robot";
    case PartitionRule::kMission: return "mission";
    case PartitionRule::kStatus: return "status";
    case PartitionRule::kAsker: return "asker";
  }
  return "?";
}

}  // namespace swarmproof::dds
