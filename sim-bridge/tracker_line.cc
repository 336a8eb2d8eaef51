#include "sim-bridge/tracker_line.h"

#include <cmath>
#include <limits>

#include <nlohmann/json.hpp>

namespace swarmproof::bridge {
namespace {

using nlohmann::json;

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

std::string_view Trim(std::string_view s) {
  while (!s.empty() && IsSpace(s.front())) s.remove_prefix(1);
  while (!s.empty() && IsSpace(s.back())) s.remove_suffix(1);
  return s;
}

// A finite number member, or why not.
Result<double> Number(const json& object, const char* name) {
  const auto it = object.find(name);
  if (it == object.end()) return Error{std::string("missing \"") + name + "\""};
  // is_number() first: get<double>() on anything else would throw.
  if (!it->is_number()) return Error{std::string("\"") + name + "\" is not a number"};
  const double v = it->get<double>();
  if (!std::isfinite(v)) return Error{std::string("\"") + name + "\" is not finite"};
  return v;
}

}  // namespace

Result<TrackerPose> ParseTrackerLine(std::string_view line) {
  if (line.size() > kMaxTrackerLineBytes) {
    return Error{"line of " + std::to_string(line.size()) + " bytes, above " + std::to_string(kMaxTrackerLineBytes)};
  }
  line = Trim(line);
  if (line.empty()) return Error{"empty line"};
  // allow_exceptions = false: a parse error gives a "discarded" value instead
  // of throwing, whatever the bytes (invalid UTF-8 included).
  const json j = json::parse(line.begin(), line.end(), /*cb=*/nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) return Error{"not JSON"};
  if (!j.is_object()) return Error{"not a JSON object"};

  TrackerPose pose;
  if (const auto version = j.find("version"); version != j.end()) {
    // An integer, like robot: "1" or 1.0 is a sender that did not read the
    // specification, and its other members are not to be trusted either.
    if (!version->is_number_integer()) return Error{"\"version\" is not an integer"};
    if (!version->is_number_unsigned() || version->get<uint64_t>() != kTrackerProtocolVersion) {
      return Error{"\"version\" " + version->dump() + " is not supported (this bridge speaks version " +
                   std::to_string(kTrackerProtocolVersion) + ")"};
    }
    pose.versioned = true;
  }
  const auto robot = j.find("robot");
  if (robot == j.end()) return Error{"missing \"robot\""};
  // Integers only: 1.0 or 1e0 is a float in JSON and a likely unit mix-up.
  if (robot->is_number_unsigned()) {
    const uint64_t id = robot->get<uint64_t>();
    if (id == 0 || id > std::numeric_limits<RobotId>::max()) {
      return Error{"\"robot\" " + std::to_string(id) + " is not a robot id"};
    }
    pose.robot = static_cast<RobotId>(id);
  } else if (robot->is_number_integer()) {
    // A signed integer that is not unsigned: negative.
    return Error{"\"robot\" is negative"};
  } else {
    return Error{"\"robot\" is not an integer"};
  }
  for (auto [field, out] : {std::pair{"x", &pose.x}, {"y", &pose.y}, {"theta", &pose.theta}, {"t", &pose.t_ms}}) {
    Result<double> v = Number(j, field);
    if (!v.ok()) return v.failure();
    *out = *v;
  }
  if (pose.t_ms < 0) return Error{"\"t\" is negative"};
  return pose;
}

Result<TrackerPose> ParseTrackerLine(std::string_view line, const TrackerBounds& bounds) {
  Result<TrackerPose> pose = ParseTrackerLine(line);
  if (!pose.ok()) return pose;
  if (pose->robot > bounds.robots) {
    return Error{"unknown robot " + std::to_string(pose->robot) + " (robots are 1.." + std::to_string(bounds.robots) +
                 ")"};
  }
  // World::SetPose's own condition, so that a pose that parses always sets.
  const double lo = bounds.radius_m;
  const double hi = bounds.side_m - bounds.radius_m;
  if (pose->x < lo || pose->x > hi || pose->y < lo || pose->y > hi) {
    return Error{"robot " + std::to_string(pose->robot) + " at (" + std::to_string(pose->x) + ", " +
                 std::to_string(pose->y) + ") is in a wall"};
  }
  return pose;
}

std::vector<std::string_view> SplitLines(std::string_view datagram) {
  std::vector<std::string_view> lines;
  while (!datagram.empty()) {
    const size_t nl = datagram.find('\n');
    const std::string_view line = datagram.substr(0, nl);
    if (!Trim(line).empty()) lines.push_back(line);
    if (nl == std::string_view::npos) break;
    datagram.remove_prefix(nl + 1);
  }
  return lines;
}

std::string_view ActionName(WorldAction action) {
  switch (action) {
    case WorldAction::kNone: return "none";
    case WorldAction::kTake: return "take";
    case WorldAction::kRelease: return "release";
    case WorldAction::kDrop: return "drop";
    case WorldAction::kStop: return "stop";
  }
  return "none";
}

std::string FormatCommandLine(const dds::MotionCommand& c) {
  // ordered_json keeps the documented key order, for people reading logs.
  nlohmann::ordered_json j;
  j["version"] = kTrackerProtocolVersion;
  j["robot"] = c.robot;
  j["tick"] = c.tick;
  j["v"] = c.v;
  j["omega"] = c.omega;
  j["action"] = ActionName(c.action);
  j["colour"] = c.colour;
  j["x"] = c.point.x;
  j["y"] = c.point.y;
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace swarmproof::bridge
