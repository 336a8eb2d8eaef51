#include "audit/input_space.h"

#include <algorithm>
#include <cmath>

#include "mission/mission_token.h"

namespace swarmproof {
namespace {

bool Contains(const std::vector<std::string>& list, const std::string& item) {
  return std::find(list.begin(), list.end(), item) != list.end();
}

}  // namespace

bool HasTokens(const Mission& mission) { return mission.kind == MissionKind::kForaging && !mission.tokens.empty(); }

OperationInputSpace InputSpaceOf(const Mission& mission, size_t index, const CandidateAlphabet& alphabet) {
  const Operation& op = mission.operations[index];
  OperationInputSpace s;
  s.token = HasTokens(mission);
  s.log2_candidates = std::log2(static_cast<double>(alphabet.sensors.size())) +
                      std::log2(static_cast<double>(alphabet.actions.size())) + (s.token ? kMissionTokenBits : 0);
  // A token reading is "COLOUR#TOKEN": the part a search enumerates
  // separately from the alphabet is the token.
  const std::string base = s.token ? op.sensor.substr(0, op.sensor.size() - kMissionTokenChars - 1) : op.sensor;
  s.in_alphabet = !op.location && Contains(alphabet.sensors, base) && Contains(alphabet.actions, op.action);
  return s;
}

}  // namespace swarmproof
