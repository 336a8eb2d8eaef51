// The projector's calibration: a homography (a 3x3 projective map) from the
// arena's unit square to the page's unit square, fixed by where the arena's
// four corners fall on the projected image. A projector above a real arena
// then draws each robot's state on the floor around it.
//
// Corners are given in the order (0,0), (1,0), (1,1), (0,1) of the arena's
// unit square: x right, y up, as the arena's coordinates (divided by its
// side). Page points are fractions of the page: x right, y down.
//
// The calibration file (swarmctl view --calibration FILE), JSON:
//   {"format": "swarmproof-view-calibration/1", "corners": [[u, v] x 4]}
#ifndef SWARMPROOF_VIEW_HOMOGRAPHY_H_
#define SWARMPROOF_VIEW_HOMOGRAPHY_H_

#include <array>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "util/result.h"

namespace swarmproof::view {

inline constexpr const char* kCalibrationFormat = "swarmproof-view-calibration/1";

using Corners = std::array<Eigen::Vector2d, 4>;

// The map H with H(from[k]) = to[k] for k = 0..3, normalised so H(2,2) = 1.
// Fails when three of either set are (nearly) on one line, or a point is not
// finite: no projective map then exists, or it is not unique.
Result<Eigen::Matrix3d> HomographyFrom(const Corners& from, const Corners& to);
// H applied to p. REQUIRES: p not on H's line at infinity.
Eigen::Vector2d Apply(const Eigen::Matrix3d& h, const Eigen::Vector2d& p);

// The identity calibration: the arena's square fills the page, y flipped.
Corners DefaultCorners();
// From the arena's unit square to the page, for `corners` on the page.
Result<Eigen::Matrix3d> ArenaToPage(const Corners& corners);

nlohmann::json CalibrationJson(const Corners& corners);
// Reads a calibration, refusing anything but four finite points within
// [-1, 2] of the page that make a valid homography.
Result<Corners> ParseCalibration(const nlohmann::json& j);

}  // namespace swarmproof::view

#endif  // SWARMPROOF_VIEW_HOMOGRAPHY_H_
