// Trajectory look-ups (common/trajectory.h).
#include "common/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace turnlab {
namespace {

Trajectory Stations(std::initializer_list<std::pair<double, double>> ts) {
  Trajectory traj;
  for (const auto& [t, s] : ts) {
    TrajectoryPoint p;
    p.t = t;
    p.s = s;
    traj.points.push_back(p);
  }
  return traj;
}

TEST(Trajectory, TimeAtStationInterpolatesBetweenSamples) {
  const Trajectory traj = Stations({{10.0, 0.0}, {10.5, 2.0}, {11.0, 6.0}});
  EXPECT_DOUBLE_EQ(traj.TimeAtStation(1.0), 10.25);
  EXPECT_DOUBLE_EQ(traj.TimeAtStation(5.0), 10.875);
  EXPECT_DOUBLE_EQ(traj.TimeAtStation(-3.0), 10.0) << "already past it: the first sample";
}

TEST(Trajectory, TimeAtStationIsInfiniteForAStationNeverReached) {
  EXPECT_TRUE(std::isinf(Stations({{0.0, 0.0}, {1.0, 2.0}}).TimeAtStation(2.5)));
  EXPECT_TRUE(std::isinf(Trajectory{}.TimeAtStation(0.0)));
  // standing still short of the station
  EXPECT_TRUE(std::isinf(Stations({{0.0, 1.0}, {1.0, 1.0}, {2.0, 1.0}}).TimeAtStation(1.5)));
}

}  // namespace
}  // namespace turnlab
