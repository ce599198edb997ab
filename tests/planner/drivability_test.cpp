#include "planner/drivability.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "common/angles.h"
#include "planner/icmp/bezier_path.h"
#include "planner/icmp/quintic_speed.h"
#include "vehicles/kinematic_bicycle.h"

namespace turnlab::planner {
namespace {

using vehicles::VehicleParams;

constexpr double kDt = 0.1;  // [s] plan spacing

// A left-turn arc of radius `radius` [m] from the origin heading +x, driven at `speed` [m/s]
// for `duration` [s]: exact positions, headings and curvature every 0.1 s, and a densely
// sampled path for the tracking controller.
Trajectory LeftArc(double radius, double speed, double duration) {
  auto pose_at = [radius](double s) {
    const double th = s / radius;
    return std::pair{Vec2{radius * std::sin(th), radius * (1.0 - std::cos(th))}, th};
  };
  Trajectory traj;
  const double length = speed * duration + 5.0;
  const int n = static_cast<int>(length / 0.05);
  std::vector<PathPoint> pts;
  for (int i = 0; i <= n; ++i) {
    const double s = length * i / n;
    const auto [p, th] = pose_at(s);
    pts.push_back({p, s, th, 1.0 / radius});
  }
  traj.path = Path(pts);
  const int m = static_cast<int>(std::lround(duration / kDt));
  for (int k = 0; k <= m; ++k) {
    const double t = k * kDt, s = speed * t;
    const auto [p, th] = pose_at(s);
    traj.points.push_back({t, s, p, th, 1.0 / radius, speed, 0.0, 0.0});
  }
  return traj;
}

// A straight along +x up to station `s_jump` [m], then a left arc of curvature `kappa` [1/m],
// at constant `speed`, with exact poses every 0.1 s.
Trajectory StraightThenArc(double s_jump, double kappa, double speed, double duration) {
  auto point_at = [=](double s) {
    if (s < s_jump) return PathPoint{{s, 0.0}, s, 0.0, 0.0};
    const double th = kappa * (s - s_jump);
    return PathPoint{{s_jump + std::sin(th) / kappa, (1.0 - std::cos(th)) / kappa}, s, th, kappa};
  };
  Trajectory traj;
  std::vector<PathPoint> pts;
  const double length = speed * duration + 2.0;
  for (double s = 0.0; s <= length; s += 0.05) pts.push_back(point_at(s));
  traj.path = Path(pts);
  const int m = static_cast<int>(std::lround(duration / kDt));
  for (int k = 0; k <= m; ++k) {
    const double t = k * kDt;
    const PathPoint p = point_at(speed * t);
    traj.points.push_back({t, p.s, p.position, p.heading, p.curvature, speed, 0.0, 0.0});
  }
  return traj;
}

// Inputs held over one 0.1 s step: acceleration and a constant steer rate.
struct StepInput {
  double accel = 0.0;       // [m/s^2]
  double steer_rate = 0.0;  // [rad/s]
};

// A plan driven exactly by the kinematic bicycle (StepKinematicBicycle, vehicles/) from `start`
// under `inputs`: the steer moves at exactly steer_rate over each step (the model's rate limit is
// set to |steer_rate|), curvature tan(steer) / L, station the distance covered.
Trajectory DrivenByBicycle(const VehicleState& start, const std::vector<StepInput>& inputs,
                           const VehicleParams& vp) {
  Trajectory traj;
  VehicleState s = start;
  double station = 0.0;
  std::vector<Vec2> polyline{s.position};
  traj.points.push_back(
      {s.t, 0.0, s.position, s.yaw, std::tan(s.steer) / vp.wheelbase_m, s.speed, 0.0, 0.0});
  for (const StepInput& u : inputs) {
    VehicleParams p = vp;
    p.max_steer_rate_radps = std::max(std::abs(u.steer_rate), 1e-9);
    const VehicleState next =
        vehicles::StepKinematicBicycle(s, {u.accel, s.steer + u.steer_rate * kDt}, p, kDt);
    const double a = std::clamp(u.accel, -vp.max_decel_mps2, p.max_accel_mps2);
    station += s.speed * kDt + 0.5 * a * kDt * kDt;  // no stop in these plans
    traj.points.push_back({next.t, station, next.position, next.yaw,
                           std::tan(next.steer) / vp.wheelbase_m, next.speed, next.accel, 0.0});
    polyline.push_back(next.position);
    s = next;
  }
  traj.path = Path::FromPolyline(polyline);
  return traj;
}

// A steer ramp at `rate` [rad/s] from 0 to `steer_end` [rad], then held, at speed `v` [m/s].
Trajectory SteerRamp(double rate, double steer_end, double v, double duration,
                     const VehicleParams& vp) {
  VehicleState start;
  start.speed = v;
  std::vector<StepInput> inputs;
  double steer = 0.0;
  for (int k = 0; k < static_cast<int>(std::lround(duration / kDt)); ++k) {
    const double next = std::min(steer_end, steer + rate * kDt);
    inputs.push_back({0.0, (next - steer) / kDt});
    steer = next;
  }
  return DrivenByBicycle(start, inputs, vp);
}

TEST(Drivability, DefaultOptionsAreValidAndBadOnesNameTheField) {
  EXPECT_TRUE(DrivabilityOptions{}.Validate().empty());
  DrivabilityOptions o;
  o.position_tol_m = 0.0;
  const auto errors = o.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("position_tol_m = 0"), std::string::npos) << errors[0];

