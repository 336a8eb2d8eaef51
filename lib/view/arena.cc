#include "view/arena.h"

#include <string>
#include <utility>

namespace swarmproof::view {

void LabelArena(const Mission& mission, ArenaInfo* arena) {
  arena->labels.clear();
  for (const Operation& op : mission.operations) arena->labels.push_back(op.sensor + " -> " + op.action);
  if (mission.kind == MissionKind::kForaging) {
    for (size_t k = 0; k < arena->tasks.size() && k < mission.colours.size(); ++k) {
      arena->tasks[k].label = mission.colours[k];
    }
  }
  arena->walls.clear();
  if (mission.kind == MissionKind::kMaze) {
    for (size_t k = 0; k < mission.wall_order.size(); ++k) {
      arena->walls.push_back({mission.wall_order[k].x, mission.wall_order[k].y, k});
    }
  }
}

ArenaInfo MakeArena(const Mission* mission, bool maze, const std::vector<TaskCell>& task_cells) {
  ArenaInfo a;
  a.maze = maze;
  for (const TaskCell& c : task_cells) a.tasks.push_back({c.x, c.y, ""});
  if (mission != nullptr) LabelArena(*mission, &a);
  return a;
}

ArenaInfo WithoutSecrets(ArenaInfo arena) {
  arena.labels.clear();
  arena.walls.clear();
  for (auto& t : arena.tasks) t.label.clear();
  return arena;
}

}  // namespace swarmproof::view
