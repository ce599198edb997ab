// Speed of the drivability check (docs/design.md, ICMP step 8): one kinematic check of a
// 10 s plan (100 pairs of eq. 17), one pair, and one Bullet rollout check of the same plan.
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "planner/drivability.h"
#include "vehicles/kinematic_bicycle.h"

namespace turnlab::planner {
namespace {

// A left arc of radius 15 m at 5 m/s for 10 s, exact states every 0.1 s (101 states).
Trajectory GentleArc() {
  constexpr double kR = 15.0, kV = 5.0;
  auto point_at = [](double s) {
    const double th = s / kR;
    return PathPoint{{kR * std::sin(th), kR * (1.0 - std::cos(th))}, s, th, 1.0 / kR};
  };
  Trajectory traj;
  std::vector<PathPoint> pts;
  for (double s = 0.0; s <= 55.0; s += 0.05) pts.push_back(point_at(s));
  traj.path = Path(pts);
  for (int k = 0; k <= 100; ++k) {
    const PathPoint p = point_at(kV * 0.1 * k);
    traj.points.push_back({0.1 * k, p.s, p.position, p.heading, p.curvature, kV, 0.0, 0.0});
  }
  return traj;
}

// A 10 s plan driven by the kinematic bicycle under varying admissible inputs (steer rates up to
// 0.45 rad/s, accelerations in [-0.5, 1] m/s^2), so every pair's minimiser is off the origin.
Trajectory VaryingPlan() {
  const vehicles::VehicleParams vp;
  VehicleState s;
  s.speed = 6.0;
  Trajectory traj;
  std::vector<Vec2> poly{s.position};
  double station = 0.0;
  traj.points.push_back({0.0, 0.0, s.position, s.yaw, 0.0, s.speed, 0.0, 0.0});
  for (int k = 0; k < 100; ++k) {
    const double a = k < 30 ? 1.0 : (k < 60 ? -0.5 : 0.2 * std::sin(0.3 * k));
    const double r = 0.45 * std::sin(0.17 * k + 0.3);
    vehicles::VehicleParams p = vp;
    p.max_steer_rate_radps = std::max(std::abs(r), 1e-9);
    const VehicleState n = vehicles::StepKinematicBicycle(s, {a, s.steer + 0.1 * r}, p, 0.1);
    station += s.speed * 0.1 + 0.005 * a;
    traj.points.push_back(
        {n.t, station, n.position, n.yaw, std::tan(n.steer) / vp.wheelbase_m, n.speed, a, 0.0});
    poly.push_back(n.position);
    s = n;
  }
  traj.path = Path::FromPolyline(poly);
  return traj;
}

void BM_KinematicCheck10sGentleArc(benchmark::State& state) {
  const Trajectory plan = GentleArc();
  const KinematicBicycleChecker checker(vehicles::VehicleParams{}, DrivabilityOptions{});
  for (auto _ : state) {
    DrivabilityReport r = checker.Check(plan);
    benchmark::DoNotOptimize(r);
  }
  state.counters["pairs"] = 100;
  state.counters["us_per_pair"] =
      benchmark::Counter(100.0 * static_cast<double>(state.iterations()) * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_KinematicCheck10sGentleArc)->Unit(benchmark::kMicrosecond);

void BM_KinematicCheck10sVaryingInputs(benchmark::State& state) {
  const Trajectory plan = VaryingPlan();
  const KinematicBicycleChecker checker(vehicles::VehicleParams{}, DrivabilityOptions{});
  for (auto _ : state) {
    DrivabilityReport r = checker.Check(plan);
    benchmark::DoNotOptimize(r);
  }
  state.counters["us_per_pair"] =
      benchmark::Counter(100.0 * static_cast<double>(state.iterations()) * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_KinematicCheck10sVaryingInputs)->Unit(benchmark::kMicrosecond);

// The same plan with the steer term off: the steer-rate guess no longer comes from the end steer
// alone, so Gauss-Newton iterates.
void BM_KinematicCheck10sVaryingInputsNoSteerTerm(benchmark::State& state) {
  const Trajectory plan = VaryingPlan();
  DrivabilityOptions options;
  options.check_steer = false;
  const KinematicBicycleChecker checker(vehicles::VehicleParams{}, options);
  for (auto _ : state) {
    DrivabilityReport r = checker.Check(plan);
    benchmark::DoNotOptimize(r);
  }
  state.counters["us_per_pair"] =
      benchmark::Counter(100.0 * static_cast<double>(state.iterations()) * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_KinematicCheck10sVaryingInputsNoSteerTerm)->Unit(benchmark::kMicrosecond);

// Every pair fails (curvature 0.3 1/m beyond the steering limit from t = 0): the worst case,
// each pair running the full minimax search.
void BM_KinematicCheck10sEveryPairFails(benchmark::State& state) {
  Trajectory plan = GentleArc();
  for (auto& p : plan.points) p.curvature = 0.3;
  const KinematicBicycleChecker checker(vehicles::VehicleParams{}, DrivabilityOptions{});
  for (auto _ : state) {
    DrivabilityReport r = checker.Check(plan);
    benchmark::DoNotOptimize(r);
  }
  state.counters["us_per_pair"] =
      benchmark::Counter(100.0 * static_cast<double>(state.iterations()) * 1e-6,
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_KinematicCheck10sEveryPairFails)->Unit(benchmark::kMicrosecond);

void BM_MinPairError(benchmark::State& state) {
  const Trajectory plan = VaryingPlan();
  const vehicles::VehicleParams vp;
  const DrivabilityOptions options;
  std::size_t k = 0;
  for (auto _ : state) {
    PairError e = MinPairError(plan.points[k], plan.points[k + 1], vp, options);
    benchmark::DoNotOptimize(e);
    k = (k + 1) % 100;
  }
}
BENCHMARK(BM_MinPairError)->Unit(benchmark::kNanosecond);

void BM_BulletCheck10sGentleArc(benchmark::State& state) {
  const Trajectory plan = GentleArc();
  const BulletRolloutChecker checker(vehicles::VehicleParams{}, vehicles::ControllerParams{},
                                     DrivabilityOptions{});
  for (auto _ : state) {
    DrivabilityReport r = checker.Check(plan);
    benchmark::DoNotOptimize(r);
  }
}
BENCHMARK(BM_BulletCheck10sGentleArc)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace turnlab::planner

BENCHMARK_MAIN();
