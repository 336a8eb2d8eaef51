// The arena a view draws, from what the operator holds: the grid always; the
// tasks' cells when the world's layout is known (the simulator's, for a run's
// seed, or a record's); the labels and the maze's planned walls only from the
// plaintext mission, which is the secret the swarm protects.
#ifndef SWARMPROOF_VIEW_ARENA_H_
#define SWARMPROOF_VIEW_ARENA_H_

#include <vector>

#include "mission/mission.h"
#include "view/view_model.h"

namespace swarmproof::view {

struct TaskCell {
  int x = 0;
  int y = 0;
};

// `task_cells`: task k's cell, in the world's order (task k shows colour k of
// a foraging mission). `mission` null: no label, no planned wall.
ArenaInfo MakeArena(const Mission* mission, bool maze, const std::vector<TaskCell>& task_cells);

// Adds what the plaintext mission tells to an arena read from a record:
// labels of the tasks (in order) and of the operations, the maze's walls.
void LabelArena(const Mission& mission, ArenaInfo* arena);

// The same arena with every secret taken out (labels, planned walls): what a
// record keeps and what a view without --mission shows.
ArenaInfo WithoutSecrets(ArenaInfo arena);

}  // namespace swarmproof::view

#endif  // SWARMPROOF_VIEW_ARENA_H_
