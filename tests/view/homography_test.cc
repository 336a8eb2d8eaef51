#include "view/homography.h"

#include <gtest/gtest.h>

namespace swarmproof::view {
namespace {

TEST(HomographyTest, MapsEachCornerToItsImageAndLinesToLines) {
  const Corners from = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1)};
  const Corners to = {Eigen::Vector2d(0.1, 0.9), Eigen::Vector2d(0.8, 0.95), Eigen::Vector2d(0.7, 0.1),
                      Eigen::Vector2d(0.2, 0.05)};
  auto h = HomographyFrom(from, to);
  ASSERT_TRUE(h.ok()) << h.error();
  for (int k = 0; k < 4; ++k) EXPECT_LT((Apply(*h, from[k]) - to[k]).norm(), 1e-12);
  // The midpoint of an edge stays on the image of the edge.
  const Eigen::Vector2d m = Apply(*h, {0.5, 0});
  const Eigen::Vector2d a = to[0], b = to[1];
  const double cross = (b - a).x() * (m - a).y() - (b - a).y() * (m - a).x();
  EXPECT_NEAR(cross, 0, 1e-12);
  EXPECT_DOUBLE_EQ((*h)(2, 2), 1.0);
}

TEST(HomographyTest, TheDefaultFillsThePageWithYFlipped) {
  auto h = ArenaToPage(DefaultCorners());
  ASSERT_TRUE(h.ok());
  EXPECT_LT((Apply(*h, {0.25, 0.75}) - Eigen::Vector2d(0.25, 0.25)).norm(), 1e-12);
}

TEST(HomographyTest, RefusesCollinearFoldedOrNonFiniteCorners) {
  Corners line = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1)};
  EXPECT_FALSE(ArenaToPage(line).ok());
  Corners same = {Eigen::Vector2d(0, 0), Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(0, 1)};
  EXPECT_FALSE(ArenaToPage(same).ok());
  Corners folded = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), Eigen::Vector2d(1, 0), Eigen::Vector2d(0, 1)};
  EXPECT_FALSE(ArenaToPage(folded).ok());
  Corners nan = DefaultCorners();
  nan[2].x() = std::nan("");
  EXPECT_FALSE(ArenaToPage(nan).ok());
}

TEST(CalibrationTest, RoundTripsAndRefusesBadFiles) {
  Corners c = {Eigen::Vector2d(0.1, 0.9), Eigen::Vector2d(0.9, 0.9), Eigen::Vector2d(0.9, 0.1),
               Eigen::Vector2d(0.1, 0.1)};
  auto back = ParseCalibration(nlohmann::json::parse(CalibrationJson(c).dump()));
  ASSERT_TRUE(back.ok()) << back.error();
  for (int k = 0; k < 4; ++k) EXPECT_EQ((*back)[k], c[k]);
  EXPECT_FALSE(ParseCalibration(nlohmann::json::parse(R"({"corners": [[0,0],[1,0],[1,1]]})")).ok());
  EXPECT_FALSE(ParseCalibration(nlohmann::json::parse(R"({"corners": [[0,0],[1,0],[1,1],[0,"x"]]})")).ok());
  EXPECT_FALSE(ParseCalibration(nlohmann::json::parse(R"({"corners": [[0,0],[1,0],[1,1],[0,9]]})")).ok());
  EXPECT_FALSE(ParseCalibration(nlohmann::json::parse(R"({"format": "x", "corners": [[0,0],[1,0],[1,1],[0,1]]})")).ok());
  EXPECT_FALSE(ParseCalibration(nlohmann::json::parse("[]")).ok());
}

}  // namespace
}  // namespace swarmproof::view
