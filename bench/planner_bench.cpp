// The ICMP planning cycle on snapshots recorded from the shipped scenarios (issue #3): up to 5
// cooperation candidates and 8 conflict points each, one core. Targets: median <= 1 ms,
// 99th percentile <= 5 ms per cycle (the paper's budget is 100 ms at 10 Hz).
//
//   taskset -c 1 ./build/bench/planner_bench
//
// Snapshots: every planning cycle of each shipped scenario (default, low_flow, dense_platoon)
// run with the ICMP planner, plus the default scenario at 1400 veh/h for the high-flow group.
// Each benchmark iteration replays all of them in order through one planner per scenario (the
// planner keeps memory across cycles), timing every cycle in thread CPU time; counters report
// the percentiles.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <ctime>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "planner/icmp/icmp_planner.h"
#include "sim/scenario_loader.h"
#include "sim/simulation.h"

namespace {

using turnlab::planner::PlanningSnapshot;

struct Recorded {
  turnlab::sim::Scenario scenario;
  std::vector<PlanningSnapshot> snapshots;
};

// Records the snapshots a run hands its planner.
class RecordingPlanner final : public turnlab::planner::Planner {
 public:
  RecordingPlanner(std::unique_ptr<turnlab::planner::Planner> inner,
                   std::vector<PlanningSnapshot>& out)
      : inner_(std::move(inner)), out_(out) {}
  std::string_view name() const override { return inner_->name(); }
  turnlab::planner::PlanResult Plan(const PlanningSnapshot& s) override {
    out_.push_back(s);
    return inner_->Plan(s);
  }

 private:
  std::unique_ptr<turnlab::planner::Planner> inner_;
  std::vector<PlanningSnapshot>& out_;
};

// The shipped scenario `file` run with the ICMP at `flow_rate_vph` (< 0: its own) and `seed`
// (< 0: its own), and every snapshot the planner was handed.
Recorded Record(const std::string& file, double flow_rate_vph = -1.0, int seed = -1) {
  Recorded r;
  r.scenario = turnlab::sim::LoadScenarioFile(std::string(TURNLAB_SOURCE_DIR) +
                                              "/assets/scenarios/" + file + ".yaml");
  r.scenario.planner.name = "icmp";
  if (flow_rate_vph >= 0.0) r.scenario.traffic.flow_rate_vph = flow_rate_vph;
  if (seed >= 0) r.scenario.seed = seed;
  turnlab::sim::RunScenario(r.scenario, [&](const turnlab::world::Intersection& x) {
    return std::make_unique<RecordingPlanner>(turnlab::sim::MakePlanner("icmp", r.scenario, x),
                                              r.snapshots);
  });
  return r;
}

const std::vector<Recorded>& Snapshots() {
  static const std::vector<Recorded> recorded = {Record("default"), Record("low_flow"),
                                                 Record("dense_platoon"), Record("default", 1400)};
  return recorded;
}

// CPU time of this thread [ms]: the cost on one core, whatever else the machine runs
double ThreadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

// Replays every snapshot of `recorded` through one fresh planner per scenario (the planner keeps
// memory across cycles), calling on(snapshot, plan, CPU ms) after each cycle.
template <class F>
void ReplayTimed(const std::vector<Recorded>& recorded, F&& on) {
  for (const Recorded& r : recorded) {
    const turnlab::world::Intersection x = turnlab::sim::MakeIntersection(r.scenario);
    auto planner = turnlab::sim::MakePlanner("icmp", r.scenario, x);
    for (const PlanningSnapshot& s : r.snapshots) {
      const double t0 = ThreadCpuMs();
      const turnlab::planner::PlanResult plan = planner->Plan(s);
      const double ms = ThreadCpuMs() - t0;
      benchmark::DoNotOptimize(plan.trajectory.points.data());
      on(s, plan, ms);
    }
  }
}

void BM_IcmpPlanningCycle(benchmark::State& state) {
  const auto& recorded = Snapshots();
  std::vector<double> times_ms;
  std::size_t vehicles = 0, cycles = 0;
  for (auto _ : state) {
    ReplayTimed(recorded, [&](const PlanningSnapshot& s, const auto&, double ms) {
      times_ms.push_back(ms);
      vehicles += s.vehicles.size();
      ++cycles;
    });
  }
  std::sort(times_ms.begin(), times_ms.end());
  auto pct = [&](double p) {
    return times_ms[std::min(times_ms.size() - 1, static_cast<std::size_t>(p * times_ms.size()))];
  };
  state.counters["cycles"] = static_cast<double>(times_ms.size());
  state.counters["median_ms"] = pct(0.5);
  state.counters["p99_ms"] = pct(0.99);
  state.counters["max_ms"] = times_ms.back();
  state.counters["vehicles_per_snapshot"] = static_cast<double>(vehicles) / cycles;
}
BENCHMARK(BM_IcmpPlanningCycle)->Unit(benchmark::kMillisecond)->Iterations(3);

// Dense traffic: the default scenario at 1600 veh/h, four seeds.
const std::vector<Recorded>& DenseSnapshots() {
  static const std::vector<Recorded> recorded = {
      Record("default", 1600, 1), Record("default", 1600, 2), Record("default", 1600, 3),
      Record("default", 1600, 4)};
  return recorded;
}

// Where the cycle's cost grows (issue: efficient cooperative crossings): the median CPU time per
// number of cooperation candidates tried (c1_ms ... c5_ms), and, among the cycles that tried all
// five, per oncoming vehicles in the snapshot (c5_v0_7_ms ... c5_v16_ms): with the candidates
// chosen, more traffic should not cost more.
void BM_IcmpCycleCostByTraffic(benchmark::State& state) {
  const auto& recorded = DenseSnapshots();
  std::map<std::string, std::vector<double>> by;
  for (auto _ : state) {
    ReplayTimed(recorded, [&](const PlanningSnapshot& s, const auto& plan, double ms) {
      const auto tried = std::count_if(plan.candidates.begin(), plan.candidates.end(),
                                       [](const auto& c) { return c.vehicle_id != 0; });
      by["c" + std::to_string(tried) + "_ms"].push_back(ms);
      if (tried == 5) {
        const std::size_t n = s.vehicles.size();
        by[n < 8    ? "c5_v0_7_ms"
           : n < 12 ? "c5_v8_11_ms"
           : n < 16 ? "c5_v12_15_ms"
                    : "c5_v16_ms"]
            .push_back(ms);
      }
    });
  }
  for (auto& [name, ms] : by) {
    std::sort(ms.begin(), ms.end());
    state.counters[name] = ms[ms.size() / 2];
    state.counters["n_" + name.substr(0, name.size() - 3)] = static_cast<double>(ms.size());
  }
}
BENCHMARK(BM_IcmpCycleCostByTraffic)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
