#include "world/kinematics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

namespace swarmproof::world {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kDt = 0.1;

Pose Drive(Pose p, MotionCommand c, int ticks) {
  for (int i = 0; i < ticks; ++i) p = Integrate(p, c, kDt);
  return p;
}

TEST(KinematicsTest, StraightLineAtTopSpeedForTenSecondsIsOnePointFiveMetres) {
  const Pose end = Drive({0.5, 1.25, 0.0}, {0.15, 0.0}, 100);
  EXPECT_NEAR(end.x, 2.0, 1e-12);
  EXPECT_EQ(end.y, 1.25);
  EXPECT_EQ(end.theta, 0.0);
  // Along any heading, the same distance.
  const Pose diag = Drive({1.0, 1.0, kPi / 4}, {0.15, 0.0}, 100);
  EXPECT_NEAR(std::hypot(diag.x - 1.0, diag.y - 1.0), 1.5, 1e-12);
  EXPECT_NEAR(diag.x - 1.0, diag.y - 1.0, 1e-12);
}

TEST(KinematicsTest, PureRotationTurnsInPlace) {
  const Pose end = Drive({1.0, 2.0, 0.2}, {0.0, 1.0}, 10);
  EXPECT_EQ(end.x, 1.0);
  EXPECT_EQ(end.y, 2.0);
  EXPECT_NEAR(end.theta, 1.2, 1e-12);
  // Clockwise past -pi wraps into [-pi, pi].
  const Pose cw = Drive({0.0, 0.0, -3.0}, {0.0, -1.0}, 5);  // -3.5 rad == 2pi - 3.5
  EXPECT_NEAR(cw.theta, 2 * kPi - 3.5, 1e-12);
}

TEST(KinematicsTest, ArcMatchesTheClosedForm) {
  const double v = 0.1, w = 0.7, th0 = 0.3;
  const int ticks = 37;
  const Pose end = Drive({1.0, 1.0, th0}, {v, w}, ticks);
  const double t = ticks * kDt;
  const double radius = v / w;
  EXPECT_NEAR(end.x, 1.0 + radius * (std::sin(th0 + w * t) - std::sin(th0)), 1e-12);
  EXPECT_NEAR(end.y, 1.0 - radius * (std::cos(th0 + w * t) - std::cos(th0)), 1e-12);
  EXPECT_NEAR(end.theta, WrapAngle(th0 + w * t), 1e-12);
  // Exact integration: the tick size does not matter, one 3.7 s step lands on the same pose.
  const Pose one = Integrate({1.0, 1.0, th0}, {v, w}, t);
  EXPECT_NEAR(one.x, end.x, 1e-12);
  EXPECT_NEAR(one.y, end.y, 1e-12);
  // A full turn comes back to the start (clockwise, reversing, to cover signs).
  const Pose loop = Drive({1.0, 1.0, 0.0}, {-0.15, -2 * kPi / 10.0}, 100);
  EXPECT_NEAR(loop.x, 1.0, 1e-12);
  EXPECT_NEAR(loop.y, 1.0, 1e-12);
  EXPECT_NEAR(std::abs(loop.theta), 0.0, 1e-12);
}

TEST(KinematicsTest, TinyTurnRatesMatchTheClosedFormOnBothSidesOfTheSeriesSwitch) {
  // Integrate switches from sin(h)/h to its series at |h| = |omega dt / 2| = 1e-4
  // (omega = 2e-3 rad/s here); both sides, and far below, must be exact.
  for (const double w : {1.9999e-3, 2.0001e-3, 1e-6, -2.0001e-3}) {
    const Pose p = Integrate({0, 0, 0}, {0.15, w}, kDt);
    // Closed form in long double: x = (v/w) sin(w t), y = (v/w) (1 - cos(w t)).
    const long double wl = w, a = wl * 0.1L, r = 0.15L / wl;
    EXPECT_NEAR(p.x, static_cast<double>(r * std::sin(a)), 1e-17) << w;
    EXPECT_NEAR(p.y, static_cast<double>(2 * r * std::sin(a / 2) * std::sin(a / 2)), 1e-19) << w;
  }
  const Pose tiny = Integrate({0, 0, 0}, {0.15, 1e-300}, kDt);
  EXPECT_NEAR(tiny.y, 0.0, 1e-300);
  EXPECT_NEAR(tiny.x, 0.015, 1e-18);
}

TEST(KinematicsTest, ClampLimitsEachComponentAndZeroesNonFinite) {
  const MotionLimits lim{0.15, 2 * 0.15 / 0.053};
  auto c = Clamp({1.0, 100.0}, lim);
  EXPECT_EQ(c.v, 0.15);
  EXPECT_EQ(c.omega, lim.max_omega_radps);
  c = Clamp({-1.0, -100.0}, lim);
  EXPECT_EQ(c.v, -0.15);  // reverse allowed, down to -max
  EXPECT_EQ(c.omega, -lim.max_omega_radps);
  c = Clamp({0.05, -1.0}, lim);
  EXPECT_EQ(c.v, 0.05);  // within limits: untouched
  EXPECT_EQ(c.omega, -1.0);
  c = Clamp({std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity()}, lim);
  EXPECT_EQ(c.v, 0.0);
  EXPECT_EQ(c.omega, 0.0);
}

TEST(KinematicsTest, WrapAngleIntoMinusPiPi) {
  EXPECT_NEAR(WrapAngle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(WrapAngle(2 * kPi + 0.5), 0.5, 1e-15);
  EXPECT_EQ(WrapAngle(1.0), 1.0);
  EXPECT_EQ((Pose{1, 2, 3}).position(), Eigen::Vector2d(1, 2));
}

}  // namespace
}  // namespace swarmproof::world
