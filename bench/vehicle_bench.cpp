// Speed of the ego car models: Bullet raycast-vehicle steps (reported as substeps per second),
// the kinematic bicycle, the tracking controller and whole rollouts.
#include <benchmark/benchmark.h>

#include <cmath>

#include "common/angles.h"
#include "vehicles/bullet_rollout.h"
#include "vehicles/bullet_world.h"
#include "vehicles/kinematic_bicycle.h"
#include "vehicles/tracking_controller.h"

namespace turnlab::vehicles {
namespace {

Trajectory ArcTrajectory() {
  // 20 m lead-in, then a 20 m radius left half circle, at 6 m/s
  Path path = Path::FromPolyline({{0.0, 0.0}, {20.0, 0.0}});
  std::vector<Vec2> arc;
  for (int i = 0; i <= 250; ++i) {
    const double a = kPi * i / 250;
    arc.push_back({20.0 + 20.0 * std::sin(a), 20.0 * (1.0 - std::cos(a))});
  }
  path.Append(Path::FromPolyline(arc));
  return SampleAlongPath(path, 0.0, path.length() / 6.0, 0.1, [](double t) {
    return MotionSample{6.0 * t, 6.0, 0.0, 0.0};
  });
}

// One 10 ms step (two substeps) of the ego alone on the ground plane, state() read each step.
void BM_BulletEgoStep(benchmark::State& state) {
  const int boxes = static_cast<int>(state.range(0));
  BulletWorld world;
  VehicleState start;
  start.speed = 8.0;
  RaycastVehicle& ego = world.AddEgo(VehicleParams{}, start);
  for (int i = 0; i < boxes; ++i) {
    world.AddKinematicBox({4.5, 1.8}, 1.5, {{-50.0 + 10.0 * i, 30.0}, 0.0});
  }
  long long steps = 0;
  for (auto _ : state) {
    const double t = world.time();
    ego.SetControls({0.0, 0.2 * std::sin(0.5 * t)});
    world.Step();
    benchmark::DoNotOptimize(ego.state());
    ++steps;
  }
  state.counters["substeps_per_s"] =
      benchmark::Counter(static_cast<double>(2 * steps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BulletEgoStep)->Arg(0)->Arg(10);

void BM_KinematicBicycleStep(benchmark::State& state) {
  VehicleParams p;
  VehicleState s;
  s.speed = 8.0;
  for (auto _ : state) {
    s = StepKinematicBicycle(s, {0.0, 0.2 * std::sin(0.5 * s.t)}, p, 0.01);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_KinematicBicycleStep);

void BM_TrackingControllerCompute(benchmark::State& state) {
  const Trajectory ref = ArcTrajectory();
  TrackingController c(ControllerParams{}, VehicleParams{});
  VehicleState s;
  s.speed = 6.0;
  for (auto _ : state) {
    const Controls u = c.Compute(ref, s, 0.01);
    s = StepKinematicBicycle(s, u, VehicleParams{}, 0.01);
    if (s.t > ref.end_time()) {
      s = VehicleState{};
      s.speed = 6.0;
      c.Reset();
    }
    benchmark::DoNotOptimize(u);
  }
}
BENCHMARK(BM_TrackingControllerCompute);

// A 10 s rollout along the arc trajectory (the drivability check's Bullet model).
void BM_Rollout10s(benchmark::State& state) {
  const Trajectory ref = ArcTrajectory();
  VehicleState start;
  start.speed = 6.0;
  const bool bullet = state.range(0) != 0;
  for (auto _ : state) {
    auto out = bullet ? RolloutBullet(VehicleParams{}, ControllerParams{}, start, ref, 10.0)
                      : RolloutKinematic(VehicleParams{}, ControllerParams{}, start, ref, 10.0);
    benchmark::DoNotOptimize(out);
  }
  state.SetLabel(bullet ? "bullet" : "kinematic");
}
BENCHMARK(BM_Rollout10s)->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace turnlab::vehicles

BENCHMARK_MAIN();
