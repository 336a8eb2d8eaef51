// Mission: the operator's plain-text description of a sequential mission, and
// its parser. Only the operator's tools read a Mission; robots receive the
// encoded MissionTree, which holds hashes only.
//
// A mission file is a JSON object with optional "name", "scheme" ("rfc9162",
// the default, or "paper"), "hash" ("sha256", the default, "sha3-256",
// "sha512"), and exactly one of:
//   "operations": [{"sensor": S, "action": A, "location": L (optional)}, ...]
//   "foraging":   {"colours": [C, ...], "action": A (default "carry to target"),
//                  "tokens": [T, ...] (optional, one per colour)}
//   "maze":       {"matrix": [ROW, ...], "order": [[x, y], ...],
//                  "action": A (default "stop"), "sensor": F (default "({x},{y})")}
// A maze ROW is a string over 0 (empty), 1 (wall), @ (entrance), * (exit),
// spaces ignored, top row first. Cell (x, y) has x the column from the left
// and y the row from the bottom, both from 0, as arena coordinates. "order"
// lists every wall cell exactly once, in the order the walls are to be built.
// With "tokens" (see mission_token.h), task k shows colour k and token k, and
// operation k's sensor reading is "C#T"; every token must be a distinct
// canonical 128-bit token, and colours then may not hold '#'. A mission
// without tokens encodes exactly as before they existed.
// Unknown or repeated fields are errors, so a typo cannot silently change a
// mission.
#ifndef SWARMPROOF_MISSION_MISSION_H_
#define SWARMPROOF_MISSION_MISSION_H_

#include <string>
#include <string_view>
#include <vector>

#include "crypto/hasher.h"
#include "merkle/tree_hasher.h"
#include "mission/operation.h"
#include "util/result.h"

namespace swarmproof {

enum class MissionKind { kGeneric, kForaging, kMaze };

struct MazeCell {
  int x = 0;
  int y = 0;
  friend bool operator==(const MazeCell&, const MazeCell&) = default;
};

struct Mission {
  std::string name;
  TreeScheme scheme = TreeScheme::kRfc9162;
  HashAlgorithm hash = HashAlgorithm::kSha256;
  MissionKind kind = MissionKind::kGeneric;
  std::vector<Operation> operations;

  // Set for kForaging: what task k shows, in mission order, which is also
  // operation k's sensor reading: the colour, or "COLOUR#TOKEN" when the
  // mission has tokens. The world shows exactly these labels at the tasks.
  std::vector<std::string> colours;
  // Set for kForaging with tokens: token k, shown at task k. Empty otherwise.
  std::vector<std::string> tokens;
  // Set for kMaze: the matrix rows (top first, spaces removed) and wall order.
  std::vector<std::string> maze_rows;
  std::vector<MazeCell> wall_order;
  // Set for kMaze: the format cells are read in ("sensor", with {x}, {y}).
  std::string cell_reading;
};

// Parses a mission file's text. Errors are one line, without the file name
// (the caller adds it).
Result<Mission> ParseMission(std::string_view json_text);

// The sensor reading of maze cell (x, y): `format` with {x} and {y} replaced,
// e.g. "({x},{y})" gives "(3,4)". Missions and maze controllers share it, so
// what a robot reads is what the operator encoded.
std::string FormatCellReading(const std::string& format, int x, int y);

// The maze mission `maze` with only its first `walls` walls in build order:
// the rest of its matrix left empty, its wall order and operations cut to
// the first `walls`. What an operator extends, wall by wall, into `maze`.
// REQUIRES: maze.kind == kMaze, 1 <= walls <= maze.wall_order.size()
Mission MazePrefix(const Mission& maze, size_t walls);

// The colours of the paper's foraging missions, in order (Supplementary S3).
const std::vector<std::string>& PaperColours();

// The paper's foraging mission of length n, named "foraging-N": what the file
// {"foraging": {"colours": [the first n of PaperColours()]}} parses to.
// REQUIRES: 1 <= n <= PaperColours().size()
Mission PaperForagingMission(size_t n);

}  // namespace swarmproof

#endif  // SWARMPROOF_MISSION_MISSION_H_
