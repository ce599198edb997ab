// Tracking error of executed vs planned states and the two drivability models' agreement
// (eval/tracking.h, issue #6).
#include "eval/tracking.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "logs/outputs.h"
#include "planner/drivability.h"
#include "sim/scenario_loader.h"
#include "sim/simulation.h"
#include "vehicles/bullet_rollout.h"
#include "vehicles/kinematic_bicycle.h"

namespace turnlab::eval {
namespace {

using namespace turnlab::sim;  // the run loop and its log, under test here
using turnlab::logs::PlansJsonl;
using turnlab::logs::SummaryJson;

// A left arc of radius r [m] from the origin heading +x at constant speed v [m/s] for duration
// [s], exact states every 0.1 s on a path sampled every 0.05 m.
Trajectory Arc(double r, double v, double duration) {
  auto point_at = [r](double s) {
    const double th = s / r;
    return PathPoint{{r * std::sin(th), r * (1.0 - std::cos(th))}, s, th, 1.0 / r};
  };
  std::vector<PathPoint> pts;
  for (double s = 0.0; s <= v * duration + 5.0; s += 0.05) pts.push_back(point_at(s));
  Trajectory traj;
  traj.path = Path(pts);
  const int n = static_cast<int>(std::lround(duration / 0.1));
  for (int k = 0; k <= n; ++k) {
    const PathPoint p = point_at(v * 0.1 * k);
    traj.points.push_back({0.1 * k, p.s, p.position, p.heading, p.curvature, v, 0.0, 0.0});
  }
  return traj;
}

VehicleState StateOf(const TrajectoryPoint& p) {
  VehicleState s;
  s.t = p.t;
  s.position = p.position;
  s.yaw = p.yaw;
  s.speed = p.speed;
  s.accel = p.accel;
  return s;
}

// The default scenario's nominal left turn from the ego start at constant speed v, 0.1 s states.
Trajectory NominalTurn(const Scenario& sc, double v) {
  const world::Intersection x = MakeIntersection(sc);
  const double s0 =
      x.nominal_path().Project(x.EgoStart(sc.ego.distance_to_stop_line_m, v).position).s;
  const double t_end = (x.exit_line_s() + 5.0 - s0) / v;
  return SampleAlongPath(x.nominal_path(), 0.0, t_end, 0.1, [&](double t) {
    return MotionSample{s0 + v * t, v, 0.0, 0.0};
  });
}

// A run log whose ego executes `plan` exactly (every 0.01 s) and whose planner re-issued the
// same plan every 0.1 s.
RunLog ExactLog(const Scenario& sc, const Trajectory& plan, double shift_left = 0.0,
                double shift_back = 0.0, double yaw_offset = 0.0, double speed_offset = 0.0) {
  RunLog log;
  log.scenario = sc;
  const int steps = static_cast<int>(std::lround(plan.end_time() / 0.01));
  for (int i = 0; i <= steps; ++i) {
    const TrajectoryPoint p = plan.At(0.01 * i);
    EgoSample e;
    e.state = StateOf(p);
    e.state.t = 0.01 * i;
    const Vec2 h = Heading(p.yaw);
    e.state.position = p.position + Vec2{-h.y, h.x} * shift_left - h * shift_back;
    e.state.yaw = p.yaw + yaw_offset;
    e.state.speed = p.speed + speed_offset;
    e.reference = p;
    log.ego.push_back(e);
    if (i % 10 == 0) {
      PlanRecord r;
      r.t = 0.01 * i;
      r.result.trajectory = plan;
      log.plans.push_back(r);
    }
  }
  return log;
}

Scenario DefaultScenario() { return LoadScenarioFile("assets/scenarios/default.yaml"); }

TEST(Tracking, PlanExecutedByItsOwnStatesHasZeroError) {
  const Scenario sc = DefaultScenario();
  const Trajectory plan = NominalTurn(sc, 6.0);
  const RunLog log = ExactLog(sc, plan);
  const TrackingReport r = ComputeTracking(log);
  EXPECT_EQ(r.overall.samples, static_cast<int>(log.plans.size()) - 1);
  // the turn goes through all three phases
  EXPECT_GT(r.approach.samples, 0);
  EXPECT_GT(r.box.samples, 0);
  EXPECT_GT(r.exit.samples, 0);
  EXPECT_EQ(r.approach.samples + r.box.samples + r.exit.samples, r.overall.samples);
  for (const PhaseErrors* p : {&r.overall, &r.approach, &r.box, &r.exit}) {
    EXPECT_NEAR(p->lateral.max, 0.0, 1e-9);
    EXPECT_NEAR(p->longitudinal.max, 0.0, 1e-9);
    EXPECT_NEAR(p->heading.max, 0.0, 1e-9);
    EXPECT_NEAR(p->speed.max, 0.0, 1e-9);
  }
}

TEST(Tracking, PlanExecutedByTheKinematicModelWithItsOwnInputsHasZeroError) {
  // the kinematic bicycle driven along an arc with the arc's own steer and no acceleration: its
  // states are the plan's, so comparing them with the plan gives zero (to integration error)
  const vehicles::VehicleParams vp;
  const Trajectory plan = Arc(20.0, 6.0, 5.0);
  VehicleState s;
  s.speed = 6.0;
  s.steer = std::atan(vp.wheelbase_m / 20.0);
  std::vector<VehicleState> run{s};
  for (int i = 0; i < 500; ++i) {
    s = vehicles::StepKinematicBicycle(s, {0.0, s.steer}, vp, 0.01);
    if ((i + 1) % 10 == 0) run.push_back(s);
  }
  const TrackingReport r = CompareWithPlan(run, plan, 1.0, vp);
  EXPECT_EQ(r.overall.samples, 51);
  EXPECT_LT(r.overall.lateral.max, 1e-3);
  EXPECT_LT(r.overall.longitudinal.max, 1e-3);
  EXPECT_LT(r.overall.heading.max, 1e-4);
  EXPECT_LT(r.overall.speed.max, 1e-9);
}

TEST(Tracking, KnownOffsetsGiveSignedErrorsOfTheControllerConvention) {
  const Scenario sc = DefaultScenario();
  const Trajectory plan = NominalTurn(sc, 6.0);
  // the car 0.3 m left of, 0.5 m behind, 0.01 rad left of and 0.2 m/s slower than the plan
  const RunLog log = ExactLog(sc, plan, 0.3, 0.5, 0.01, -0.2);
  const TrackingReport r = ComputeTracking(log);
  EXPECT_NEAR(r.overall.lateral.mean, 0.3, 1e-9);
  EXPECT_NEAR(r.overall.lateral.rms, 0.3, 1e-9);
  EXPECT_NEAR(r.overall.lateral.max, 0.3, 1e-9);
  EXPECT_NEAR(r.overall.longitudinal.mean, 0.5, 1e-9);
  EXPECT_NEAR(r.overall.heading.mean, 0.01, 1e-9);
  EXPECT_NEAR(r.overall.speed.mean, 0.2, 1e-9);
  EXPECT_NEAR(r.box.lateral.rms, 0.3, 1e-9);
  // the same signs as the tracking controller's errors (vehicles::TrackingErrors)
  const StateError e = ErrorAgainstPlan(log.ego[300].state, plan.At(log.ego[300].state.t));
  EXPECT_GT(e.lateral, 0.0);       // left: positive
  EXPECT_GT(e.longitudinal, 0.0);  // behind: positive (reference station - station)
  EXPECT_GT(e.speed, 0.0);         // slower: positive (reference speed - speed)
}

TEST(Tracking, EachSampleComparesWithThePlanMadeBeforeIt) {
  // the car drives plan A exactly; the planner issues A at t = 0 and from t = 0.1 s on a plan B
  // 1 m to the right of A: the sample at 0.1 s compares with A (0), later ones with B (car 1 m
  // left of it, +1 m)
  const Scenario sc = DefaultScenario();
  const Trajectory a = NominalTurn(sc, 6.0);
  Trajectory b = a;
  for (auto& q : b.points) q.position = q.position - Vec2{-std::sin(q.yaw), std::cos(q.yaw)};
  RunLog log = ExactLog(sc, a);
  log.plans.resize(4);
  for (std::size_t k = 1; k < log.plans.size(); ++k) log.plans[k].result.trajectory = b;
  const TrackingReport r = ComputeTracking(log);
  ASSERT_EQ(r.samples.size(), 3u);
  EXPECT_NEAR(r.samples[0].t, 0.1, 1e-9);
  EXPECT_NEAR(r.samples[0].plan_t, 0.0, 1e-9);
  EXPECT_NEAR(r.samples[0].error.lateral, 0.0, 1e-9);
  EXPECT_NEAR(r.samples[1].plan_t, 0.1, 1e-9);
  EXPECT_NEAR(r.samples[1].error.lateral, 1.0, 1e-9);
  EXPECT_NEAR(r.samples[2].error.lateral, 1.0, 1e-9);
}

TEST(Tracking, PhasesFollowTheFrontAndRearBumpersThroughTheBox) {
  const vehicles::VehicleParams vp;  // length 4.8 m, rear overhang 1.0 m: front 3.8 m ahead
  std::vector<VehicleState> s(5);
  for (auto& x : s) x.yaw = kPi / 2.0;  // northbound at x = 0, box |x|, |y| <= 10
  s[0].position = {0.0, -14.0};         // front at -10.2: approach
  s[1].position = {0.0, -13.7};         // front at -9.9: box
  s[2].position = {0.0, 10.9};          // rear at 9.9: box
  s[3].position = {0.0, 11.1};          // rear at 10.1: exit
  s[4].position = {0.0, 0.0};           // back inside: phases never go back
  const std::vector<TurnPhase> p = TurnPhases(s, 10.0, vp);
  EXPECT_EQ(p[0], TurnPhase::kApproach);
  EXPECT_EQ(p[1], TurnPhase::kBox);
  EXPECT_EQ(p[2], TurnPhase::kBox);
  EXPECT_EQ(p[3], TurnPhase::kExit);
  EXPECT_EQ(p[4], TurnPhase::kExit);
}

TEST(Tracking, LowerTyreFrictionRaisesTheErrorOfTheSamePlan) {
  // a 15 m arc at 9 m/s (lateral acceleration 5.4 m/s^2) rolled out on the Bullet car
  const Trajectory plan = Arc(15.0, 9.0, 4.0);
  const vehicles::ControllerParams cp;
  auto rms_lateral = [&](double friction) {
    vehicles::VehicleParams vp;
    vp.tyre_friction = friction;
    VehicleState start = StateOf(plan.points.front());
    start.steer = std::atan(vp.wheelbase_m / 15.0);
    start.yaw_rate = 9.0 / 15.0;
    const auto run = vehicles::RolloutBullet(vp, cp, start, plan, 4.0, 0.1);
    const TrackingReport r = CompareWithPlan(run, plan, 1.0, vp);
    EXPECT_EQ(r.overall.samples, 41);
    return r.overall.lateral.rms;
  };
  const double grip = rms_lateral(1.0), ice = rms_lateral(0.4);
  RecordProperty("lateral_rms_friction_1.0", std::to_string(grip));
  RecordProperty("lateral_rms_friction_0.4", std::to_string(ice));
  EXPECT_GT(ice, grip + 0.1);
}

TEST(Tracking, BulletCheckerFlagsATightTurnAtHighSpeedThatTheKinematicModelPasses) {
  const vehicles::VehicleParams vp;
  planner::DrivabilityOptions o;
  o.model = planner::DrivabilityModel::kBullet;
  // 12 m/s on a 10 m arc: 14.4 m/s^2 of lateral acceleration, beyond the tyres (mu g ~ 9.8)
  const Trajectory tight = Arc(10.0, 12.0, 3.0);
  const planner::DrivabilityReport bullet = planner::CheckDrivability(tight, vp, o);
  EXPECT_FALSE(bullet.passed) << bullet.message;
  EXPECT_GT(bullet.worst_position_error_m, o.bullet_position_tol_m);
  // eq. 17 has no tyres: the same exact arc passes the kinematic bicycle
  o.model = planner::DrivabilityModel::kKinematic;
  EXPECT_TRUE(planner::CheckDrivability(tight, vp, o).passed);
  // and a gentle arc passes the Bullet checker (it does not flag everything)
  o.model = planner::DrivabilityModel::kBullet;
  const planner::DrivabilityReport gentle = planner::CheckDrivability(Arc(30.0, 5.0, 3.0), vp, o);
  EXPECT_TRUE(gentle.passed) << gentle.message;
}

TEST(Tracking, AgreementMatrixCountsKnownVerdicts) {
  std::vector<PlanRecord> plans(6);
  const bool verdicts[][2] = {
      {true, true}, {true, true}, {true, false}, {false, true}, {false, false}};
  for (int i = 0; i < 5; ++i) {
    plans[i].drivability.checked = true;
    plans[i].drivability.kinematic.passed = verdicts[i][0];
    plans[i].drivability.bullet.passed = verdicts[i][1];
  }
  plans[5].drivability.kinematic.passed = true;  // not checked: not counted
  const AgreementMatrix m = CountAgreement(plans);
  EXPECT_EQ(m.checked, 5);
  EXPECT_EQ(m.both_pass, 2);
  EXPECT_EQ(m.kinematic_only, 1);
  EXPECT_EQ(m.bullet_only, 1);
  EXPECT_EQ(m.both_fail, 1);
}

TEST(Tracking, AgreementMatrixOfADefaultRunAddsUpToTheCheckedPlans) {
  Scenario sc = DefaultScenario();
  sc.simulation.check_drivability = true;
  const RunLog log = RunScenario(sc);
  ASSERT_EQ(log.status, RunStatus::kCompleted) << log.message;
  int checked = 0, checkable = 0;
  for (const PlanRecord& p : log.plans) {
    checked += p.drivability.checked ? 1 : 0;
    checkable += p.result.trajectory.points.size() >= 2 ? 1 : 0;
    if (p.drivability.checked) {
      EXPECT_EQ(p.drivability.kinematic.model, "kinematic");
      EXPECT_EQ(p.drivability.bullet.model, "bullet");
      EXPECT_GT(p.drivability.bullet.pairs_checked, 0);
    }
  }
  const TrackingReport r = ComputeTracking(log);
  const AgreementMatrix& m = r.drivability;
  EXPECT_GT(m.checked, 0);
  EXPECT_LE(m.checked, checkable);
  EXPECT_EQ(m.checked, checked);
  EXPECT_EQ(m.both_pass + m.kinematic_only + m.bullet_only + m.both_fail, m.checked);
  EXPECT_EQ(static_cast<int>(r.plans.size()), m.checked);
  // the tracking samples: one per planning instant after the first
  EXPECT_EQ(r.overall.samples, static_cast<int>(log.plans.size()) - 1);
  EXPECT_GT(r.box.samples, 0);
  // both outputs carry them
  const std::string summary = SummaryJson(log);
  EXPECT_NE(summary.find("\"tracking\""), std::string::npos);
  EXPECT_NE(summary.find("\"kinematic_only\": " + std::to_string(m.kinematic_only)),
            std::string::npos);
  EXPECT_NE(PlansJsonl(log).find("\"bullet\":{\"passed\""), std::string::npos);
}

TEST(Tracking, DrivabilityIsNotCheckedWhenTheOptionIsOff) {
  Scenario sc = DefaultScenario();
  sc.planner.name = "gap";
  const RunLog log = RunScenario(sc);
  EXPECT_EQ(ComputeTracking(log).drivability.checked, 0);
  EXPECT_NE(PlansJsonl(log).find("\"drivability\":null"), std::string::npos);
}

TEST(Tracking, ColumnsHaveTheFixedNamesAndValues) {
  const Scenario sc = DefaultScenario();
  const TrackingReport r = ComputeTracking(ExactLog(sc, NominalTurn(sc, 6.0), 0.3));
  const auto cols = r.Columns();
  ASSERT_EQ(cols.size(), 4u * 13u + 5u + 3u);
  EXPECT_EQ(cols[0].first, "samples");
  EXPECT_EQ(cols[1].first, "lateral_rms_m");
  EXPECT_NEAR(cols[1].second, 0.3, 1e-9);
  EXPECT_EQ(cols[2].first, "lateral_max_m");
  EXPECT_EQ(cols[4].first, "longitudinal_rms_m");
  EXPECT_EQ(cols[7].first, "heading_rms_rad");
  EXPECT_EQ(cols[10].first, "speed_rms_mps");
  EXPECT_EQ(cols[13].first, "approach_samples");
  EXPECT_EQ(cols[14].first, "approach_lateral_rms_m");
  EXPECT_EQ(cols[27].first, "box_lateral_rms_m");
  EXPECT_EQ(cols[40].first, "exit_lateral_rms_m");
  EXPECT_EQ(cols[56].first, "drivability_both_fail");
  EXPECT_EQ(cols[57].first, "position_max_m");
  EXPECT_NEAR(cols[57].second, 0.3, 1e-9);
  EXPECT_EQ(cols.back().first, "bullet_heading_max_rad");
  EXPECT_TRUE(std::isnan(cols.back().second));  // no checked plans
}

TEST(Tracking, RunMaximaGiveOneThresholdInputPerRun) {
  // three runs' columns: the quantile is taken over their worst errors, NaNs left out
  std::vector<std::vector<std::pair<std::string, double>>> runs;
  for (const double worst : {0.1, 0.2, 0.4}) {
    TrackingReport r;
    TrackingSample s;
    s.error.lateral = worst;
    r.samples = {s, TrackingSample{}};
    runs.push_back(r.Columns());
  }
  const ThresholdSamples t = RunMaximaSamples(runs);
  ASSERT_EQ(t.position_m.size(), 3u);
  EXPECT_DOUBLE_EQ(t.position_m[2], 0.4);
  EXPECT_TRUE(t.bullet_position_m.empty());
  // median of the worst errors, no margin
  EXPECT_NEAR(ProposeThresholds(t, planner::DrivabilityOptions{}, {0.5, 0.0})[0].proposed, 0.2,
              1e-12);
}

TEST(Tracking, ProposedThresholdsAreTheQuantilePlusMargin) {
  // 101 samples with position errors 0, 0.001, ..., 0.1 m (3-4-5 triangles) and one plan the
  // kinematic model passed with a Bullet error of 0.4 m, one it failed (left out)
  TrackingReport r;
  for (int i = 0; i <= 100; ++i) {
    TrackingSample s;
    s.error.lateral = 0.0006 * i;
    s.error.longitudinal = -0.0008 * i;
    s.error.heading = -0.0001 * i;
    s.error.speed = 0.002 * i;
    r.samples.push_back(s);
  }
  r.plans.push_back({0.0, true, false, 0.01, 0.001, 0.4, 0.03});
  r.plans.push_back({0.1, false, false, 0.5, 0.1, 9.0, 1.0});
  const planner::DrivabilityOptions current;
  const auto p = ProposeThresholds({r}, current, {0.99, 0.25});
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0].field, "position_tol_m");
  EXPECT_EQ(p[0].samples, 101);
  EXPECT_NEAR(p[0].measured, 0.099, 1e-12);
  EXPECT_NEAR(p[0].proposed, 0.099 * 1.25, 1e-12);
  EXPECT_NEAR(p[0].ratio, 0.099 * 1.25 / current.position_tol_m, 1e-12);
  EXPECT_NEAR(p[1].measured, 0.0099, 1e-12);
  EXPECT_NEAR(p[2].measured, 0.198, 1e-12);
  EXPECT_EQ(p[3].field, "bullet_position_tol_m");
  EXPECT_EQ(p[3].samples, 1);
  EXPECT_NEAR(p[3].proposed, 0.5, 1e-12);
  EXPECT_NEAR(p[4].proposed, 0.0375, 1e-12);
  // no measurements: the current value stays
  const auto none = ProposeThresholds(std::vector<TrackingReport>{}, current);
  EXPECT_EQ(none[0].samples, 0);
  EXPECT_EQ(none[0].proposed, current.position_tol_m);
  EXPECT_NE(ThresholdsMarkdown(p).find("| `bullet_position_tol_m` |"), std::string::npos);
}

