#include "planner/baselines/potential_field.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "vehicles/vehicle_params.h"
#include "world/intersection.h"

namespace turnlab::planner {
namespace {

// An oncoming vehicle moving at constant speed along its lane; front bumper at station s.
struct CvVehicle {
  int id = 1;
  int lane = 0;
  double s = 0.0;      // [m] at t = 0
  double speed = 0.0;  // [m/s]
  VehicleBox box;
};

OncomingObservation Observe(const world::Intersection& x, const CvVehicle& v, double t) {
  const world::OncomingLane& lane = x.oncoming_lanes()[v.lane];
  OncomingObservation o;
  o.id = v.id;
  o.lane = v.lane;
  o.s = v.s + v.speed * t;
  o.box = v.box;
  o.state.t = t;
  o.state.position = lane.PositionAt(o.s - v.box.length / 2.0);
  o.state.yaw = std::atan2(lane.direction.y, lane.direction.x);
  o.state.speed = v.speed;
  return o;
}

// Closed-loop run with perfect tracking: every 0.1 s the ego takes the plan's state 0.1 s on.
struct Step {
  double t, s, v;
  PlanResult plan;
  std::optional<double> jerk;
};
std::vector<Step> RunClosedLoop(const world::Intersection& x, PotentialFieldPlanner& pf,
                                const std::vector<CvVehicle>& traffic, double t_end) {
  std::vector<Step> out;
  VehicleState ego = x.EgoStart(25.0, 8.0);
  const Path& path = x.nominal_path();
  double s_prev = path.Project(ego.position).s;
  for (double t = 0.0; t < t_end; t += 0.1) {
    PlanningSnapshot snap;
    snap.t = t;
    snap.ego = ego;
    for (const CvVehicle& v : traffic) snap.vehicles.push_back(Observe(x, v, t));
    PlanResult plan = pf.Plan(snap);
    out.push_back({t, s_prev, ego.speed, plan, pf.last_jerk()});
    const TrajectoryPoint next = plan.trajectory.At(t + 0.1);
    ego.t = t + 0.1;
    ego.position = next.position;
    ego.yaw = next.yaw;
    ego.speed = next.speed;
    ego.accel = next.accel;
    s_prev = next.s;
    if (s_prev > x.exit_line_s() + 25.0) break;
  }
  return out;
}

class PotentialFieldScene : public ::testing::Test {
 protected:
  vehicles::VehicleParams vehicle;
  world::Intersection x{world::IntersectionParams{}, vehicle.box(), vehicle.rear_overhang_m};
  PotentialFieldOptions options;
  double last_out() const {
    double s = 0.0;
    for (const auto& l : x.oncoming_lanes()) s = std::max(s, l.ego_out_s);
    return s;
  }
};

TEST(PotentialField, FieldAheadAndBehindMatchHandComputation) {
  PotentialFieldOptions o;
  o.amplitude = 2.0;
  o.sigma0_m = 2.0;
  o.k_v_s = 0.5;
  o.margin_m = 0.5;
  // vehicle at the origin heading south (-y) at 10 m/s, 2 m wide; ego 2 m wide: sigma_eta = 2.5
  const double yaw = -std::numbers::pi / 2.0;
  // ahead: 6 m south, 1 m east (its left): xi = 6, eta = 1, sigma_xi = 2 + 0.5 * 10 = 7
  // U = 2 exp(-36/98 - 1/12.5) = 2 exp(-0.4473469...) = 1.278644...
  EXPECT_NEAR(VehicleField(o, {1.0, -6.0}, {0.0, 0.0}, yaw, 10.0, 2.0, 2.0), 1.2786441, 1e-6);
  // behind: 3 m north: xi = -3, eta = 0, sigma_xi = sigma_0 = 2: U = 2 exp(-9/8) = 0.649305...
  EXPECT_NEAR(VehicleField(o, {0.0, 3.0}, {0.0, 0.0}, yaw, 10.0, 2.0, 2.0), 0.6493049, 1e-6);
  // the field is A at the vehicle's centre
  EXPECT_DOUBLE_EQ(VehicleField(o, {0.0, 0.0}, {0.0, 0.0}, yaw, 10.0, 2.0, 2.0), 2.0);
}

TEST(PotentialField, ConstantJerkRolloutIsTheCubic) {
  SpeedLimits lim;  // a in [-3, 2]
  // from rest, jerk 1 for 1 s: a = 1, v = 1/2, s = 1/6
  const auto m = ConstantJerkRollout(5.0, 0.0, 0.0, 1.0, lim, 1.0, 0.1);
  ASSERT_EQ(m.size(), 11u);
  EXPECT_NEAR(m.back().a, 1.0, 1e-12);
  EXPECT_NEAR(m.back().v, 0.5, 1e-12);
  EXPECT_NEAR(m.back().s, 5.0 + 1.0 / 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.back().jerk, 1.0);
  // jerk 4 saturates a_max = 2 after 0.5 s: v(1) = 0.5 + 2 * 0.5 = 1.5, jerk 0 after
  const auto sat = ConstantJerkRollout(0.0, 0.0, 0.0, 4.0, lim, 1.0, 0.1);
  EXPECT_NEAR(sat.back().a, 2.0, 1e-12);
  EXPECT_NEAR(sat.back().v, 1.5, 1e-12);
  EXPECT_NEAR(sat.back().jerk, 0.0, 1e-9);
  // braking from 1 m/s at a = -2 stops and stands (no reversing)
  const auto stop = ConstantJerkRollout(0.0, 1.0, -2.0, 0.0, lim, 2.0, 0.1);
  EXPECT_DOUBLE_EQ(stop.back().v, 0.0);
  EXPECT_NEAR(stop.back().s, 0.25, 1e-9);  // v^2 / (2 * 2)
}

TEST(PotentialField, InvalidOptionsAreRejectedByName) {
  vehicles::VehicleParams vp;
  const world::Intersection x(world::IntersectionParams{}, vp.box(), vp.rear_overhang_m);
  PotentialFieldOptions o;
  o.sigma0_m = 0.0;
  try {
    PotentialFieldPlanner pf(x, vp, o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sigma0_m"), std::string::npos) << e.what();
  }
}

TEST_F(PotentialFieldScene, JerkGridSpansTheLimitsAtQuarterSteps) {
  PotentialFieldPlanner pf(x, vehicle, options);
  const auto grid = pf.JerkGrid();
  ASSERT_EQ(grid.size(), 33u);  // -4, -3.75, ..., 4
  EXPECT_DOUBLE_EQ(grid.front(), -4.0);
  EXPECT_DOUBLE_EQ(grid.back(), 4.0);
  EXPECT_DOUBLE_EQ(grid[17] - grid[16], 0.25);
}

TEST_F(PotentialFieldScene, FreeRoadAcceleratesToDesiredSpeedAndCrosses) {
  PotentialFieldPlanner pf(x, vehicle, options);
  const auto run = RunClosedLoop(x, pf, {}, 40.0);
  ASSERT_FALSE(run.empty());
  EXPECT_GT(run.back().s, x.exit_line_s() + 20.0) << "the ego did not cross";
  double v_min = 1e9;
  for (const Step& st : run) {
    v_min = std::min(v_min, st.v);
    EXPECT_TRUE(st.plan.candidates.empty());
    EXPECT_TRUE(st.plan.predicted_preempt.empty());
  }
  EXPECT_GT(v_min, 3.0) << "it slowed for nothing";
  EXPECT_NEAR(run.back().v, options.desired_speed_mps, 0.3);
  EXPECT_EQ(run.back().plan.decision, PlanDecision::kGo);
}

TEST_F(PotentialFieldScene, SimultaneousArrivalMakesItSlowAndYieldBeforeTheLane) {
  // when the free-road ego enters the first conflict zone, and its least speed before
  double t_free = -1.0, v_free = 1e9;
  {
    PotentialFieldPlanner free(x, vehicle, options);
    for (const Step& st : RunClosedLoop(x, free, {}, 40.0)) {
      v_free = std::min(v_free, st.v);
      if (st.s >= x.oncoming_lanes()[0].ego_in_s) {
        t_free = st.t;
        break;
      }
    }
  }
  ASSERT_GT(t_free, 0.0);
  // a vehicle in lane 0 at 12 m/s reaching the zone at that instant
  const world::OncomingLane& lane = x.oncoming_lanes()[0];
  CvVehicle v;
  v.lane = 0;
  v.speed = 12.0;
  v.s = lane.zone_in_s - v.speed * t_free;
  PotentialFieldPlanner pf(x, vehicle, options);
  const auto run = RunClosedLoop(x, pf, {v}, 40.0);
  const double hold = x.hold_s(options.hold_margin_m);
  const double t_clear = (lane.zone_out_s + v.box.length - v.s) / v.speed;
  bool yielded = false, listed = false;
  double v_min = 1e9;
  for (const Step& st : run) {
    // slows before the hold point (with the shipped parameters it does not need to stop for a
    // single vehicle: 1.7 m/s, then it turns behind it)
    if (st.s <= hold) v_min = std::min(v_min, st.v);
    if (st.plan.decision == PlanDecision::kYield) yielded = true;
    for (const int id : st.plan.predicted_preempt) listed |= id == v.id;
    // never inside the vehicle's lane strip before its rear has cleared the zone
    if (st.t < t_clear) {
      EXPECT_LT(st.s, lane.ego_in_s) << "t = " << st.t;
    }
  }
  EXPECT_LT(v_min, 0.5 * v_free) << "it did not slow for the vehicle";
  EXPECT_TRUE(yielded);
  EXPECT_TRUE(listed) << "the vehicle was never predicted to pass first";
  EXPECT_GT(run.back().s, x.exit_line_s() + 20.0) << "it did not cross after the vehicle";
}

TEST_F(PotentialFieldScene, NeverStopsInsideALane) {
  // a platoon in every lane: whatever the ego does, past the hold point it keeps moving
  std::vector<CvVehicle> traffic;
  int id = 1;
  for (int l = 0; l < 3; ++l) {
    for (int k = 0; k < 6; ++k) {
      CvVehicle v;
      v.id = id++;
      v.lane = l;
      v.speed = 11.0 + l;
      v.s = x.oncoming_lanes()[l].zone_in_s - 30.0 - 45.0 * k - 7.0 * l;
      traffic.push_back(v);
    }
  }
  PotentialFieldPlanner pf(x, vehicle, options);
  const auto run = RunClosedLoop(x, pf, traffic, 60.0);
  const double hold = x.hold_s(options.hold_margin_m);
  for (const Step& st : run) {
    if (st.s > hold + options.commit_tolerance_m && st.s < last_out()) {
      EXPECT_GT(st.v, 0.5) << "stopped inside a lane at t = " << st.t << ", s = " << st.s;
      EXPECT_EQ(st.plan.decision, PlanDecision::kGo) << "t = " << st.t;
    }
  }
  EXPECT_GT(run.back().s, x.exit_line_s()) << "the ego never crossed";
}

TEST_F(PotentialFieldScene, CommittedEgoContinuesThroughAnArrivingVehicle) {
  // the ego just past the hold point at 3 m/s; a vehicle about to reach the second lane's zone
  PotentialFieldPlanner pf(x, vehicle, options);
  const double hold = x.hold_s(options.hold_margin_m);
  PlanningSnapshot snap;
  const PathPoint p = x.nominal_path().At(hold + 0.5);
  snap.ego.position = p.position;
  snap.ego.yaw = p.heading;
  snap.ego.speed = 3.0;
  CvVehicle v;
  v.lane = 1;
  v.speed = 12.0;
  v.s = x.oncoming_lanes()[1].zone_in_s - 15.0;
  snap.vehicles.push_back(Observe(x, v, 0.0));
  const PlanResult r = pf.Plan(snap);
  EXPECT_EQ(r.decision, PlanDecision::kGo);
  for (const TrajectoryPoint& q : r.trajectory.points) {
    if (q.s < last_out()) {
      EXPECT_TRUE(q.speed >= options.v_c_min_mps || q.accel > 0.0)
          << "t = " << q.t << " v = " << q.speed << " a = " << q.accel;
    }
  }
  EXPECT_GT(r.trajectory.points.back().s, last_out());
}

TEST_F(PotentialFieldScene, ChosenJerkIsOnTheGridWithinLimits) {
  std::vector<CvVehicle> traffic;
  for (int k = 0; k < 4; ++k) {
    CvVehicle v;
    v.id = k + 1;
    v.lane = k % 3;
    v.speed = 12.0;
    v.s = x.oncoming_lanes()[v.lane].zone_in_s - 40.0 - 30.0 * k;
    traffic.push_back(v);
  }
  PotentialFieldPlanner pf(x, vehicle, options);
  const auto run = RunClosedLoop(x, pf, traffic, 40.0);
  int chosen = 0;
  for (const Step& st : run) {
    if (!st.jerk) continue;
    ++chosen;
    const double j = *st.jerk;
    EXPECT_GE(j, options.limits.jerk_min);
    EXPECT_LE(j, options.limits.jerk_max);
    const double steps = (j - options.limits.jerk_min) / options.jerk_step_mps3;
    EXPECT_NEAR(steps, std::round(steps), 1e-9) << "jerk " << j << " off the grid";
    // the plan's first 3 s apply it (or saturate the acceleration, or stand), accelerations
    // within limits
    double v_prev = 0.0;
    for (const TrajectoryPoint& q : st.plan.trajectory.points) {
      if (q.t > st.t + options.horizon_s + 1e-9) break;
      const bool moving = q.speed > 0.05 && v_prev > 0.05;  // a stop resets a to 0 in a step
      v_prev = q.speed;
      EXPECT_GE(q.accel, options.limits.a_min - 1e-9);
      EXPECT_LE(q.accel, options.limits.a_max + 1e-9);
      if (moving && q.t > st.t + 1e-9) {
        EXPECT_TRUE(std::abs(q.jerk - j) < 1e-6 || std::abs(q.jerk) <= std::abs(j) + 1e-6)
            << "t = " << q.t << " jerk " << q.jerk << " chosen " << j;
      }
    }
  }
  EXPECT_GT(chosen, static_cast<int>(run.size()) / 2);
}

}  // namespace
}  // namespace turnlab::planner
