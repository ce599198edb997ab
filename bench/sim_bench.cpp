// Simulated seconds per wall second of the default scenario (assets/scenarios/default.yaml)
// with the gap-acceptance planner, on one core. Target (issue #2): at least 500x real time.
//
//   ./build/bench/sim_bench --benchmark_filter=Default
#include <benchmark/benchmark.h>

#include "sim/scenario_loader.h"
#include "sim/simulation.h"

namespace {

void BM_DefaultScenarioGap(benchmark::State& state) {
  turnlab::sim::Scenario s =
      turnlab::sim::LoadScenarioFile(TURNLAB_SOURCE_DIR "/assets/scenarios/default.yaml");
  s.planner.name = "gap";
  double simulated = 0.0;
  for (auto _ : state) {
    const turnlab::sim::RunLog log = turnlab::sim::RunScenario(s);
    simulated += log.end_time;
    benchmark::DoNotOptimize(log.ego.data());
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["simulated_s_per_run"] = simulated / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DefaultScenarioGap)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The shipped scenario with simulation.check_drivability on: both vehicle models (kinematic
// bicycle, Bullet rollout of the whole plan) check every new plan (eval/tracking.h).
void BM_DefaultScenarioGapCheckDrivability(benchmark::State& state) {
  turnlab::sim::Scenario s =
      turnlab::sim::LoadScenarioFile(TURNLAB_SOURCE_DIR "/assets/scenarios/default.yaml");
  s.planner.name = "gap";
  s.simulation.check_drivability = true;
  double simulated = 0.0, checked = 0.0;
  for (auto _ : state) {
    const turnlab::sim::RunLog log = turnlab::sim::RunScenario(s);
    simulated += log.end_time;
    for (const auto& p : log.plans) checked += p.drivability.checked ? 1.0 : 0.0;
    benchmark::DoNotOptimize(log.ego.data());
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
  state.counters["checked_plans_per_run"] = checked / static_cast<double>(state.iterations());
}
BENCHMARK(BM_DefaultScenarioGapCheckDrivability)->Unit(benchmark::kMillisecond)->MinTime(2.0);

// The same scenario held to its full duration (the ego never crosses: critical gap 1000 s),
// so the figure covers the whole traffic population too.
void BM_DefaultScenarioFullDuration(benchmark::State& state) {
  turnlab::sim::Scenario s =
      turnlab::sim::LoadScenarioFile(TURNLAB_SOURCE_DIR "/assets/scenarios/default.yaml");
  s.planner.name = "gap";
  s.planner.gap.critical_gap_s = 1000.0;
  double simulated = 0.0;
  for (auto _ : state) {
    const turnlab::sim::RunLog log = turnlab::sim::RunScenario(s);
    simulated += log.end_time;
    benchmark::DoNotOptimize(log.ego.data());
  }
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(simulated, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DefaultScenarioFullDuration)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();
