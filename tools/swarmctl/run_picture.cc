#include "tools/swarmctl/run_picture.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace swarmproof::swarmctl {
namespace {

constexpr double kSide = 2.5;     // m, the paper's arena
constexpr int kCells = 5;
constexpr double kScale = 200;    // px per m
constexpr double kMargin = 30;    // px
constexpr double kCaption = 60;   // px below the arena

double X(double x) { return kMargin + x * kScale; }
double Y(double y) { return kMargin + (kSide - y) * kScale; }  // y up in the arena, down in SVG

std::string Hue(size_t i, size_t n) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "hsl(%d,70%%,40%%)", static_cast<int>(360.0 * static_cast<double>(i) / std::max<size_t>(n, 1)));
  return buf;
}

void Cell(std::ostringstream& s, int cx, int cy, const std::string& fill, double opacity) {
  const double c = kSide / kCells;
  s << "<rect x=\"" << X(cx * c) << "\" y=\"" << Y((cy + 1) * c) << "\" width=\"" << c * kScale << "\" height=\""
    << c * kScale << "\" fill=\"" << fill << "\" fill-opacity=\"" << opacity << "\"/>\n";
}

}  // namespace

Result<std::string> RenderRunSvg(const Mission& mission, const nlohmann::json& world, const nlohmann::json& run) {
  std::ostringstream s;
  const double w = 2 * kMargin + kSide * kScale, h = 2 * kMargin + kSide * kScale + kCaption;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << w << "\" height=\"" << h << "\" font-family=\"sans-serif\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  const double c = kSide / kCells;
  // Mission cells: maze walls (red), entrance and exit (blue); task colours.
  if (mission.kind == MissionKind::kMaze) {
    const int rows = static_cast<int>(mission.maze_rows.size());
    for (int r = 0; r < rows; ++r) {
      for (int x = 0; x < static_cast<int>(mission.maze_rows[r].size()); ++x) {
        const char ch = mission.maze_rows[r][x];
        if (ch == '1') Cell(s, x, rows - 1 - r, "#d62728", 0.25);
        if (ch == '@' || ch == '*') Cell(s, x, rows - 1 - r, "#1f77b4", 0.25);
      }
    }
  }
  if (world.is_object() && world.contains("tasks") && world["tasks"].is_array()) {
    for (const auto& t : world["tasks"]) {
      if (!t.contains("cell") || !t["cell"].is_array() || t["cell"].size() != 2 || !t["cell"][0].is_number_integer() ||
          !t["cell"][1].is_number_integer() || !t.contains("colour") || !t["colour"].is_string()) {
        continue;
      }
      // A token mission's label is COLOUR#TOKEN: the colour is what to paint.
      std::string colour = t["colour"].get<std::string>();
      colour = colour.substr(0, colour.find('#'));
      Cell(s, t["cell"][0].get<int>(), t["cell"][1].get<int>(), colour, 0.45);
    }
  }
  // Grid and target.
  s << "<rect x=\"" << X(2 * c) << "\" y=\"" << Y(3 * c) << "\" width=\"" << c * kScale << "\" height=\"" << c * kScale
    << "\" fill=\"none\" stroke=\"black\" stroke-width=\"3\" stroke-dasharray=\"8 4\"/>\n";
  for (int i = 0; i <= kCells; ++i) {
    s << "<line x1=\"" << X(i * c) << "\" y1=\"" << Y(0) << "\" x2=\"" << X(i * c) << "\" y2=\"" << Y(kSide)
      << "\" stroke=\"#999\" stroke-width=\"" << (i == 0 || i == kCells ? 3 : 1) << "\"/>\n";
    s << "<line x1=\"" << X(0) << "\" y1=\"" << Y(i * c) << "\" x2=\"" << X(kSide) << "\" y2=\"" << Y(i * c)
      << "\" stroke=\"#999\" stroke-width=\"" << (i == 0 || i == kCells ? 3 : 1) << "\"/>\n";
  }
  // Trajectories: per robot a list of [t_ms, x, y].
  if (world.is_object() && world.contains("trajectories") && world["trajectories"].is_array()) {
    const auto& trajectories = world["trajectories"];
    for (size_t r = 0; r < trajectories.size(); ++r) {
      const auto& points = trajectories[r].is_object() ? trajectories[r]["points"] : trajectories[r];
      if (!points.is_array() || points.empty()) continue;
      s << "<polyline fill=\"none\" stroke=\"" << Hue(r, trajectories.size()) << "\" stroke-width=\"1.2\" stroke-opacity=\"0.7\" points=\"";
      for (const auto& p : points) {
        if (p.is_array() && p.size() >= 3) s << X(p[1].get<double>()) << "," << Y(p[2].get<double>()) << " ";
      }
      s << "\"/>\n";
      const auto& last = points.back();
      if (last.is_array() && last.size() >= 3) {
        s << "<circle cx=\"" << X(last[1].get<double>()) << "\" cy=\"" << Y(last[2].get<double>()) << "\" r=\""
          << 0.035 * kScale << "\" fill=\"white\" stroke=\"" << Hue(r, trajectories.size()) << "\" stroke-width=\"2\"/>\n";
      }
    }
  }
  // Robots that stopped for good (maze walls built).
  if (world.is_object() && world.contains("stops") && world["stops"].is_array()) {
    for (const auto& st : world["stops"]) {
      if (!st.contains("x") || !st.contains("y")) continue;
      s << "<circle cx=\"" << X(st["x"].get<double>()) << "\" cy=\"" << Y(st["y"].get<double>()) << "\" r=\""
        << 0.035 * kScale << "\" fill=\"#d62728\" stroke=\"black\"/>\n";
    }
  }
  // Caption.
  std::ostringstream caption;
  caption << (mission.name.empty() ? "mission" : mission.name) << ", " << run.value("robots", 0) << " robots, seed "
          << run.value("seed", 0);
  std::ostringstream metrics;
  if (run.contains("F_t_s") && run["F_t_s"].is_number()) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "F_t = %.1f s", run["F_t_s"].get<double>());
    metrics << buf;
  } else {
    metrics << "not finished";
  }
  metrics << ", AC = " << run.value("AC_bytes", uint64_t{0}) << " B (AC_ul " << run.value("AC_ul_bytes", uint64_t{0}) << " B)";
  if (run.contains("I_e") && run["I_e"].is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, ", I_e = %.3f", run["I_e"].get<double>());
    metrics << buf;
  }
  s << "<text x=\"" << kMargin << "\" y=\"" << 2 * kMargin + kSide * kScale + 8 << "\" font-size=\"16\">" << caption.str()
    << "</text>\n<text x=\"" << kMargin << "\" y=\"" << 2 * kMargin + kSide * kScale + 32 << "\" font-size=\"14\">"
    << metrics.str() << "</text>\n</svg>\n";
  return s.str();
}

}  // namespace swarmproof::swarmctl
