// The ICMP cycle as named steps (planner/icmp/icmp_planner.cpp): every step is timed into the
// plan, and every rejected candidate says which step rejected it and why, as data.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "planner/icmp/icmp_planner.h"
#include "tests/planner/icmp/icmp_scenes.h"
#include "world/intersection.h"

namespace turnlab::planner {
namespace {

using Scene = testing::IcmpScene;

// The ego `before` metres short of the hold point at `speed`, and vehicles given as (lane,
// seconds to its conflict zone at 12 m/s), ids 1, 2, ...
PlanningSnapshot Approach(const Scene& s, double before, double speed,
                          const std::vector<std::pair<int, double>>& vehicles) {
  PlanningSnapshot snap =
      testing::EgoOnNominalPath(s, 5.0, s.x.hold_s(s.options.hold_margin_m) - before, speed);
  int id = 1;
  for (const auto& [lane, arrival] : vehicles) {
    snap.vehicles.push_back(testing::Arriving(s, snap.t, id++, lane, arrival));
  }
  return snap;
}

// `first` `dt` seconds on: the ego where the GO plan `go` has it, vehicle 1 (in lane 0) on at
// its 12 m/s with acceleration `accel`.
PlanningSnapshot Later(const Scene& s, const PlanningSnapshot& first, const PlanResult& go,
                       double dt, double accel) {
  PlanningSnapshot snap = first;
  snap.t = first.t + dt;
  const TrajectoryPoint q = go.trajectory.At(snap.t);
  snap.ego.t = snap.t;
  snap.ego.position = q.position;
  snap.ego.yaw = q.yaw;
  snap.ego.speed = q.speed;
  snap.ego.accel = q.accel;
  OncomingObservation& v = snap.vehicles[0];
  v.state.t = snap.t;
  v.s += 12.0 * dt;
  v.state.position = s.x.oncoming_lanes()[0].PositionAt(v.s - v.box.length / 2.0);
  v.state.accel = accel;
  return snap;
}

TEST(IcmpSteps, EveryStepOfTheCycleIsTimedInOrder) {
  const Scene s;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  const PlanResult r = planner.Plan(Approach(s, 15.0, 8.0, {}));
  const std::vector<std::string> expected = {
      "observe",        "vehicles",        "rolling_safety", "select_candidates",
      "predict",        "conflict_points", "time_bounds",    "paths",
      "speed_profiles", "checks",          "keep_previous",  "decide"};
  ASSERT_EQ(r.step_times.size(), expected.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(r.step_times[i].step, expected[i]);
    EXPECT_GE(r.step_times[i].ms, 0.0);
    sum += r.step_times[i].ms;
  }
  EXPECT_GT(sum, 0.0);
  // an empty road: one attempt without a candidate, feasible, no rejection
  EXPECT_EQ(r.decision, PlanDecision::kGo) << r.message;
  ASSERT_EQ(r.candidates.size(), 1u);
  EXPECT_EQ(r.candidates[0].vehicle_id, 0);
  EXPECT_FALSE(r.candidates[0].rejection.rejected());
  EXPECT_EQ(r.candidates[0].reason, "");
}

TEST(IcmpSteps, ARejectedCandidateNamesItsStepReasonAndVehicle) {
  const Scene s;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  // standing at the hold point; a vehicle 1 s from lane 0 (committed: an obstacle), and one 2 s
  // behind it in the same lane (the candidate): the first must clear before the ego enters
  const PlanResult r = planner.Plan(Approach(s, 0.0, 0.0, {{0, 1.0}, {0, 3.0}}));
  ASSERT_FALSE(r.candidates.empty());
  for (const CandidateRecord& c : r.candidates) {
    EXPECT_EQ(c.reason, c.rejection.Message());
    if (c.feasible) continue;
    EXPECT_NE(c.rejection.step, PlanStep::kNone) << c.reason;
    if (c.rejection.reason == RejectReason::kTfNotBelowTp) {
      EXPECT_GE(c.rejection.a, std::min(c.rejection.b, s.options.t_max_s)) << c.reason;
      EXPECT_EQ(c.rejection.vehicle, c.vehicle_id);
    }
    if (c.rejection.reason == RejectReason::kPetToObstacle) {
      EXPECT_LT(c.rejection.a, c.rejection.b + s.options.t_pet_min_s) << c.reason;
    }
  }
}

TEST(IcmpSteps, ABlockedLaneRejectsTheCandidateBeforeAnyPathWithTfAgainstTp) {
  const Scene s;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
  // lane 0: a vehicle standing in its conflict zone (an obstacle that never clears it) and the
  // candidate 4 s out in lane 1: T_f is beyond every T_p, so no path is built
  PlanningSnapshot snap = Approach(s, 0.0, 0.0, {{0, 1.0}, {1, 4.0}});
  OncomingObservation& blocker = snap.vehicles[0];
  const world::OncomingLane& lane0 = s.x.oncoming_lanes()[0];
  blocker.s = lane0.zone_in_s + 1.0;
  blocker.state.position = lane0.PositionAt(blocker.s - blocker.box.length / 2.0);
  blocker.state.speed = 0.0;
  const PlanResult r = planner.Plan(snap);
  ASSERT_FALSE(r.candidates.empty());
  const CandidateRecord& c = r.candidates.front();
  EXPECT_EQ(c.vehicle_id, 2);
  EXPECT_FALSE(c.feasible);
  EXPECT_EQ(c.rejection.step, PlanStep::kTimeBounds) << c.reason;
  EXPECT_EQ(c.rejection.reason, RejectReason::kTfNotBelowTp) << c.reason;
  EXPECT_EQ(c.rejection.vehicle, 2);
  EXPECT_GE(c.rejection.a, c.rejection.b) << c.reason;
  EXPECT_EQ(r.decision, PlanDecision::kYield);
}

TEST(IcmpSteps, FromTheHoldPointALaneZeroPointIsReachableAlongTheTurnsTangent) {
  // standing at the hold point, a vehicle 8 s from lane 0: the hook toward D needs more
  // curvature than the car has (design.md, ICMP step 5); the turn's own tangent does not
  Scene hook;
  hook.options.path_tangent = PathTangent::kTowardD;
  Scene turn;
  turn.options.path_tangent = PathTangent::kTurn;
  IcmpPlanner a(hook.x, hook.vehicle, hook.controller, hook.options, ConflictModels{});
  IcmpPlanner b(turn.x, turn.vehicle, turn.controller, turn.options, ConflictModels{});
  const PlanResult with_hook = a.Plan(Approach(hook, 0.0, 0.0, {{0, 8.0}}));
  const PlanResult with_turn = b.Plan(Approach(turn, 0.0, 0.0, {{0, 8.0}}));
  ASSERT_EQ(with_hook.candidates.size(), 1u);
  ASSERT_EQ(with_turn.candidates.size(), 1u);
  EXPECT_FALSE(with_hook.candidates[0].feasible);
  EXPECT_EQ(with_hook.candidates[0].rejection.step, PlanStep::kPath)
      << with_hook.candidates[0].reason;
  EXPECT_TRUE(with_turn.candidates[0].feasible) << with_turn.candidates[0].reason;
  EXPECT_EQ(with_turn.decision, PlanDecision::kGo);
}

TEST(IcmpSteps, WithTheGmmsTheLanesNominalCrossingIsAlwaysAConflictPoint) {
  Scene s;
  s.options.conflict_model = ConflictModel::kGmm;
  IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, DefaultConflictModels());
  // 30 m up the approach at 8 m/s, one vehicle 6 s from lane 0
  const PlanResult r = planner.Plan(Approach(s, 30.0, 8.0, {{0, 6.0}}));
  ASSERT_FALSE(r.candidates.empty());
  const Vec2 nominal = s.x.oncoming_lanes()[0].conflict_point;
  bool found = false;
  for (const Vec2& p : r.candidates[0].conflict_points) found |= Distance(p, nominal) < 1e-6;
  EXPECT_TRUE(found) << r.candidates[0].conflict_points.size() << " points";
}

TEST(IcmpSteps, AGapThatNeedsTwoVehiclesToYieldIsPlannedWithBothAsCooperating) {
  // 10 m short of the hold point at 5 m/s: a vehicle 4.5 s from lane 0 and one 5.5 s from lane 2.
  // Going before the first leaves the far lane less than t_PET,min before the second arrives at
  // its current speed, but passes its crossing within its own T_p: one cooperating vehicle per
  // plan yields, two go (design.md, ICMP step 10)
  Scene single;
  single.options.cooperation = Cooperation::kSingle;
  const Scene multi;
  IcmpPlanner one(single.x, single.vehicle, single.controller, single.options, ConflictModels{});
  IcmpPlanner two(multi.x, multi.vehicle, multi.controller, multi.options, ConflictModels{});
  const PlanResult r1 = one.Plan(Approach(single, 10.0, 5.0, {{0, 4.5}, {2, 5.5}}));
  const PlanResult r2 = two.Plan(Approach(multi, 10.0, 5.0, {{0, 4.5}, {2, 5.5}}));

  EXPECT_EQ(r1.decision, PlanDecision::kYield);
  ASSERT_FALSE(r1.candidates.empty());
  EXPECT_EQ(r1.candidates[0].rejection.reason, RejectReason::kPetToLaterVehicle)
      << r1.candidates[0].reason;
  EXPECT_EQ(r1.candidates[0].rejection.vehicle, 2);

  EXPECT_EQ(r2.decision, PlanDecision::kGo) << r2.message;
  EXPECT_EQ(r2.cooperating_vehicle, 1);
  EXPECT_EQ(r2.also_yielding, std::vector<int>{2});
  EXPECT_TRUE(r2.predicted_preempt.empty());
}

TEST(IcmpSteps, ACooperatingVehicleThatSlowsAsPredictedStaysCooperatingOnceItCannotStop) {
  // GO before a vehicle 4.5 s from lane 0, 10 m short of the hold point at 5 m/s. Two seconds
  // on, the vehicle (still at 12 m/s, 2.5 s out) can no longer stop comfortably, which makes an
  // obstacle of a vehicle that keeps its speed; one that brakes, as the plan counts on, stays
  // the cooperating vehicle instead of one the ego must now wait for mid-crossing (step 2)
  const Scene s;
  const PlanningSnapshot first = Approach(s, 10.0, 5.0, {{0, 4.5}});
  for (const double accel : {0.0, -1.5}) {
    IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
    const PlanResult go = planner.Plan(first);
    ASSERT_EQ(go.decision, PlanDecision::kGo) << go.message;
    ASSERT_EQ(go.cooperating_vehicle, 1);
    const PlanResult r = planner.Plan(Later(s, first, go, 2.0, accel));
    if (accel < 0.0) {
      EXPECT_EQ(r.decision, PlanDecision::kGo) << r.message;
      EXPECT_EQ(r.cooperating_vehicle, 1) << r.message;
    } else {
      EXPECT_EQ(r.decision, PlanDecision::kYield) << r.message;
      EXPECT_EQ(r.cooperating_vehicle, 0) << r.message;
    }
  }
}

TEST(IcmpSteps, RollingSafetyCallsAMismatchWhenTheVehicleWouldMeetTheEgoNotWhenItFollowsClose) {
  // GO before a vehicle 5.5 s from lane 0, 20 m short of the hold point at 5 m/s; 1.6 s on
  // (past the grace) it has kept its 12 m/s. At that speed it reaches P_c after the plan has
  // the ego clear of its lane, but within t_PET,min of it: the earlier reading (margin 1 s)
  // called that a mismatch and made an obstacle of it, the default does not (step 11)
  for (const double margin : {0.0, 1.0}) {
    Scene s;
    s.options.mismatch_margin_s = margin;
    IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
    const PlanningSnapshot first = Approach(s, 20.0, 5.0, {{0, 5.5}});
    const PlanResult go = planner.Plan(first);
    ASSERT_EQ(go.decision, PlanDecision::kGo) << go.message;
    ASSERT_EQ(go.cooperating_vehicle, 1);
    const PlanResult r = planner.Plan(Later(s, first, go, 1.6, 0.0));
    EXPECT_EQ(r.rolling_mismatch, margin > 0.0) << r.message;
    EXPECT_EQ(r.decision, margin > 0.0 ? PlanDecision::kYield : PlanDecision::kGo) << r.message;
  }
}

TEST(IcmpSteps, AStopPlannedBesideTheNominalPathStartsWhereTheCarIs) {
  // GO before a vehicle 4.5 s from lane 0, 10 m short of the hold point at 5 m/s; some
  // instants on, along the GO path (which leaves the nominal one in the box), a vehicle
  // appears 1 s from lane 0 and the ego yields. The stop is planned along the path the car is
  // on, so it starts at the car: planned along the nominal path it started up to 0.5 m beside
  // it, and the controller steered the car across (a 0.53 m tracking error, tracking study)
  const Scene s;
  const PlanningSnapshot first = Approach(s, 10.0, 5.0, {{0, 4.5}});
  int beside = 0;
  for (double dt = 0.5; dt <= 3.0; dt += 0.1) {
    IcmpPlanner planner(s.x, s.vehicle, s.controller, s.options, ConflictModels{});
    const PlanResult go = planner.Plan(first);
    ASSERT_EQ(go.decision, PlanDecision::kGo) << go.message;
    PlanningSnapshot next = Later(s, first, go, dt, 0.0);
    next.vehicles.push_back(testing::Arriving(s, next.t, 2, 0, 1.0));
    const PlanResult r = planner.Plan(next);
    const double off = std::abs(s.x.nominal_path().Project(next.ego.position).lateral);
    if (r.decision != PlanDecision::kYield || r.trajectory.empty() || off < 0.05) continue;
    ++beside;
    EXPECT_LT(Distance(r.trajectory.points.front().position, next.ego.position), 0.05)
        << "dt = " << dt << " s, " << off << " m beside the nominal path: " << r.message;
  }
  EXPECT_GT(beside, 0);
}

}  // namespace
}  // namespace turnlab::planner