  DrivabilityOptions slow;
  slow.pair_dt_s = 0.5;
  slow.max_steer_rate_radps = 0.5;  // 0.25 rad per pair: beyond the model's accuracy rule
  ASSERT_EQ(slow.Validate().size(), 1u);
  EXPECT_NE(slow.Validate()[0].find("max_steer_rate_radps * pair_dt_s"), std::string::npos);
  EXPECT_THROW(KinematicBicycleChecker(VehicleParams{}, slow), std::invalid_argument);
  EXPECT_THROW(MakeVehicleModelChecker(o, VehicleParams{}), std::invalid_argument);
  VehicleParams bad_car;
  bad_car.wheelbase_m = -1.0;
  EXPECT_THROW(KinematicBicycleChecker(bad_car, {}), std::invalid_argument);
}

TEST(Drivability, MakeCheckerPicksTheModelByName) {
  DrivabilityOptions o;
  EXPECT_EQ(MakeVehicleModelChecker(o, VehicleParams{})->name(), "kinematic");
  o.model = DrivabilityModel::kBullet;
  EXPECT_EQ(MakeVehicleModelChecker(o, VehicleParams{})->name(), "bullet");
}

TEST(Drivability, KinematicAcceptsGentleLeftArcOfRadius15At5Mps) {
  // on a constant arc the planned steer atan(L / R) held with a = 0 reproduces every next state
  const Trajectory plan = LeftArc(15.0, 5.0, 10.0);
  const DrivabilityReport r = CheckDrivability(plan, VehicleParams{});
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_EQ(r.pairs_checked, 100);
  EXPECT_EQ(r.failed_pairs, 0);
  EXPECT_EQ(r.first_failed_pair, -1);
  EXPECT_LT(r.worst_position_error_m, 1e-5);
  EXPECT_LT(r.worst_heading_error_rad, 1e-6);
  EXPECT_LT(r.worst_steer_error_rad, 1e-6);
  EXPECT_LT(r.worst_speed_error_mps, 1e-6);
  EXPECT_NEAR(r.worst.accel, 0.0, 1e-3);
  EXPECT_NEAR(r.worst.steer_rate, 0.0, 1e-4);
  EXPECT_NE(r.message.find("drivable, 100 pairs"), std::string::npos) << r.message;
}

TEST(Drivability, KinematicRejectsCurvatureJumpFrom0To0_3AndNamesThePair) {
  // the jump lies at s = 10.25 m, t = 2.05 s, inside pair 20 = [2.0, 2.1] s: the plan turns
  // 0.3 * 0.25 = 0.075 rad there, the car from steer 0 at 0.5 rad/s at most
  // v r dt^2 / (2 L) = 5 * 0.5 * 0.01 / 5.6 = 0.00446 rad: heading error 0.0705 rad, and the
  // end steer falls short of atan(2.8 * 0.3) = 0.6987 rad by 0.6987 - 0.05 = 0.6487 rad
  const Trajectory plan = StraightThenArc(10.25, 0.3, 5.0, 4.0);
  const DrivabilityReport r = CheckDrivability(plan, VehicleParams{});
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.first_failed_pair, 20);
  EXPECT_EQ(r.worst_pair, 20);
  EXPECT_NEAR(r.t_from, 2.0, 1e-9);
  EXPECT_NEAR(r.t_to, 2.1, 1e-9);
  EXPECT_NEAR(r.worst.heading_rad, 0.075 - 0.00446, 2e-4);
  EXPECT_NEAR(r.worst.steer_rad, std::atan(2.8 * 0.3) - 0.05, 1e-6);
  EXPECT_NEAR(r.worst.steer_rate, 0.5, 1e-4);
  // every later pair fails too: 0.3 1/m needs more than max_steer_rad (tan(35 deg) / 2.8 =
  // 0.25 1/m), so the car turns 0.25 * 0.5 = 0.125 rad per pair against the plan's 0.15 rad
  EXPECT_EQ(r.failed_pairs, 40 - 20);
  EXPECT_NE(r.message.find("pair 20 (t 2.00 -> 2.10 s)"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("heading error 0.07"), std::string::npos) << r.message;

  // without the steer term the heading error alone still rejects it, with the same pair
  DrivabilityOptions o;
  o.check_steer = false;
  const DrivabilityReport h = CheckDrivability(plan, VehicleParams{}, o);
  EXPECT_FALSE(h.passed);
  EXPECT_EQ(h.first_failed_pair, 20);
  EXPECT_NEAR(h.worst.heading_rad, 0.075 - 0.00446, 2e-4);
  // a later pair: holding speed it misses by 0.025 rad; accelerating trades some of that for
  // position error, but not enough
  const PairError later = MinPairError(plan.points[25], plan.points[26], VehicleParams{}, o);
  EXPECT_GT(later.heading_rad, 0.02);
  EXPECT_LT(later.heading_rad, 0.15 - 0.125 + 1e-4);
  EXPECT_GT(later.score, 1.0);
}

TEST(Drivability, KinematicRejectsSteerRamp2RadpsByItsSteerError) {
  // steer ramps at 2 rad/s to 0.4 rad: the car reaches delta_k + 0.05 rad, the plan
  // delta_k + 0.2 rad, so each full ramp pair misses by 0.15 rad
  const VehicleParams vp;
  const Trajectory plan = SteerRamp(2.0, 0.4, 5.0, 3.0, vp);
  const DrivabilityReport r = CheckDrivability(plan, vp);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.first_failed_pair, 0);
  EXPECT_EQ(r.failed_pairs, 2);  // pairs 0 and 1 ramp 0.2 rad each; pair 2 the last 0.0 rad
  EXPECT_NEAR(r.worst.steer_rad, 0.15, 1e-6);
  EXPECT_NE(r.message.find("steer error 0.15"), std::string::npos) << r.message;
}

