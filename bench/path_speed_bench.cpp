// Solve times of the ICMP path and speed stages (planner/icmp/bezier_path.h,
// planner/icmp/quintic_speed.h) on the left turn of the tests: ego northbound at (2.75, -12), P_c
// near (-4, 1), D (-20, 2.75).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "common/angles.h"
#include "planner/icmp/bezier_path.h"
#include "planner/icmp/quintic_speed.h"

namespace {

using namespace turnlab;
using namespace turnlab::planner;

BezierPathRequest LeftTurn(double dx = 0.0, double dy = 0.0) {
  BezierPathRequest r;
  r.start = {2.75, -12.0};
  r.start_heading = kPi / 2;
  r.conflict_point = {-4.0 + dx, 1.0 + dy};
  r.destination = {-20.0, 2.75};
  r.exit_heading = kPi;
  return r;
}

// The speed problem on the planned path to P_c.
SpeedProblem ProblemFor(const BezierPathResult& path, const SpeedLimits& lim) {
  SpeedProblem p;
  p.v0 = 6.0;
  p.a0 = 0.0;
  p.length = path.conflict_station;
  p.t_lo = 2.0;
  p.t_hi = 9.0;
  p.v_end_min = 2.0;
  p.v_end_max = std::min(lim.v_max, std::sqrt(lim.a_lat_max / std::abs(path.conflict_curvature)));
  p.curvature = CurvatureTable::FromPath(path.path, 0.0, path.conflict_station);
  return p;
}

void BM_BezierClosedForm(benchmark::State& state) {
  const BezierPathRequest r = LeftTurn();
  for (auto _ : state) benchmark::DoNotOptimize(PlanBezierPath(r));
}
BENCHMARK(BM_BezierClosedForm);

void BM_BezierPinnedCurvature(benchmark::State& state) {
  BezierPathRequest r = LeftTurn();
  r.initial_curvature = -0.05;  // closed form + 1-D search in mu
  for (auto _ : state) benchmark::DoNotOptimize(PlanBezierPath(r));
}
BENCHMARK(BM_BezierPinnedCurvature);

void BM_BezierNlopt(benchmark::State& state) {
  BezierPathOptions o;
  o.max_curvature = 0.148;  // below the closed form's 0.175: the NLopt branch
  const BezierPathRequest r = LeftTurn();
  for (auto _ : state) benchmark::DoNotOptimize(PlanBezierPath(r, o));
}
BENCHMARK(BM_BezierNlopt);

void BM_QuinticFitAndJerk(benchmark::State& state) {
  double T = 3.0;
  for (auto _ : state) {
    const Quintic q = FitQuintic(6.0, 0.0, 16.0, T, 4.0);
    benchmark::DoNotOptimize(JerkIntegral(q));
    T = T < 8.0 ? T + 0.01 : 3.0;
  }
}
BENCHMARK(BM_QuinticFitAndJerk);

void BM_QuinticCheck(benchmark::State& state) {
  const SpeedLimits lim;
  const SpeedProblem p = ProblemFor(PlanBezierPath(LeftTurn()), lim);
  const Quintic q = FitQuintic(p.v0, p.a0, p.length, 4.0, 3.5);
  for (auto _ : state) benchmark::DoNotOptimize(CheckQuintic(q, p, lim, false));
}
BENCHMARK(BM_QuinticCheck);

// Arg 0: grid + golden section; 1: grid + golden section + COBYLA where a bound is active (the
// default).
void BM_QuinticSolve(benchmark::State& state) {
  SpeedOptions o;
  o.polish = state.range(0) != 0;
  const SpeedProblem p = ProblemFor(PlanBezierPath(LeftTurn()), o.limits);
  const SpeedNormalisation n = PoolNormalisation({p}, o);
  for (auto _ : state) benchmark::DoNotOptimize(SolveSpeed(p, n, o));
}
BENCHMARK(BM_QuinticSolve)->Arg(0)->Arg(1);

// One candidate of the planning cycle: 8 conflict points along the oncoming lane, each a Bezier
// path and a speed problem; the normalisation pooled over the 8, then the 8 speed solves.
void BM_CandidateEightConflictPoints(benchmark::State& state) {
  SpeedOptions o;
  o.polish = state.range(0) != 0;
  for (auto _ : state) {
    std::vector<SpeedProblem> problems;
    for (int k = 0; k < 8; ++k) {
      const BezierPathResult path = PlanBezierPath(LeftTurn(-1.5 + 0.4 * k, 0.0));
      problems.push_back(ProblemFor(path, o.limits));
    }
    const SpeedNormalisation n = PoolNormalisation(problems, o);
    for (const SpeedProblem& p : problems) benchmark::DoNotOptimize(SolveSpeed(p, n, o));
  }
}
BENCHMARK(BM_CandidateEightConflictPoints)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