TEST(Tracking, ThresholdSamplesPoolAcrossRunsAsTheReportsDo) {
  // two runs: samples 0..0.05 m and 0.051..0.1 m pooled give the same proposal as both reports
  TrackingReport a, b;
  for (int i = 0; i <= 100; ++i) {
    TrackingSample s;
    s.error.lateral = 0.001 * i;
    (i <= 50 ? a : b).samples.push_back(s);
  }
  b.plans.push_back({0.0, true, true, 0.0, 0.0, 0.1, 0.01});
  ThresholdSamples pooled = CollectThresholdSamples(a);
  pooled.Append(CollectThresholdSamples(b));
  EXPECT_EQ(pooled.position_m.size(), 101u);
  EXPECT_EQ(pooled.bullet_position_m.size(), 1u);
  const planner::DrivabilityOptions current;
  const auto from_pool = ProposeThresholds(pooled, current);
  const auto from_runs = ProposeThresholds({a, b}, current);
  ASSERT_EQ(from_pool.size(), from_runs.size());
  for (std::size_t i = 0; i < from_pool.size(); ++i) {
    EXPECT_EQ(from_pool[i].proposed, from_runs[i].proposed) << from_pool[i].field;
  }
  EXPECT_NEAR(from_pool[0].measured, 0.099, 1e-12);
}

}  // namespace
}  // namespace turnlab::eval
