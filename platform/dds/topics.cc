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

}  // namespace swarmproof::dds
