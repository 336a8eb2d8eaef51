// Kinematics: the e-puck as a differential-drive unicycle. A command is a
// forward speed v (m/s, negative = reverse) and a turn rate omega (rad/s,
// counter-clockwise positive); holding it for dt moves the robot along a
// circular arc (a straight line when omega == 0), integrated exactly, so the
// pose after k ticks of a constant command is the closed-form pose at k * dt
// up to rounding, whatever the tick.
//
// Pure functions of their arguments; no state.
#ifndef SWARMPROOF_WORLD_KINEMATICS_H_
#define SWARMPROOF_WORLD_KINEMATICS_H_

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarmproof::world {

// A robot's pose in arena coordinates: centre (x, y) in metres, heading theta
// in radians from the +x axis, counter-clockwise, kept in [-pi, pi].
struct Pose {
  double x = 0;
  double y = 0;
  double theta = 0;
  Eigen::Vector2d position() const { return {x, y}; }
  friend bool operator==(const Pose&, const Pose&) = default;
};

struct MotionCommand {
  double v = 0;      // m/s along the heading
  double omega = 0;  // rad/s, counter-clockwise
};

struct MotionLimits {
  double max_speed_mps = 0;    // |v| <= this, forward and reverse
  double max_omega_radps = 0;  // |omega| <= this
};

// The command the robot actually executes: each component clamped to its
// limit independently; a non-finite component (NaN, inf) becomes 0, so a
// controller bug stops the robot rather than poisoning the world with NaNs.
inline MotionCommand Clamp(MotionCommand c, const MotionLimits& limits) {
  auto clamp = [](double value, double limit) { return std::isfinite(value) ? std::clamp(value, -limit, limit) : 0.0; };
  return {clamp(c.v, limits.max_speed_mps), clamp(c.omega, limits.max_omega_radps)};
}

// An angle brought into [-pi, pi]. std::remainder is exact (IEEE 754), so this
// adds no error beyond that of the 2*pi constant.
inline double WrapAngle(double a) { return std::remainder(a, 2 * std::numbers::pi); }

// The pose after holding `c` for `dt` seconds from `p`, exactly:
//   theta' = theta + omega dt
//   (x', y') = (x, y) + v dt sinc(omega dt / 2) (cos, sin)(theta + omega dt / 2)
// which is the chord of the arc of radius v / omega. Written with sinc rather
// than (v / omega)(sin theta' - sin theta) so that small omega loses no
// precision and omega == 0 is no special case.
inline Pose Integrate(const Pose& p, const MotionCommand& c, double dt) {
  const double half = 0.5 * c.omega * dt;
  // sin(h)/h; below 1e-4 the series 1 - h^2/6 is exact to double precision
  // (the next term, h^4/120, is < 1e-18).
  const double sinc = std::abs(half) < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
  const double chord = c.v * dt * sinc;
  const double mid = p.theta + half;
  return Pose{p.x + chord * std::cos(mid), p.y + chord * std::sin(mid), WrapAngle(p.theta + c.omega * dt)};
}

}  // namespace swarmproof::world

#endif  // SWARMPROOF_WORLD_KINEMATICS_H_
