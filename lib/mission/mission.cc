#include "mission/mission.h"

#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "mission/mission_token.h"
#include "mission/strict_json.h"

namespace swarmproof {
namespace {

using nlohmann::json;

Status CheckKnownFields(const json& obj, std::string_view where, std::initializer_list<std::string_view> known) {
  for (const auto& [key, value] : obj.items()) {
    bool found = false;
    for (auto k : known) found = found || key == k;
    if (!found) return Error::InvalidArgument("unknown field \"" + key + "\" in " + std::string(where));
  }
  return OkStatus();
}

Result<std::string> GetString(const json& obj, const std::string& key, std::string_view where) {
  const auto it = obj.find(key);
  if (it == obj.end()) return Error::InvalidArgument(std::string(where) + " lacks \"" + key + "\"");
  if (!it->is_string()) return Error::InvalidArgument("\"" + key + "\" in " + std::string(where) + " must be a string");
  return it->get<std::string>();
}

Result<std::string> GetStringOr(const json& obj, const std::string& key, std::string_view where, std::string fallback) {
  if (!obj.contains(key)) return fallback;
  return GetString(obj, key, where);
}

Status ParseOperations(const json& ops, Mission* m) {
  if (!ops.is_array()) return Error::InvalidArgument("\"operations\" must be an array");
  for (size_t i = 0; i < ops.size(); ++i) {
    const json& o = ops[i];
    const std::string where = "operation " + std::to_string(i);
    if (!o.is_object()) return Error::InvalidArgument(where + " must be an object");
    if (auto s = CheckKnownFields(o, where, {"sensor", "action", "location"}); !s.ok()) return s;
    Operation op;
    auto sensor = GetString(o, "sensor", where);
    if (!sensor.ok()) return Error::InvalidArgument(sensor.error());
    auto action = GetString(o, "action", where);
    if (!action.ok()) return Error::InvalidArgument(action.error());
    op.sensor = *sensor;
    op.action = *action;
    if (o.contains("location")) {
      auto loc = GetString(o, "location", where);
      if (!loc.ok()) return Error::InvalidArgument(loc.error());
      op.location = *loc;
    }
    m->operations.push_back(std::move(op));
  }
  return OkStatus();
}

// One canonical token per colour, all distinct: a repeated token would mean
// a broken generator, and a colour holding the separator would make a
// reading ambiguous.
Result<std::vector<std::string>> ParseTokens(const json& tokens, const json& colours) {
  if (!tokens.is_array()) {
    return Error::InvalidArgument("\"tokens\" must be a list of tokens, one per colour (swarmctl mission tokens writes them)");
  }
  if (tokens.size() != colours.size()) {
    return Error::InvalidArgument("\"tokens\" has " + std::to_string(tokens.size()) + " entries for " + std::to_string(colours.size()) +
                                  " colours");
  }
  std::vector<std::string> out;
  std::set<std::string> seen;
  for (size_t k = 0; k < tokens.size(); ++k) {
    const std::string where = "token " + std::to_string(k);
    if (!tokens[k].is_string()) return Error::InvalidArgument(where + " must be a string");
    const std::string& t = tokens[k].get_ref<const std::string&>();
    if (!DecodeMissionToken(t)) {
      return Error::InvalidArgument(where + " \"" + t + "\" is not a 128-bit token (" + std::to_string(kMissionTokenChars) +
                                    " base64url characters)");
    }
    if (!seen.insert(t).second) return Error::InvalidArgument(where + " repeats an earlier token");
    const std::string& colour = colours[k].get_ref<const std::string&>();
    if (colour.find(kTokenSeparator) != std::string::npos) {
      return Error::InvalidArgument("colour \"" + colour + "\" holds '" + std::string(1, kTokenSeparator) +
                                    "', which separates colour and token");
    }
    out.push_back(t);
  }
  return out;
}

Status ParseForaging(const json& f, Mission* m) {
  if (!f.is_object()) return Error::InvalidArgument("\"foraging\" must be an object");
  if (auto s = CheckKnownFields(f, "\"foraging\"", {"colours", "colors", "action", "tokens"}); !s.ok()) return s;
  if (f.contains("colours") && f.contains("colors")) return Error::InvalidArgument("\"foraging\" has both \"colours\" and \"colors\"");
  const std::string key = f.contains("colors") ? "colors" : "colours";
  if (!f.contains(key)) return Error::InvalidArgument("\"foraging\" lacks \"colours\"");
  const json& colours = f[key];
  if (!colours.is_array()) return Error::InvalidArgument("\"" + key + "\" must be an array of strings");
  auto action = GetStringOr(f, "action", "\"foraging\"", "carry to target");
  if (!action.ok()) return Error::InvalidArgument(action.error());
  for (const json& c : colours) {
    if (!c.is_string()) return Error::InvalidArgument("\"" + key + "\" must be an array of strings");
  }
  if (f.contains("tokens")) {
    auto tokens = ParseTokens(f["tokens"], colours);
    if (!tokens.ok()) return Error::InvalidArgument(tokens.error());
    m->tokens = std::move(tokens).value();
  }
  for (size_t k = 0; k < colours.size(); ++k) {
    const std::string& colour = colours[k].get_ref<const std::string&>();
    std::string reading = m->tokens.empty() ? colour : TokenReading(colour, m->tokens[k]);
    m->colours.push_back(reading);
    m->operations.push_back(Operation{std::move(reading), *action, std::nullopt});
  }
  m->kind = MissionKind::kForaging;
  return OkStatus();
}

Result<std::string> ParseMazeRow(const json& row, size_t r) {
  std::string out;
  const std::string where = "maze row " + std::to_string(r);
  auto add = [&](char c) -> Status {
    if (c == ' ' || c == '\t' || c == ',') return OkStatus();
    if (c != '0' && c != '1' && c != '@' && c != '*') {
      return Error::InvalidArgument(where + " has '" + std::string(1, c) + "': cells are 0 (empty), 1 (wall), @ (entrance), * (exit)");
    }
    out.push_back(c);
    return OkStatus();
  };
  if (row.is_string()) {
    for (char c : row.get<std::string>()) {
      if (auto s = add(c); !s.ok()) return Error::InvalidArgument(s.error());
    }
  } else if (row.is_array()) {
    for (const json& cell : row) {
      std::string text;
      if (cell.is_string()) text = cell.get<std::string>();
      else if (cell.is_number_integer()) text = std::to_string(cell.get<long long>());
      else return Error::InvalidArgument(where + " holds something that is not a cell");
      if (text.size() != 1) return Error::InvalidArgument(where + " has cell \"" + text + "\": cells are 0, 1, @ or *");
      if (auto s = add(text[0]); !s.ok()) return Error::InvalidArgument(s.error());
    }
  } else {
    return Error::InvalidArgument(where + " must be a string or an array");
  }
  return out;
}

Status ParseMaze(const json& mz, Mission* m) {
  if (!mz.is_object()) return Error::InvalidArgument("\"maze\" must be an object");
  if (auto s = CheckKnownFields(mz, "\"maze\"", {"matrix", "order", "action", "sensor"}); !s.ok()) return s;
  if (!mz.contains("matrix") || !mz["matrix"].is_array() || mz["matrix"].empty()) {
    return Error::InvalidArgument("\"maze\" needs \"matrix\", a non-empty array of rows");
  }
  for (size_t r = 0; r < mz["matrix"].size(); ++r) {
    auto row = ParseMazeRow(mz["matrix"][r], r);
    if (!row.ok()) return Error::InvalidArgument(row.error());
    if (row->empty()) return Error::InvalidArgument("maze row " + std::to_string(r) + " is empty");
    if (!m->maze_rows.empty() && row->size() != m->maze_rows[0].size()) {
      return Error::InvalidArgument("maze row " + std::to_string(r) + " has " + std::to_string(row->size()) + " cells, row 0 has " +
                                    std::to_string(m->maze_rows[0].size()));
    }
    m->maze_rows.push_back(*row);
  }
  const int rows = static_cast<int>(m->maze_rows.size());
  const int cols = static_cast<int>(m->maze_rows[0].size());
  std::map<char, int> counts;
  std::set<std::pair<int, int>> walls;
  for (int r = 0; r < rows; ++r) {
    for (int x = 0; x < cols; ++x) {
      const char c = m->maze_rows[r][x];
      ++counts[c];
      if (c == '1') walls.insert({x, rows - 1 - r});
    }
  }
  if (counts['@'] != 1) return Error::InvalidArgument("maze needs exactly one entrance '@', it has " + std::to_string(counts['@']));
  if (counts['*'] != 1) return Error::InvalidArgument("maze needs exactly one exit '*', it has " + std::to_string(counts['*']));
  if (walls.empty()) return Error::InvalidArgument("maze has no wall cell '1': the mission would be empty");

  if (!mz.contains("order") || !mz["order"].is_array()) {
    return Error::InvalidArgument("\"maze\" needs \"order\", the wall cells [x, y] in building order");
  }
  std::set<std::pair<int, int>> seen;
  for (const json& cell : mz["order"]) {
    if (!cell.is_array() || cell.size() != 2 || !cell[0].is_number_integer() || !cell[1].is_number_integer()) {
      return Error::InvalidArgument("each entry of \"order\" must be [x, y] with integer x and y");
    }
    const int x = cell[0].get<int>(), y = cell[1].get<int>();
    const std::string name = "(" + std::to_string(x) + "," + std::to_string(y) + ")";
    if (!walls.count({x, y})) return Error::InvalidArgument("\"order\" lists " + name + ", which is not a wall cell of the matrix");
    if (!seen.insert({x, y}).second) return Error::InvalidArgument("\"order\" lists " + name + " twice");
    m->wall_order.push_back({x, y});
  }
  if (seen.size() != walls.size()) {
    return Error::InvalidArgument("\"order\" lists " + std::to_string(seen.size()) + " of the matrix's " + std::to_string(walls.size()) +
                                  " wall cells");
  }
  auto action = GetStringOr(mz, "action", "\"maze\"", "stop");
  if (!action.ok()) return Error::InvalidArgument(action.error());
  auto format = GetStringOr(mz, "sensor", "\"maze\"", "({x},{y})");
  if (!format.ok()) return Error::InvalidArgument(format.error());
  for (const MazeCell& c : m->wall_order) m->operations.push_back({FormatCellReading(*format, c.x, c.y), *action, std::nullopt});
  m->cell_reading = *format;
  m->kind = MissionKind::kMaze;
  return OkStatus();
}

}  // namespace

std::string FormatCellReading(const std::string& format, int x, int y) {
  std::string out;
  for (size_t i = 0; i < format.size(); ++i) {
    if (format.compare(i, 3, "{x}") == 0) { out += std::to_string(x); i += 2; }
    else if (format.compare(i, 3, "{y}") == 0) { out += std::to_string(y); i += 2; }
    else out.push_back(format[i]);
  }
  return out;
}

const std::vector<std::string>& PaperColours() {
  static const std::vector<std::string> colours = {"green", "magenta", "blue", "yellow",
                                                   "red",   "cyan",    "lime", "orange"};
  return colours;
}

Mission PaperForagingMission(size_t n) {
  Mission m;
  m.name = "foraging-" + std::to_string(n);
  m.kind = MissionKind::kForaging;
  for (size_t k = 0; k < n; ++k) {
    m.colours.push_back(PaperColours()[k]);
    m.operations.push_back(Operation{PaperColours()[k], "carry to target", std::nullopt});
  }
  return m;
}

Result<Mission> ParseMission(std::string_view json_text) {
  auto doc = ParseStrictJson(json_text);
  if (!doc.ok()) return Error::InvalidArgument(doc.error());
  const json& j = *doc;
  if (!j.is_object()) return Error::InvalidArgument("a mission must be a JSON object");
  if (auto s = CheckKnownFields(j, "the mission", {"name", "scheme", "hash", "operations", "foraging", "maze"});
      !s.ok()) {
    return Error::InvalidArgument(s.error());
  }
  Mission m;
  auto name = GetStringOr(j, "name", "the mission", "");
  if (!name.ok()) return Error::InvalidArgument(name.error());
  m.name = *name;
  auto scheme = GetStringOr(j, "scheme", "the mission", "rfc9162");
  if (!scheme.ok()) return Error::InvalidArgument(scheme.error());
  auto parsed_scheme = ParseTreeScheme(*scheme);
  if (!parsed_scheme) return Error::InvalidArgument("unknown scheme \"" + *scheme + "\" (known: rfc9162, paper)");
  m.scheme = *parsed_scheme;
  auto hash = GetStringOr(j, "hash", "the mission", "sha256");
  if (!hash.ok()) return Error::InvalidArgument(hash.error());
  auto parsed_hash = ParseHashAlgorithm(*hash);
  if (!parsed_hash) return Error::InvalidArgument("unknown hash \"" + *hash + "\" (known: sha256, sha3-256, sha512)");
  m.hash = *parsed_hash;

  const int forms = int(j.contains("operations")) + int(j.contains("foraging")) + int(j.contains("maze"));
  if (forms != 1) return Error::InvalidArgument("a mission needs exactly one of \"operations\", \"foraging\" or \"maze\"");
  Status s = j.contains("operations") ? ParseOperations(j["operations"], &m)
             : j.contains("foraging") ? ParseForaging(j["foraging"], &m)
                                      : ParseMaze(j["maze"], &m);
  if (!s.ok()) return Error::InvalidArgument(s.error());
  if (m.operations.empty()) return Error::InvalidArgument("the mission has no operations");
  return m;
}

Mission MazePrefix(const Mission& maze, size_t walls) {
  Mission m = maze;
  const int rows = static_cast<int>(m.maze_rows.size());
  // Row 0 of the matrix is the top, y = rows - 1 (mission.h).
  for (size_t k = walls; k < m.wall_order.size(); ++k) m.maze_rows[rows - 1 - m.wall_order[k].y][m.wall_order[k].x] = '0';
  m.wall_order.resize(walls);
  m.operations.resize(walls);
  if (!m.name.empty()) m.name += "-first-" + std::to_string(walls);
  return m;
}

}  // namespace swarmproof
