#include "audit/alphabet.h"

#include <unordered_set>

#include <nlohmann/json.hpp>

#include "mission/mission.h"

namespace swarmproof {
namespace {

using nlohmann::json;

// Drops repeats, keeping each item's first place.
void Dedupe(std::vector<std::string>* list) {
  std::unordered_set<std::string> seen;
  std::erase_if(*list, [&seen](const std::string& item) { return !seen.insert(item).second; });
}

void AddGrid(std::vector<std::string>* sensors, const std::string& format, int width, int height) {
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) sensors->push_back(FormatCellReading(format, x, y));
  }
}

Result<std::vector<std::string>> StringList(const json& j, const std::string& key) {
  if (!j.is_array()) return Error{"\"" + key + "\" must be an array of strings"};
  std::vector<std::string> out;
  for (const json& item : j) {
    if (!item.is_string()) return Error{"\"" + key + "\" must be an array of strings"};
    out.push_back(item.get<std::string>());
  }
  return out;
}

// A grid of this many cells is an alphabet, not a typo of a large number;
// past it the file is refused rather than held in memory.
constexpr long long kMaxGridCells = 1LL << 20;

}  // namespace

const std::vector<std::string>& CommonActionNames() {
  static const std::vector<std::string> names = {
      "carry to target", "stop",  "push",  "pull",  "lift", "place", "pick up", "put down",
      "carry",           "drop",  "take",  "release", "move", "go",   "wait",    "deliver"};
  return names;
}

CandidateAlphabet DefaultAlphabet(std::span<const std::string> robot_actions, const std::string& cell_format,
                                  int width, int height) {
  CandidateAlphabet a;
  a.sensors = PaperColours();
  AddGrid(&a.sensors, cell_format, width, height);
  a.actions = CommonActionNames();
  a.actions.insert(a.actions.end(), robot_actions.begin(), robot_actions.end());
  Dedupe(&a.sensors);
  Dedupe(&a.actions);
  return a;
}

Result<CandidateAlphabet> ParseAlphabet(std::string_view json_text) {
  json j;
  try {
    j = json::parse(json_text.begin(), json_text.end());
  } catch (const json::exception& e) {  // parse_error, or out_of_range for 1e400
    std::string what = e.what();
    if (auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    return Error{"not valid JSON: " + what};
  }
  if (!j.is_object()) return Error{"an alphabet must be a JSON object"};
  for (const auto& [key, value] : j.items()) {
    if (key != "sensors" && key != "actions" && key != "grid") {
      return Error{"unknown field \"" + key + "\" in the alphabet (known: sensors, grid, actions)"};
    }
  }
  CandidateAlphabet a;
  if (j.contains("sensors")) {
    auto s = StringList(j["sensors"], "sensors");
    if (!s.ok()) return s.failure();
    a.sensors = std::move(s).value();
  }
  if (j.contains("grid")) {
    const json& g = j["grid"];
    if (!g.is_object()) return Error{"\"grid\" must be an object {\"width\", \"height\", \"format\"}"};
    for (const auto& [key, value] : g.items()) {
      if (key != "width" && key != "height" && key != "format") return Error{"unknown field \"" + key + "\" in \"grid\""};
    }
    if (!g.contains("width") || !g["width"].is_number_integer() || !g.contains("height") ||
        !g["height"].is_number_integer()) {
      return Error{"\"grid\" needs integer \"width\" and \"height\""};
    }
    // Read as doubles first: a huge unsigned value must not wrap, nor w * h overflow.
    const double wd = g["width"].get<double>(), hd = g["height"].get<double>();
    if (wd < 1 || hd < 1 || wd * hd > static_cast<double>(kMaxGridCells)) {
      return Error{"\"grid\" must be at least 1 x 1 and at most " + std::to_string(kMaxGridCells) + " cells"};
    }
    std::string format = "({x},{y})";
    if (g.contains("format")) {
      if (!g["format"].is_string()) return Error{"\"format\" in \"grid\" must be a string"};
      format = g["format"].get<std::string>();
    }
    AddGrid(&a.sensors, format, static_cast<int>(wd), static_cast<int>(hd));
  }
  if (!j.contains("actions")) return Error{"the alphabet lacks \"actions\""};
  auto actions = StringList(j["actions"], "actions");
  if (!actions.ok()) return actions.failure();
  a.actions = std::move(actions).value();
  Dedupe(&a.actions);
  Dedupe(&a.sensors);
  if (a.sensors.empty()) return Error{"the alphabet has no sensor readings (give \"sensors\" or \"grid\")"};
  if (a.actions.empty()) return Error{"the alphabet has no actions"};
  return a;
}

}  // namespace swarmproof
