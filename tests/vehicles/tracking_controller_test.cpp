#include "vehicles/tracking_controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/angles.h"
#include "vehicles/bullet_rollout.h"
#include "vehicles/kinematic_bicycle.h"

namespace turnlab::vehicles {
namespace {

// A straight lead-in of `lead` m heading east from the origin, then a left arc of `radius` m
// over `angle` rad.
Path LeadInAndArc(double lead, double radius, double angle) {
  Path path = Path::FromCurve(
      [&](double u) {
        return Vec2{lead * u, 0.0};
      },
      40,
      [&](double) {
        return std::pair{Vec2{lead, 0.0}, Vec2{}};
      });
  const int n = std::max(8, static_cast<int>(radius * angle / 0.25));
  Path arc = Path::FromCurve(
      [&](double u) {
        const double a = angle * u;
        return Vec2{lead + radius * std::sin(a), radius * (1.0 - std::cos(a))};
      },
      n,
      [&](double u) {
        const double a = angle * u;
        const Vec2 d1{radius * angle * std::cos(a), radius * angle * std::sin(a)};
        const Vec2 d2{-radius * angle * angle * std::sin(a), radius * angle * angle * std::cos(a)};
        return std::pair{d1, d2};
      });
  path.Append(arc);
  return path;
}

Trajectory ConstantSpeed(const Path& path, double v) {
  const double duration = path.length() / v;
  return SampleAlongPath(path, 0.0, duration, 0.1, [v](double t) {
    return MotionSample{v * t, v, 0.0, 0.0};
  });
}

struct TrackStats {
  double rms = 0.0, max = 0.0;
};

// Lateral error of the recorded states against the path, over the states whose projection lies
// inside [s_from, s_to].
TrackStats LateralError(const std::vector<VehicleState>& states, const Path& path, double s_from,
                        double s_to) {
  double sum = 0.0, mx = 0.0;
  int n = 0;
  for (const auto& s : states) {
    const PathProjection pr = path.Project(s.position);
    if (pr.s < s_from || pr.s > s_to) continue;
    sum += pr.lateral * pr.lateral;
    mx = std::max(mx, std::abs(pr.lateral));
    ++n;
  }
  return {n > 0 ? std::sqrt(sum / n) : 1e9, mx};
}

TEST(TrackingController, BulletCarFollows20mArcAt6MpsWithinLateralRms015) {
  const Path path = LeadInAndArc(20.0, 20.0, kPi);
  const Trajectory ref = ConstantSpeed(path, 6.0);
  VehicleState start;
  start.speed = 6.0;
  const auto states =
      RolloutBullet(VehicleParams{}, ControllerParams{}, start, ref, ref.end_time() - 0.5, 0.05);
  ASSERT_GT(states.size(), 100u);
  const TrackStats all = LateralError(states, path, 0.0, path.length() - 1.0);
  const TrackStats arc = LateralError(states, path, 30.0, path.length() - 1.0);
  double max_station = 0.0;
  for (const auto& s : states) {
    max_station = std::max(max_station, std::abs(ref.At(s.t).s - path.Project(s.position).s));
  }
  std::printf(
      "20 m arc at 6 m/s (Bullet): lateral RMS %.4f m (max %.4f m); on the arc RMS %.4f "
      "m; max station error %.3f m\n",
      all.rms, all.max, arc.rms, max_station);
  EXPECT_LT(all.rms, 0.15);
  EXPECT_LT(max_station, 0.5);
  EXPECT_NEAR(states.back().speed, 6.0, 0.2);
}

TEST(TrackingController, CurvatureFeedForwardRemovesPurePursuitArcCutting) {
  // on the kinematic bicycle, the steady error on the arc is tiny with the feed-forward
  const Path path = LeadInAndArc(20.0, 20.0, kPi);
  const Trajectory ref = ConstantSpeed(path, 6.0);
  VehicleState start;
  start.speed = 6.0;
  const auto states =
      RolloutKinematic(VehicleParams{}, ControllerParams{}, start, ref, ref.end_time() - 0.5);
  const TrackStats arc = LateralError(states, path, 35.0, path.length() - 1.0);
  std::printf("20 m arc at 6 m/s (kinematic): lateral RMS on the arc %.4f m\n", arc.rms);
  EXPECT_LT(arc.rms, 0.02);
}

TEST(TrackingController, CurvaturePreviewReducesTheLagAtACurvatureStep) {
  // a 10 m arc entered from a straight at 6 m/s: the steering (0.7 rad/s) needs 0.4 s to reach
  // atan(2.8 / 10) = 0.27 rad, so feed-forward read 0.2 s ahead cuts the transient
  const Path path = LeadInAndArc(20.0, 10.0, kPi);
  const Trajectory ref = ConstantSpeed(path, 6.0);
  VehicleState start;
  start.speed = 6.0;
  ControllerParams with_preview;
  with_preview.curvature_preview_s = 0.2;
  const auto plain =
      RolloutKinematic(VehicleParams{}, ControllerParams{}, start, ref, ref.end_time() - 0.5);
  const auto preview =
      RolloutKinematic(VehicleParams{}, with_preview, start, ref, ref.end_time() - 0.5);
  const double rms_plain = LateralError(plain, path, 0.0, path.length() - 1.0).rms;
  const double rms_preview = LateralError(preview, path, 0.0, path.length() - 1.0).rms;
  std::printf(
      "10 m arc at 6 m/s (kinematic): lateral RMS %.4f m plain, %.4f m with 0.2 s "
      "preview\n",
      rms_plain, rms_preview);
  EXPECT_LT(rms_preview, 0.5 * rms_plain);
}

TEST(TrackingController, KinematicRolloutTracksAKinematicallyGeneratedTrajectory) {
  // drive the bicycle open loop with a known steering and acceleration programme
  VehicleParams p;
  VehicleState s;
  s.speed = 3.0;
  std::vector<VehicleState> truth{s};
  const double dt = 0.01;
  for (int i = 1; i <= 800; ++i) {
    const double t = i * dt;
    const Controls u{t < 4.0 ? 1.0 : -0.5, 0.25 * std::sin(0.8 * t)};
    s = StepKinematicBicycle(s, u, p, dt);
    truth.push_back(s);
  }
  // the trajectory: the driven path with its timed stations
  std::vector<Vec2> pts;
  for (const auto& x : truth) pts.push_back(x.position);
  const Path path = Path::FromPolyline(pts);
  Trajectory ref;
  ref.path = path;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const auto& x = truth[i];
    ref.points.push_back({x.t, path.points()[i].s, x.position, x.yaw, path.points()[i].curvature,
                          x.speed, x.accel, 0.0});
  }
  const auto states = RolloutKinematic(p, ControllerParams{}, truth.front(), ref, 8.0, 0.1);
  ASSERT_EQ(states.size(), 81u);
  double max_pos = 0.0;
  for (const auto& x : states) {
    const TrajectoryPoint r = ref.At(x.t);
    max_pos = std::max(max_pos, Distance(x.position, r.position));
  }
  std::printf("kinematic rollout of a kinematic trajectory: max position error %.4f m\n", max_pos);
  EXPECT_LT(max_pos, 0.05);
  EXPECT_NEAR(states.back().t, 8.0, 1e-12);
}

TEST(TrackingController, StandStillReferenceCommandsAFirmBrakeAndTheBulletCarHolds) {
  // reference: brake from 5 m/s at 1 m/s^2 to a stop 12.5 m down a straight road, then stand
  const Path path = Path::FromPolyline({{0.0, 0.0}, {40.0, 0.0}});
  const Trajectory ref = SampleAlongPath(path, 0.0, 12.0, 0.1, [](double t) {
    if (t < 5.0) return MotionSample{5.0 * t - 0.5 * t * t, 5.0 - t, -1.0, 0.0};
    return MotionSample{12.5, 0.0, 0.0, 0.0};
  });
  ControllerParams cp;
  TrackingController controller(cp, VehicleParams{});
  VehicleState at_stop;
  at_stop.t = 8.0;
  at_stop.position = {12.5, 0.0};
  const Controls u = controller.Compute(ref, at_stop, 0.01);
  EXPECT_LE(u.accel, -cp.hold_decel_mps2);

  VehicleState start;
  start.speed = 5.0;
  const auto states = RolloutBullet(VehicleParams{}, cp, start, ref, 12.0);
  const VehicleState& end = states.back();
  const VehicleState& at7 = states[70];
  std::printf("stop-and-hold (Bullet): stopped at x = %.3f m (ref 12.5), drift 7..12 s %.2e m\n",
              end.position.x, Distance(end.position, at7.position));
  EXPECT_NEAR(end.position.x, 12.5, 0.3);
  EXPECT_LT(std::abs(end.speed), 0.05);
  EXPECT_LT(Distance(end.position, at7.position), 0.02);
}

TEST(TrackingController, ResetClearsTheIntegral) {
  const Path path = Path::FromPolyline({{0.0, 0.0}, {100.0, 0.0}});
  const Trajectory ref = SampleAlongPath(path, 0.0, 10.0, 0.1, [](double t) {
    return MotionSample{1.0 * t, 1.0, 0.0, 0.0};
  });
  ControllerParams cp;
  cp.station_kp = 0.0;
  TrackingController c(cp, VehicleParams{});
  VehicleState s;  // 0.5 m/s slower than the reference: a = kp * 0.5 + ki * 0.5 m/s * time
  s.speed = 0.5;
  const double first = c.Compute(ref, s, 0.01).accel;
  EXPECT_NEAR(first, 0.5 + 0.1 * 0.005, 1e-12);
  for (int i = 0; i < 99; ++i) c.Compute(ref, s, 0.01);
  EXPECT_NEAR(c.Compute(ref, s, 0.01).accel, 0.5 + 0.1 * 0.505, 1e-12);  // 1.01 s of integral
  c.Reset();
  EXPECT_DOUBLE_EQ(c.Compute(ref, s, 0.01).accel, first);
}

TEST(TrackingController, SteersTowardThePathFromALateralOffset) {
  const Path path = Path::FromPolyline({{0.0, 0.0}, {100.0, 0.0}});
  const Trajectory ref = SampleAlongPath(path, 0.0, 10.0, 0.1, [](double t) {
    return MotionSample{5.0 * t, 5.0, 0.0, 0.0};
  });
  TrackingController c(ControllerParams{}, VehicleParams{});
  VehicleState s;
  s.speed = 5.0;
  s.position = {0.0, 1.0};  // 1 m left of the path: steer right
  const Controls u = c.Compute(ref, s, 0.01);
  EXPECT_LT(u.steer, 0.0);
  EXPECT_NEAR(c.errors().lateral, 1.0, 1e-12);
  // l = max(3, 2.5) = 3 m: kappa = -2 e / l^2 = -0.2222 1/m
  EXPECT_NEAR(u.steer, std::atan(-2.8 * 2.0 / 9.0), 1e-12);
}

}  // namespace
}  // namespace turnlab::vehicles