TEST(Drivability, PositionAndHeadingAloneMissASteerRateExcessAt5MpsButNotAt10Mps) {
  // the heading shortfall per pair is about (2 - 0.5) v dt^2 / (2 L) sec^2(delta):
  // 0.0134 rad at 5 m/s (under 0.02: passes), 0.027 rad at 10 m/s (fails)
  const VehicleParams vp;
  DrivabilityOptions o;
  o.check_steer = false;
  const DrivabilityReport slow = CheckDrivability(SteerRamp(2.0, 0.4, 5.0, 3.0, vp), vp, o);
  EXPECT_TRUE(slow.passed) << slow.message;
  EXPECT_NEAR(slow.worst_heading_error_rad, 0.0134, 0.002);
  const DrivabilityReport fast = CheckDrivability(SteerRamp(2.0, 0.4, 10.0, 3.0, vp), vp, o);
  EXPECT_FALSE(fast.passed);
  EXPECT_GT(fast.worst.heading_rad, 0.02);
  EXPECT_EQ(fast.first_failed_pair, 0);
}

TEST(Drivability, KinematicRejectsAccelerationBeyondTheLimitByItsSpeedError) {
  // a plan accelerating at 5 m/s^2 for a car limited to 3: speed error (5 - 3) * 0.1 = 0.2 m/s
  // per pair, while the position shortfall (5 - 3) * dt^2 / 2 = 0.01 m stays under 0.1 m
  VehicleParams strong;
  strong.max_accel_mps2 = 5.0;
  VehicleState start;
  start.speed = 4.0;
  const Trajectory plan = DrivenByBicycle(start, std::vector<StepInput>(20, {5.0, 0.0}), strong);
  const DrivabilityReport r = CheckDrivability(plan, VehicleParams{});
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.failed_pairs, 20);
  EXPECT_NEAR(r.worst.speed_mps, 0.2, 1e-4);
  EXPECT_NEAR(r.worst.accel, 3.0, 1e-9);
  EXPECT_NEAR(r.worst.position_m, 0.01, 1e-4);
  DrivabilityOptions o;
  o.check_speed = false;
  EXPECT_TRUE(CheckDrivability(plan, VehicleParams{}, o).passed);
}

