// CandidateAlphabet: the inputs an attacker who holds a captured robot's tree
// tries, in the order tried: sensor readings and action names.
//
// The default alphabet is built only from what the attacker gets with the
// robot itself, never from the mission: the colours its camera tells apart
// (the paper's eight), every cell of the arena's grid as its controller reads
// cells (the format is part of the robot's configuration), the actions the
// robot is configured to perform (swarmd --actions), and common action names.
// Kerckhoffs' principle: the system's formats are public, only the mission's
// choices within them are secret.
//
// Invariants (after DefaultAlphabet or ParseAlphabet): sensors and actions
// are non-empty and hold no repeats (the first occurrence keeps its place).
#ifndef SWARMPROOF_AUDIT_ALPHABET_H_
#define SWARMPROOF_AUDIT_ALPHABET_H_

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "util/result.h"

namespace swarmproof {

struct CandidateAlphabet {
  std::vector<std::string> sensors;
  std::vector<std::string> actions;
};

// Action names a robot of this kind may well be built for; the paper's two
// missions use "carry to target" and "stop".
const std::vector<std::string>& CommonActionNames();

// The paper's colours, then the cells of a width x height grid read in
// `cell_format` ({x}, {y}, as FormatCellReading), row by row from (0,0);
// actions: CommonActionNames() then robot_actions.
// REQUIRES: width >= 1, height >= 1
CandidateAlphabet DefaultAlphabet(std::span<const std::string> robot_actions, const std::string& cell_format,
                                  int width, int height);

// An alphabet file: a JSON object with "sensors" (strings), optional "grid"
// ({"width": W, "height": H, "format": F (default "({x},{y})")}, whose cells
// are appended to the sensors) and "actions" (strings). Sensors (from either)
// and actions must not be empty. Errors are one line, without the file name.
Result<CandidateAlphabet> ParseAlphabet(std::string_view json_text);

}  // namespace swarmproof

#endif  // SWARMPROOF_AUDIT_ALPHABET_H_
