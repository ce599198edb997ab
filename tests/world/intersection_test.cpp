#include "world/intersection.h"

#include <gtest/gtest.h>

#include <cmath>

#include "common/angles.h"

namespace turnlab::world {
namespace {

Intersection Default() { return Intersection(IntersectionParams{}, VehicleBox{4.8, 1.85}, 1.0); }

TEST(Intersection, DefaultBoxAndLaneCentres) {
  const Intersection x = Default();
  EXPECT_DOUBLE_EQ(x.box_half(), 1.0 + 3 * 3.5);
  EXPECT_DOUBLE_EQ(x.ego_lane_x(), 1.0 + 1.75);
  EXPECT_DOUBLE_EQ(x.exit_lane_y(), 1.0 + 1.75);
  ASSERT_EQ(x.oncoming_lanes().size(), 3u);
  EXPECT_DOUBLE_EQ(x.oncoming_lanes()[0].center_x, -2.75);
  EXPECT_DOUBLE_EQ(x.oncoming_lanes()[2].center_x, -9.75);
}

TEST(Intersection, NominalPathIsSmoothLeftTurn) {
  const Intersection x = Default();
  const Path& p = x.nominal_path();
  EXPECT_NEAR(p.HeadingAt(0.0), kPi / 2, 1e-9);
  EXPECT_NEAR(std::abs(WrapAngle(p.HeadingAt(p.length()) - kPi)), 0.0, 1e-6);
  // curvature within what a sedan can steer (0.9 tan 35deg / 2.8 = 0.225 1/m)
  EXPECT_LT(p.MaxAbsCurvature(), 0.15);
  EXPECT_GT(p.MaxAbsCurvature(), 0.05);
  // headings change continuously
  for (std::size_t i = 1; i < p.points().size(); ++i) {
    EXPECT_LT(std::abs(AngleDiff(p.points()[i].heading, p.points()[i - 1].heading)), 0.05);
  }
}

TEST(Intersection, ConflictZonesAreOrderedAlongBothPaths) {
  const Intersection x = Default();
  const auto& lanes = x.oncoming_lanes();
  for (std::size_t i = 0; i < lanes.size(); ++i) {
    const OncomingLane& l = lanes[i];
    EXPECT_LT(l.ego_in_s, l.ego_cross_s);
    EXPECT_LT(l.ego_cross_s, l.ego_out_s);
    EXPECT_LT(l.zone_in_s, l.conflict_s);
    EXPECT_LT(l.conflict_s, l.zone_out_s);
    EXPECT_NEAR(l.conflict_point.x, l.center_x, 1e-6);
    if (i > 0) {
      EXPECT_GT(l.ego_in_s, lanes[i - 1].ego_in_s);  // inner lane first
    }
  }
  EXPECT_LT(x.hold_s(), lanes[0].ego_in_s);
  EXPECT_GT(x.exit_line_s(), lanes.back().ego_out_s - 5.0);
}

TEST(Intersection, EgoStartPutsFrontBumperBeforeStopLine) {
  const Intersection x = Default();
  const VehicleState s = x.EgoStart(20.0, 8.0);
  const double front_y = s.position.y + (4.8 - 1.0);
  EXPECT_NEAR(front_y, -x.stop_line_distance() - 20.0, 1e-9);
  EXPECT_DOUBLE_EQ(s.speed, 8.0);
}

TEST(Intersection, InvalidParametersNameTheField) {
  IntersectionParams p;
  p.lane_width_m = -3.5;
  const auto errors = p.Validate();
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(errors.front().find("lane_width_m"), std::string::npos);
  p = IntersectionParams{};
  p.ego_lane = 3;
  ASSERT_FALSE(p.Validate().empty());
  EXPECT_NE(p.Validate().front().find("ego_lane"), std::string::npos);
}

}  // namespace
}  // namespace turnlab::world
