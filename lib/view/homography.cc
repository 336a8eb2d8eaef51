#include "view/homography.h"

#include <cmath>
#include <string>

#include <Eigen/LU>

namespace swarmproof::view {

namespace {

// Twice the signed area of the triangle a, b, c.
double Area2(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return (b.x() - a.x()) * (c.y() - a.y()) - (b.y() - a.y()) * (c.x() - a.x());
}

// No three of the four on one line (relative to the set's size).
bool InGeneralPosition(const Corners& p) {
  double scale = 0;
  for (const auto& q : p) {
    if (!std::isfinite(q.x()) || !std::isfinite(q.y())) return false;
    for (const auto& r : p) scale = std::max(scale, (q - r).squaredNorm());
  }
  if (scale == 0) return false;
  constexpr int kTriples[4][3] = {{0, 1, 2}, {0, 1, 3}, {0, 2, 3}, {1, 2, 3}};
  for (const auto& t : kTriples) {
    if (std::abs(Area2(p[t[0]], p[t[1]], p[t[2]])) < 1e-9 * scale) return false;
  }
  return true;
}

}  // namespace

Result<Eigen::Matrix3d> HomographyFrom(const Corners& from, const Corners& to) {
  if (!InGeneralPosition(from) || !InGeneralPosition(to)) {
    return Error::InvalidArgument("calibration: three of the four corners are on one line (or not numbers)");
  }
  // Two rows per pair, unknowns h00..h21 with h22 = 1.
  Eigen::Matrix<double, 8, 8> a;
  Eigen::Matrix<double, 8, 1> b;
  for (int k = 0; k < 4; ++k) {
    const double x = from[k].x(), y = from[k].y(), u = to[k].x(), v = to[k].y();
    a.row(2 * k) << x, y, 1, 0, 0, 0, -u * x, -u * y;
    a.row(2 * k + 1) << 0, 0, 0, x, y, 1, -v * x, -v * y;
    b(2 * k) = u;
    b(2 * k + 1) = v;
  }
  const Eigen::FullPivLU<Eigen::Matrix<double, 8, 8>> lu(a);
  if (!lu.isInvertible()) return Error::InvalidArgument("calibration: the corners fix no single homography");
  const Eigen::Matrix<double, 8, 1> h = lu.solve(b);
  Eigen::Matrix3d m;
  m << h(0), h(1), h(2), h(3), h(4), h(5), h(6), h(7), 1;
  if (!m.allFinite()) return Error::InvalidArgument("calibration: the homography is not finite");
  // A convex quadrilateral taken to a non-convex one (a corner dragged across
  // the others) folds the plane: refused, it would draw the arena inside out.
  for (const auto& p : from) {
    const double w = m.row(2).dot(Eigen::Vector3d(p.x(), p.y(), 1));
    if (!(w > 1e-9)) return Error::InvalidArgument("calibration: the corners are not in the arena's order");
  }
  return m;
}

Eigen::Vector2d Apply(const Eigen::Matrix3d& h, const Eigen::Vector2d& p) {
  const Eigen::Vector3d q = h * Eigen::Vector3d(p.x(), p.y(), 1);
  return {q.x() / q.z(), q.y() / q.z()};
}

Corners DefaultCorners() {
  return {Eigen::Vector2d(0, 1), Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 0)};
}

Result<Eigen::Matrix3d> ArenaToPage(const Corners& corners) {
  const Corners unit = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1)};
  return HomographyFrom(unit, corners);
}

nlohmann::json CalibrationJson(const Corners& corners) {
  nlohmann::json c = nlohmann::json::array();
  for (const auto& p : corners) c.push_back({p.x(), p.y()});
  return {{"format", kCalibrationFormat}, {"corners", c}};
}

Result<Corners> ParseCalibration(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("corners") || !j["corners"].is_array() || j["corners"].size() != 4) {
    return Error::InvalidArgument("calibration: need {\"corners\": [[u, v], [u, v], [u, v], [u, v]]}");
  }
  if (j.contains("format") && j["format"] != kCalibrationFormat) {
    return Error::InvalidArgument(std::string("calibration: format is not ") + kCalibrationFormat);
  }
  Corners out;
  for (size_t k = 0; k < 4; ++k) {
    const auto& p = j["corners"][k];
    if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
      return Error::InvalidArgument("calibration: corner " + std::to_string(k + 1) + " is not [u, v]");
    }
    out[k] = {p[0].get<double>(), p[1].get<double>()};
    for (double v : {out[k].x(), out[k].y()}) {
      if (!std::isfinite(v) || v < -1 || v > 2) {
        return Error::InvalidArgument("calibration: corner " + std::to_string(k + 1) + " is off the page");
      }
    }
  }
  if (auto h = ArenaToPage(out); !h.ok()) return h.failure();
  return out;
}

}  // namespace swarmproof::view
