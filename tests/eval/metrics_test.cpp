#include "eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/simulation.h"

namespace turnlab::eval {
namespace {

using namespace turnlab::sim;  // the run loop and its log, under test here

constexpr double kDt = 0.01;  // [s] physics step of the default scenario

// The ego of the default scenario (box 4.8 x 1.85 m, rear axle 1.4 m behind the footprint
// centre) driving along +x on y = 0 at constant speed, rear axle at x0 + v t, for t in [0, t1].
void AddEgoLine(RunLog& log, double x0, double v, double t1) {
  for (int k = 0; k * kDt <= t1 + 1e-9; ++k) {
    EgoSample e;
    e.state.t = k * kDt;
    e.state.position = {x0 + v * e.state.t, 0.0};
    e.state.speed = v;
    log.ego.push_back(e);
  }
}

// Vehicle `id` heading south (-y) on x = 0 at speed v, footprint centre at y0 - v t, box
// length x width, recorded every 0.1 s for t in [0, t1], in lane 0.
void AddVehicleSouth(RunLog& log, int id, double y0, double v, double length, double width,
                     double t1) {
  for (int k = 0; k * 0.1 <= t1 + 1e-9; ++k) {
    VehicleSample s;
    s.t = k * 0.1;
    s.id = id;
    s.lane = 0;
    s.state.t = s.t;
    s.state.position = {0.0, y0 - v * s.t};
    s.state.yaw = -std::numbers::pi / 2.0;
    s.state.speed = v;
    s.box = {length, width};
    log.vehicles.push_back(s);
  }
}

void SortVehicles(RunLog& log) {
  std::stable_sort(log.vehicles.begin(), log.vehicles.end(),
                   [](const VehicleSample& a, const VehicleSample& b) { return a.t < b.t; });
}

// Two boxes crossing at right angles at constant speeds. The conflict area is the square
// |x| <= 1.0 (the vehicle's half width), |y| <= 0.925 (the ego's half width).
//   ego: footprint centre x = -20 + 1.4 + 5 t, half length 2.4: enters C when its front reaches
//        x = -1.0, t = 15.2 / 5 = 3.04 s; leaves it when its rear passes x = 1.0, t = 4.4 s.
//   vehicle 7: centre y = 20 - 10 t, half length 2: enters C when its front reaches y = 0.925,
//        t = 1.7075 s; leaves when its rear passes y = -0.925, t = 2.2925 s.
// The vehicle is first: PET = 3.04 - 2.2925 = 0.7475 s.
RunLog CrossingLog() {
  RunLog log;
  log.status = RunStatus::kCompleted;
  log.end_time = 8.0;
  log.travel_time = 8.0;
  AddEgoLine(log, -20.0, 5.0, 8.0);
  AddVehicleSouth(log, 7, 20.0, 10.0, 4.0, 2.0, 4.0);
  return log;
}

// Grid quantisation: each boundary of the conflict area is resolved to half a cell, so a time
// is off by at most (h / 2) / speed: 0.005 s for the ego at 5 m/s, 0.0025 s for the vehicle.
constexpr double kPetTolerance = 0.025 / 5.0 + 0.025 / 10.0;

TEST(Metrics, PetOfRightAngleCrossingEqualsHandValue) {
  const RunMetrics m = ComputeMetrics(CrossingLog());
  ASSERT_EQ(m.pets.size(), 1u);
  const VehiclePet& p = m.pets[0];
  EXPECT_EQ(p.vehicle_id, 7);
  EXPECT_FALSE(p.ego_first);
  EXPECT_NEAR(p.ego_enter, 3.04, 0.005);
  EXPECT_NEAR(p.ego_exit, 4.4, 0.005);
  EXPECT_NEAR(p.vehicle_enter, 1.7075, 0.0025);
  EXPECT_NEAR(p.vehicle_exit, 2.2925, 0.0025);
  EXPECT_NEAR(p.pet, 0.7475, kPetTolerance);
  EXPECT_NEAR(p.area_m2, 2.0 * 1.85, 0.2);  // 2.0 x 1.85 m, up to a row of cells
  EXPECT_NEAR(m.pet_s, 0.7475, kPetTolerance);
  EXPECT_EQ(m.pet_vehicle, 7);
  EXPECT_EQ(m.pet_vehicles, 1);
  EXPECT_EQ(m.severe_conflicts, 1);  // < 1 s
  EXPECT_FALSE(m.no_conflict);
}

TEST(Metrics, PetIsMinimumOverVehiclesWithinEightSeconds) {
  RunLog log = CrossingLog();
  // vehicle 8 arrives after the ego: centre y = 60 - 10 t enters C at t = (60 - 2.925) / 10 =
  // 5.7075 s; the ego left at 4.4 s: PET = 1.3075 s (ego first, not severe)
  AddVehicleSouth(log, 8, 60.0, 10.0, 4.0, 2.0, 8.0);
  // vehicle 9 starts south of the crossing (footprint y in [-8, -4]) and drives away: its sweep
  // misses the ego's
  AddVehicleSouth(log, 9, -6.0, 10.0, 4.0, 2.0, 4.0);
  SortVehicles(log);
  const RunMetrics m = ComputeMetrics(log);
  ASSERT_EQ(m.pets.size(), 2u);
  EXPECT_EQ(m.pets[1].vehicle_id, 8);
  EXPECT_TRUE(m.pets[1].ego_first);
  EXPECT_NEAR(m.pets[1].pet, 5.7075 - 4.4, kPetTolerance);
  EXPECT_NEAR(m.pet_s, 0.7475, kPetTolerance);
  EXPECT_EQ(m.pet_vehicles, 2);
  EXPECT_EQ(m.severe_conflicts, 1);
}

TEST(Metrics, RunWithoutConflictWithinEightSecondsIsNoConflict) {
  RunLog log;
  log.status = RunStatus::kCompleted;
  log.end_time = 20.0;
  log.travel_time = 20.0;
  AddEgoLine(log, -20.0, 5.0, 20.0);
  // ego leaves C at 4.4 s; this vehicle enters it at (150 - 2.925) / 10 = 14.7075 s: PET 10.3 s
  AddVehicleSouth(log, 3, 150.0, 10.0, 4.0, 2.0, 20.0);
  const RunMetrics m = ComputeMetrics(log);
  ASSERT_EQ(m.pets.size(), 1u);
  EXPECT_NEAR(m.pets[0].pet, 14.7075 - 4.4, kPetTolerance);
  EXPECT_TRUE(m.no_conflict);
  EXPECT_EQ(m.pet_vehicles, 0);
  EXPECT_TRUE(std::isnan(m.pet_s));
  EXPECT_EQ(m.Columns()[4].name, "no_conflict");
  EXPECT_EQ(m.Columns()[4].value, 1.0);
}

TEST(Metrics, SavitzkyGolayIsExactOnCubics) {
  // y = 1 + 2 t - 3 t^2 + 0.5 t^3 sampled every 0.01 s: y'' = -6 + 3 t everywhere, also in the
  // shifted windows at both ends
  std::vector<double> y;
  for (int k = 0; k < 200; ++k) {
    const double t = k * kDt;
    y.push_back(1.0 + 2.0 * t - 3.0 * t * t + 0.5 * t * t * t);
  }
  const auto d2 = SavitzkyGolay(y, kDt, 51, 3, 2);
  for (int k : {0, 7, 25, 100, 180, 199}) EXPECT_NEAR(d2[k], -6.0 + 3.0 * k * kDt, 1e-6) << k;
  const auto d1 = SavitzkyGolay(y, kDt, 51, 3, 1);
  EXPECT_NEAR(d1[100], 2.0 - 6.0 * 1.0 + 1.5 * 1.0, 1e-8);
}

TEST(Metrics, JerkOfCubicSpeedProfileIsItsSecondDerivative) {
  // v(t) = 5 + 0.5 t^2 - 0.1 t^3: jerk = v'' = 1 - 0.6 t, at 10 Hz from 0 to the exit at 4 s
  RunLog log;
  log.status = RunStatus::kCompleted;
  log.end_time = log.travel_time = 4.0;
  for (int k = 0; k <= 400; ++k) {
    EgoSample e;
    e.state.t = k * kDt;
    const double t = e.state.t;
    e.state.speed = 5.0 + 0.5 * t * t - 0.1 * t * t * t;
    log.ego.push_back(e);
  }
  const RunMetrics m = ComputeMetrics(log);
  ASSERT_EQ(m.jerk_samples.size(), 41u);
  for (std::size_t k = 0; k < m.jerk_samples.size(); ++k) {
    EXPECT_NEAR(m.jerk_samples[k], 1.0 - 0.06 * static_cast<double>(k), 1e-6) << k;
  }
  // 41 samples of 1 - 0.06 k: mean 1 - 0.06 * 20 = -0.2, min -1.4, max 1
  EXPECT_NEAR(m.jerk_mean, -0.2, 1e-6);
  EXPECT_NEAR(m.jerk_min, -1.4, 1e-6);
  EXPECT_NEAR(m.jerk_max, 1.0, 1e-6);
  // sample SD of 0.06 k, k = 0..40: 0.06 * sqrt(41 * 42 / 12) = 0.06 * 11.979...
  EXPECT_NEAR(m.jerk_sd, 0.06 * std::sqrt(41.0 * 42.0 / 12.0), 1e-6);
  // |1 - 0.06 k| > 1 for k = 34..40 (k = 0 gives exactly 1, not above)
  EXPECT_NEAR(m.jerk_share_over_1, 7.0 / 41.0, 1e-12);
}

TEST(Metrics, JerkOfQuadraticSpeedIsConstant) {
  // v(t) = 2 + 0.3 t + 0.25 t^2 (a cubic position): jerk 0.5 m/s^3 everywhere
  RunLog log;
  log.status = RunStatus::kCompleted;
  log.end_time = log.travel_time = 3.0;
  for (int k = 0; k <= 300; ++k) {
    EgoSample e;
    e.state.t = k * kDt;
    e.state.speed = 2.0 + 0.3 * e.state.t + 0.25 * e.state.t * e.state.t;
    log.ego.push_back(e);
  }
  const RunMetrics m = ComputeMetrics(log);
  EXPECT_NEAR(m.jerk_mean, 0.5, 1e-7);
  EXPECT_NEAR(m.jerk_sd, 0.0, 1e-6);
  EXPECT_NEAR(m.jerk_rms, 0.5, 1e-7);
  EXPECT_EQ(m.jerk_share_over_1, 0.0);
}

TEST(Metrics, MaxDecelerationAndLateralAccelerationOfConstantProfiles) {
  // braking at 2 m/s^2 from 10 m/s while turning at 0.2 rad/s: max |v w| = 10 * 0.2 = 2 at t = 0
  RunLog log;
  log.status = RunStatus::kTimeout;
  log.end_time = 3.0;
  log.scenario.duration_s = 3.0;
  for (int k = 0; k <= 300; ++k) {
    EgoSample e;
    e.state.t = k * kDt;
    e.state.speed = 10.0 - 2.0 * e.state.t;
    e.state.yaw_rate = 0.2;
    log.ego.push_back(e);
  }
  const RunMetrics m = ComputeMetrics(log);
  EXPECT_NEAR(m.max_decel_mps2, 2.0, 1e-8);
  EXPECT_NEAR(m.max_lat_accel_mps2, 2.0, 1e-8);
  EXPECT_TRUE(m.timed_out);
  EXPECT_FALSE(m.crossed);
  EXPECT_EQ(m.travel_time_s, 3.0);  // censored at the duration
}

TEST(Metrics, TtcMinOfHeadOnApproachEqualsHandValue) {
  // ego standing, rear axle at the origin facing +x: inflated front at 1.4 + 2.4 + 0.2 = 4.0 m;
  // vehicle facing -x at 10 m/s, centre 20 - 10 t, half length 2: inflated front at
  // 20 - 10 t - 2.2. Gap at t = 0: 13.8 m (TTC 1.38 s), at t = 0.1 s: 12.8 m (1.28 s).
  RunLog log;
  log.status = RunStatus::kTimeout;
  log.end_time = 0.1;
  for (int k = 0; k <= 10; ++k) {
    EgoSample e;
    e.state.t = k * kDt;
    log.ego.push_back(e);
  }
  for (int k = 0; k <= 1; ++k) {
    VehicleSample s;
    s.t = 0.1 * k;
    s.id = 4;
    s.state.t = s.t;
    s.state.position = {20.0 - 1.0 * k, 0.0};
    s.state.yaw = std::numbers::pi;
    s.state.speed = 10.0;
    s.box = {4.0, 2.0};
    log.vehicles.push_back(s);
  }
  const RunMetrics m = ComputeMetrics(log);
  EXPECT_NEAR(m.ttc_min_s, 1.28, 1e-9);
  EXPECT_NEAR(m.ttc_min_t, 0.1, 1e-12);
  EXPECT_EQ(m.ttc_min_vehicle, 4);
}

planner::CandidateRecord Candidate(int id) {
  planner::CandidateRecord c;
  c.vehicle_id = id;
  return c;
}

DriverOutcome Driver(int id, world::Decision actual, double at) {
  DriverOutcome d;
  d.id = id;
  d.lane = 0;
  d.actual = actual;
  d.actual_time = at;
  return d;
}

TEST(Metrics, PredictionCountsOfConstructedLogUseTheCycleOfFirstZoneEntry) {
  // the crossing log: the ego's front (rear axle + 3.8 m) reaches the band of oncoming lane 2
  // (x in [-11.5, -8] in the default intersection) at t = (-15.3 + 20) / 5 = 0.94 s; the cycle
  // in force is the one at t = 0.9 s
  RunLog log = CrossingLog();
  for (int k = 0; k <= 20; ++k) {
    PlanRecord p;
    p.t = 0.1 * k;
    p.result.cooperating_vehicle = 9;  // every other cycle: a different prediction
    p.result.candidates = {Candidate(9)};
    if (k == 9) {
      p.result.candidates = {Candidate(7), Candidate(10), Candidate(8), Candidate(11)};
      p.result.predicted_preempt = {7, 10};
      p.result.cooperating_vehicle = 8;
    }
    log.plans.push_back(p);
  }
  log.drivers = {
      Driver(7, world::Decision::kPreempt, 0.5), Driver(8, world::Decision::kPreempt, 3.0),
      Driver(10, world::Decision::kYield, 2.0), Driver(11, world::Decision::kYield, 2.0)};
  const RunMetrics m = ComputeMetrics(log);
  EXPECT_NEAR(m.first_zone_t, 0.94, 1e-9);
  ASSERT_EQ(m.predictions.size(), 4u);
  EXPECT_EQ(m.predictions[0].vehicle_id, 7);
  EXPECT_EQ(m.predictions[0].predicted, "preempt");
  EXPECT_EQ(m.predictions[0].order_actual, "preempt");  // it crossed before the ego (PET test)
  EXPECT_EQ(m.predictions[2].predicted, "yield");
  EXPECT_EQ(m.predictions[3].predicted, "none");  // tried, but neither yield nor preempt
  EXPECT_NEAR(m.predictions[0].cycle_t, 0.9, 1e-12);
  // against the drivers: 7 TP, 10 FP, 8 FN, 11 not counted
  EXPECT_EQ(m.pred.tp, 1);
  EXPECT_EQ(m.pred.fp, 1);
  EXPECT_EQ(m.pred.tn, 0);
  EXPECT_EQ(m.pred.fn, 1);
  // by order: 7 went first (TP); 10 and 8 never reached the ego's sweep, which crossed their
  // lane: the ego went first (10 FP, 8 TN)
  EXPECT_EQ(m.pred_order.tp, 1);
  EXPECT_EQ(m.pred_order.fp, 1);
  EXPECT_EQ(m.pred_order.tn, 1);
  EXPECT_EQ(m.pred_order.fn, 0);
}

// A run that times out at 5 s with the ego standing, its front at x = -16.2, short of every lane
// band, and a planning cycle every 0.1 s that tries no one.
RunLog StandingRun() {
  RunLog log;
  log.status = RunStatus::kTimeout;
  log.end_time = 5.0;
  AddEgoLine(log, -20.0, 0.0, 5.0);
  for (int k = 0; k <= 50; ++k) {
    PlanRecord p;
    p.t = 0.1 * k;
    log.plans.push_back(p);
  }
  return log;
}

TEST(Metrics, PredictionWithoutCrossingIsTakenAtEachDriversCommitment) {
  RunLog log = StandingRun();
  // 7 commits at 2.05 s: the cycle at 2.0 s predicted it to yield
  log.plans[20].result.candidates = {Candidate(7)};
  log.plans[20].result.cooperating_vehicle = 7;
  for (const int k : {12, 15}) {  // 12 commits at 3.0 s; the last cycle before that tried it: 1.5 s
    log.plans[k].result.candidates = {Candidate(12)};
    log.plans[k].result.predicted_preempt = {12};
  }
  log.drivers = {Driver(7, world::Decision::kYield, 2.05),
                 Driver(8, world::Decision::kPreempt, 2.5), Driver(9, world::Decision::kNone, -1.0),
                 Driver(12, world::Decision::kPreempt, 3.0)};
  const RunMetrics m = ComputeMetrics(log);
  EXPECT_LT(m.first_zone_t, 0.0);
  // 8 was never a candidate up to its commitment, 9 never committed
  ASSERT_EQ(m.predictions.size(), 2u);
  EXPECT_EQ(m.predictions[0].vehicle_id, 7);
  EXPECT_TRUE(m.predictions[0].at_commitment);
  EXPECT_NEAR(m.predictions[0].cycle_t, 2.0, 1e-12);
  EXPECT_EQ(m.predictions[0].order_actual, "none");
  EXPECT_EQ(m.predictions[1].vehicle_id, 12);
  EXPECT_NEAR(m.predictions[1].cycle_t, 1.5, 1e-12);
  EXPECT_EQ(m.predictions[1].predicted, "preempt");
  EXPECT_EQ(m.pred.tn, 1);
  EXPECT_EQ(m.pred.tp, 1);
  EXPECT_EQ(m.pred.fp + m.pred.fn, 0);
}

TEST(Metrics, AVehicleAlsoPredictedToYieldIsScoredAsAYieldPrediction) {
  // multi-vehicle cooperation: the cycle at 2.0 s counts on 7 and, in the same plan, on 9
  RunLog log = StandingRun();
  log.plans[20].result.candidates = {Candidate(7)};
  log.plans[20].result.cooperating_vehicle = 7;
  log.plans[20].result.also_yielding = {9};
  log.drivers = {Driver(7, world::Decision::kYield, 2.05),
                 Driver(9, world::Decision::kPreempt, 2.05)};
  const RunMetrics m = ComputeMetrics(log);
  ASSERT_EQ(m.predictions.size(), 2u);
  for (const auto& r : m.predictions) EXPECT_EQ(r.predicted, "yield") << r.vehicle_id;
  EXPECT_EQ(m.pred.tn, 1);  // 7 yielded as predicted
  EXPECT_EQ(m.pred.fn, 1);  // 9 went first
  EXPECT_EQ(m.pred.tp + m.pred.fp, 0);
}

TEST(Metrics, CollisionAndPlannerTimesAreCounted) {
  RunLog log = CrossingLog();
  log.status = RunStatus::kCollision;
  log.collisions.push_back({3.1, 7, {0.0, 0.0}, 5.0, 10.0});
  for (const double ms : {1.0, 2.0, 3.0, 10.0}) {
    PlanRecord p;
    p.result.solve_time_ms = ms;
    log.plans.push_back(p);
  }
  const RunMetrics m = ComputeMetrics(log);
  EXPECT_EQ(m.collisions, 1);
  EXPECT_TRUE(m.collision);
  EXPECT_EQ(m.planner_cycles, 4);
  EXPECT_DOUBLE_EQ(m.planner_median_ms, 2.5);
  EXPECT_DOUBLE_EQ(m.planner_max_ms, 10.0);
}

TEST(Metrics, ColumnsHaveFixedNamesAndOrder) {
  const auto cols = RunMetrics{}.Columns();
  ASSERT_GE(cols.size(), 30u);
  EXPECT_EQ(cols[0].name, "pet_s");
  EXPECT_EQ(cols[5].name, "travel_time_s");
  EXPECT_EQ(cols[8].name, "jerk_mean");
  EXPECT_EQ(cols[9].name, "jerk_sd");
  EXPECT_EQ(cols.back().name, "pred_order_fn");
}

// The crossing log's ego enters lane 2's band at t = 0.94 s (see the prediction test): the
// phase then follows the signal's offset. Cycle 90 s: green [0, 38), yellow [38, 43), all-red
// [43, 45), phase B [45, 90).
TEST(Metrics, TurnPhaseIsTheSignalAtTheFirstConflictZoneEntry) {
  RunLog log = CrossingLog();
  EXPECT_EQ(ComputeMetrics(log).turn_phase, "none");  // no signal
  log.scenario.signal.enabled = true;
  const struct {
    double offset_s;
    const char* phase;
    double cycle_s;  // 0.94 - offset, modulo 90
  } cases[] = {{0.0, "green", 0.94},
               {50.0, "yellow", 40.94},
               {46.5, "red", 44.44},
               {20.0, "red", 70.94},
               {88.0, "green", 2.94}};
  for (const auto& c : cases) {
    log.scenario.signal.offset_s = c.offset_s;
    const RunMetrics m = ComputeMetrics(log);
    EXPECT_EQ(m.turn_phase, c.phase) << c.offset_s;
    EXPECT_NEAR(m.turn_cycle_s, c.cycle_s, 1e-9) << c.offset_s;
  }
  EXPECT_NE(MetricsJson(ComputeMetrics(log)).find("\"turn_phase\":\"green\""), std::string::npos);
}

TEST(Metrics, TurnPhaseIsNoneWhenTheEgoNeverEntersAConflictZone) {
  RunLog log;
  log.status = RunStatus::kTimeout;
  log.end_time = 5.0;
  log.scenario.signal.enabled = true;
  AddEgoLine(log, -20.0, 0.0, 5.0);  // stands short of every lane band
  const RunMetrics m = ComputeMetrics(log);
  EXPECT_LT(m.first_zone_t, 0.0);
  EXPECT_EQ(m.turn_phase, "none");
  EXPECT_TRUE(std::isnan(m.turn_cycle_s));
}

// Stations along the nominal path at 5 m/s from s0: the far line (50 m past D) is reached at
// (far - s0) / 5, interpolated between the 100 Hz samples.
TEST(Metrics, TravelTimeFarIsWhenTheStationReachesFiftyMetresPastTheExitLine) {
  const double far = MakeIntersection(Scenario{}).exit_line_s() + 50.0;
  const double s0 = far - 61.23;
  RunLog log;
  log.status = RunStatus::kCompleted;
  AddEgoLine(log, 0.0, 5.0, 14.0);
  for (EgoSample& e : log.ego) e.path_s = s0 + 5.0 * e.state.t;
  log.end_time = log.travel_time = 14.0;
  EXPECT_NEAR(ComputeMetrics(log).travel_time_far_s, 61.23 / 5.0, 1e-9);
  // a completed run whose record ends short of the line has no far travel time ...
  log.ego.resize(1000);  // up to t = 9.99 s
  EXPECT_TRUE(std::isnan(ComputeMetrics(log).travel_time_far_s));
  // ... and one that timed out is censored at the duration, like travel_time_s
  log.status = RunStatus::kTimeout;
  log.scenario.duration_s = 42.0;
  EXPECT_DOUBLE_EQ(ComputeMetrics(log).travel_time_far_s, 42.0);
}

TEST(Metrics, SignalColumnsAreApartFromTheFixedColumns) {
  const auto cols = RunMetrics{}.SignalColumns();
  ASSERT_EQ(cols.size(), 2u);
  EXPECT_EQ(cols[0].name, "travel_time_far_s");
  EXPECT_EQ(cols[1].name, "turn_cycle_s");
  for (const auto& c : RunMetrics{}.Columns()) EXPECT_NE(c.name, "travel_time_far_s");
}

}  // namespace
}  // namespace turnlab::eval