TEST(Drivability, PlanDrivenByTheKinematicModelPassesWithNearZeroErrorAndItsInputsAreRecovered) {
  const VehicleParams vp;
  VehicleState start;
  start.position = {3.0, -2.0};
  start.yaw = 0.4;
  start.speed = 6.0;
  start.steer = 0.05;
  std::vector<StepInput> inputs;
  for (int k = 0; k < 100; ++k) {
    // admissible: |a| within [-8, 3], |r| <= 0.5, steer stays within +-0.61 rad
    const double a = k < 30 ? 1.0 : (k < 60 ? -0.5 : 0.2 * std::sin(0.3 * k));
    const double r = 0.45 * std::sin(0.17 * k + 0.3);
    inputs.push_back({a, r});
  }
  const Trajectory plan = DrivenByBicycle(start, inputs, vp);
  const DrivabilityReport rep = CheckDrivability(plan, vp);
  EXPECT_TRUE(rep.passed) << rep.message;
  EXPECT_EQ(rep.pairs_checked, 100);
  EXPECT_LT(rep.worst_position_error_m, 1e-5);
  EXPECT_LT(rep.worst_heading_error_rad, 1e-5);
  EXPECT_LT(rep.worst_steer_error_rad, 1e-5);
  EXPECT_LT(rep.worst_speed_error_mps, 1e-5);
  for (int k : {0, 29, 30, 59, 77, 99}) {
    const PairError e = MinPairError(plan.points[k], plan.points[k + 1], vp, {});
    EXPECT_NEAR(e.accel, inputs[k].accel, 1e-3) << "pair " << k;
    EXPECT_NEAR(e.steer_rate, inputs[k].steer_rate, 1e-3) << "pair " << k;
  }
}

TEST(Drivability, FeasibleSteerRateAtTheLimitPassesAndJustBeyondFails) {
  // 0.5 rad/s is admissible (steer error 0); 0.8 rad/s misses by (0.8 - 0.5) * 0.1 = 0.03 rad
  const VehicleParams vp;
  EXPECT_TRUE(CheckDrivability(SteerRamp(0.5, 0.3, 6.0, 2.0, vp), vp).passed);
  const DrivabilityReport r = CheckDrivability(SteerRamp(0.8, 0.3, 6.0, 2.0, vp), vp);
  EXPECT_FALSE(r.passed);
  EXPECT_NEAR(r.worst.steer_rad, 0.03, 1e-6);
}

