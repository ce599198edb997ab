// The forward-backward speed profile of the path-following baselines
// (planner/path_speed_profile.h).
#include "planner/path_speed_profile.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace turnlab::planner {
namespace {

Path Straight(double length) { return Path::FromPolyline({{0.0, 0.0}, {length, 0.0}}); }

// The largest deceleration between consecutive samples [m/s^2].
double MaxDecel(const Trajectory& traj) {
  double worst = 0.0;
  for (std::size_t i = 1; i < traj.points.size(); ++i) {
    const double dt = traj.points[i].t - traj.points[i - 1].t;
    worst = std::max(worst, (traj.points[i - 1].speed - traj.points[i].speed) / dt);
  }
  return worst;
}

TEST(FastestAlongPath, StartAboveTheSpeedLimitBrakesDownAtTheComfortableDeceleration) {
  const PathSpeedLimits limits{7.0, 2.5, 1.5, 2.0};
  const Trajectory traj = FastestAlongPath(Straight(200.0), 0.0, 9.0, limits, 0.0, 6.0);
  EXPECT_NEAR(traj.points.front().speed, 9.0, 1e-9);
  EXPECT_LE(MaxDecel(traj), 2.0 + 1e-6);
  // (9 - 7) / 2 = 1 s of braking, then the limit
  EXPECT_NEAR(traj.points[5].speed, 8.0, 0.05);
  EXPECT_NEAR(traj.points.back().speed, 7.0, 1e-6);
}

TEST(FastestAlongPath, AcceleratesAtTheLimitAndStopsAtTheStopStation) {
  const PathSpeedLimits limits{10.0, 2.5, 1.5, 2.0};
  const Trajectory go = FastestAlongPath(Straight(300.0), 0.0, 2.0, limits, 0.0, 4.0);
  EXPECT_NEAR(go.points[10].speed, 2.0 + 1.5 * 1.0, 1e-6);
  // from 8 m/s, a comfortable stop needs 16 m: with 30 m it stands at s = 30 within 2 m/s^2
  const Trajectory stop = FastestAlongPath(Straight(300.0), 0.0, 8.0, limits, 0.0, 20.0, 30.0);
  EXPECT_LE(MaxDecel(stop), 2.0 + 1e-6);
  EXPECT_NEAR(stop.points.back().s, 30.0, 0.05);
  EXPECT_NEAR(stop.points.back().speed, 0.0, 1e-6);
  // with 8 m it brakes harder, as the distance needs: 64 / 16 = 4 m/s^2
  const Trajectory hard = FastestAlongPath(Straight(300.0), 0.0, 8.0, limits, 0.0, 10.0, 8.0);
  EXPECT_NEAR(hard.points.back().s, 8.0, 0.05);
  EXPECT_LE(MaxDecel(hard), 4.0 + 0.05);
}

TEST(MinimumTime, MatchesTheClosedFormOnAStraight) {
  // 2 m/s from rest to 10 m/s takes 5 s and 25 m; 75 m more at 10 m/s, 7.5 s
  const PathSpeedLimits limits{10.0, 3.0, 2.0, 3.0};
  EXPECT_NEAR(MinimumTime(Straight(200.0), 0.0, 100.0, 0.0, limits), 12.5, 0.01);
  // a stretch that ends before the top speed: t = sqrt(2 L / a)
  EXPECT_NEAR(MinimumTime(Straight(200.0), 50.0, 59.0, 0.0, limits), 3.0, 0.01);
}

TEST(MinimumTime, SlowsForCurvature) {
  // a quarter circle of radius 10 m at sqrt(3 * 10) m/s, entered at that speed
  std::vector<Vec2> arc;
  for (int i = 0; i <= 200; ++i) {
    const double a = M_PI / 2 * i / 200;
    arc.push_back({10.0 * std::sin(a), 10.0 - 10.0 * std::cos(a)});
  }
  const Path p = Path::FromPolyline(arc);
  const double v = std::sqrt(30.0);
  EXPECT_NEAR(MinimumTime(p, 0.0, p.length(), v, {15.0, 3.0, 2.0, 3.0}), p.length() / v,
              0.02 * p.length() / v);
}

}  // namespace
}  // namespace turnlab::planner