TEST(Drivability, PlanWithRampThenHoldSteeringPasses) {
  // the actuator's natural steering (ramp at 0.5 rad/s to a target 0.02 rad away, reached after
  // 0.04 s, then held) is not a constant rate over the pair: the solver must find a nearby
  // constant-rate input (Gauss-Newton path); the residual is a small heading and steer error
  VehicleParams vp;
  vp.max_steer_rate_radps = 0.5;
  VehicleState s;
  s.speed = 6.0;
  Trajectory plan;
  plan.points.push_back({0.0, 0.0, s.position, s.yaw, 0.0, s.speed, 0.0, 0.0});
  double station = 0.0;
  for (int k = 0; k < 40; ++k) {
    const double target = 0.02 * (k < 20 ? k + 1 : 40 - k);
    const VehicleState n = vehicles::StepKinematicBicycle(s, {0.5, target}, vp, kDt);
    station += s.speed * kDt + 0.5 * 0.5 * kDt * kDt;
    plan.points.push_back(
        {n.t, station, n.position, n.yaw, std::tan(n.steer) / vp.wheelbase_m, n.speed, 0.5, 0.0});
    s = n;
  }
  const DrivabilityReport r = CheckDrivability(plan, vp);
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_LT(r.worst_heading_error_rad, 0.005);
  EXPECT_LT(r.worst_position_error_m, 0.01);
  EXPECT_LT(r.worst.score, 0.5);
}

TEST(Drivability, PlannerLikeLeftTurnPassesAndTheSameTurnFiveTimesFasterFails) {
  // a Bezier approach (planner/bezier_path) to P_c and a quintic speed profile
  // (planner/quintic_speed) sampled at 0.1 s, as the ICMP planner builds them
  BezierPathRequest req;
  req.start = {0.0, 0.0};
  req.start_heading = 0.0;
  req.conflict_point = {14.0, 7.0};
  req.destination = {17.0, 18.0};
  req.exit_heading = kPi / 2.0;
  req.initial_curvature = 0.0;
  const BezierPathResult path = PlanBezierPath(req);
  ASSERT_EQ(path.status, PathStatus::kOk) << path.message;
  auto plan_in = [&](double duration, double v0, double v_end) {
    SpeedPlan sp;
    sp.Append(FitQuintic(v0, 0.0, path.conflict_station, duration, v_end));
    return SampleTrajectory(sp, path.path, 0.0, kDt);
  };
  const DrivabilityReport ok = CheckDrivability(plan_in(4.0, 5.0, 4.0), VehicleParams{});
  std::printf("planner-like turn: %s\n", ok.message.c_str());
  EXPECT_TRUE(ok.passed) << ok.message;
  // five times the speed: the steering must change five times faster along the same path
  // (about 1 rad/s where the base plan needs 0.2 rad/s)
  const DrivabilityReport fast = CheckDrivability(plan_in(0.8, 25.0, 20.0), VehicleParams{});
  std::printf("the same turn, 5x faster: %s\n", fast.message.c_str());
  EXPECT_FALSE(fast.passed);
  EXPECT_GT(fast.worst.steer_rad, 0.02);
}

TEST(Drivability, StopAtFirstFailureChecksNoFurtherPairs) {
  DrivabilityOptions o;
  o.stop_at_first_failure = true;
  const DrivabilityReport r =
      CheckDrivability(StraightThenArc(10.25, 0.3, 5.0, 4.0), VehicleParams{}, o);
  EXPECT_FALSE(r.passed);
  EXPECT_EQ(r.pairs_checked, 21);
  EXPECT_EQ(r.failed_pairs, 1);
}

TEST(Drivability, ShortAndNonFinitePlans) {
  Trajectory one = LeftArc(15.0, 5.0, 0.0);
  ASSERT_EQ(one.points.size(), 1u);
  const DrivabilityReport r1 = CheckDrivability(one, VehicleParams{});
  EXPECT_TRUE(r1.passed);
  EXPECT_EQ(r1.pairs_checked, 0);

  Trajectory bad = LeftArc(15.0, 5.0, 2.0);
  bad.points[7].yaw = std::numeric_limits<double>::quiet_NaN();
  const DrivabilityReport r2 = CheckDrivability(bad, VehicleParams{});
  EXPECT_FALSE(r2.passed);
  EXPECT_NE(r2.message.find("plan state 7 is not finite"), std::string::npos) << r2.message;
}

TEST(Drivability, PairsFollowPairDtAndEndAtThePlansLastTime) {
  // a plan of 2.05 s with 0.1 s samples except the last, 0.05 s: 20 + 1 pairs
  Trajectory plan = LeftArc(15.0, 5.0, 2.1);
  const TrajectoryPoint mid = plan.At(2.05);
  plan.points.back() = mid;
  const DrivabilityReport r = CheckDrivability(plan, VehicleParams{});
  EXPECT_EQ(r.pairs_checked, 21);
  DrivabilityOptions o;
  o.pair_dt_s = 0.2;  // coarser pairs over the same plan: 10 + 1
  EXPECT_EQ(CheckDrivability(plan, VehicleParams{}, o).pairs_checked, 11);
}

TEST(Drivability, BulletPassesGentleArcOfRadius15At5Mps) {
  DrivabilityOptions o;
  o.model = DrivabilityModel::kBullet;
  const DrivabilityReport r = CheckDrivability(LeftArc(15.0, 5.0, 6.0), VehicleParams{}, o);
  std::printf("Bullet, R 15 m at 5 m/s: %s\n", r.message.c_str());
  EXPECT_TRUE(r.passed) << r.message;
  EXPECT_EQ(r.model, "bullet");
  EXPECT_EQ(r.pairs_checked, 60);
  EXPECT_LT(r.worst_position_error_m, 0.15);
}

TEST(Drivability, BulletFlagsArcOfRadius10At9MpsWhereTheCarDriftsBeyondTheMargin) {
  // 8.1 m/s^2 of lateral acceleration: within the tyres' ~1 g, but the car slips and lags, and
  // its position error (~0.27 m by the end of 6 s) exceeds the 0.2 m margin of the TTC boxes;
  // the kinematic check passes it
  const Trajectory plan = LeftArc(10.0, 9.0, 6.0);
  EXPECT_TRUE(CheckDrivability(plan, VehicleParams{}).passed);
  DrivabilityOptions o;
  o.model = DrivabilityModel::kBullet;
  const DrivabilityReport r = CheckDrivability(plan, VehicleParams{}, o);
  std::printf("Bullet, R 10 m at 9 m/s: %s\n", r.message.c_str());
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.worst_position_error_m, 0.2);
  EXPECT_LT(r.worst_position_error_m, 1.0);
  EXPECT_NE(r.message.find("position error"), std::string::npos) << r.message;
  // a gentler speed on the same arc (5 m/s, 2.5 m/s^2) passes
  EXPECT_TRUE(CheckDrivability(LeftArc(10.0, 5.0, 6.0), VehicleParams{}, o).passed);
}

TEST(Drivability, BulletFlagsArcOfRadius10At11MpsBeyondTyreFriction) {
  // 11^2 / 10 = 12.1 m/s^2 of lateral acceleration, beyond the car's ~1 g (tyre_friction 1.0,
  // docs/dependencies.md); the kinematic model finds it drivable (its pairs know no tyres), the
  // Bullet car slides out of the turn
  const Trajectory plan = LeftArc(10.0, 11.0, 6.0);
  EXPECT_TRUE(CheckDrivability(plan, VehicleParams{}).passed);
  DrivabilityOptions o;
  o.model = DrivabilityModel::kBullet;
  const DrivabilityReport r = CheckDrivability(plan, VehicleParams{}, o);
  std::printf("Bullet, R 10 m at 11 m/s: %s\n", r.message.c_str());
  EXPECT_FALSE(r.passed);
  EXPECT_GT(r.worst_position_error_m, 1.0);
  EXPECT_GE(r.first_failed_pair, 0);
  EXPECT_NE(r.message.find("not drivable"), std::string::npos);
}

}  // namespace
}  // namespace turnlab::planner
