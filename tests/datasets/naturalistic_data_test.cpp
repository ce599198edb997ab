#include "datasets/naturalistic_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/angles.h"
#include "common/random.h"
#include "planner/icmp/gmm.h"
#include "sim/simulation.h"

namespace turnlab::datasets {
namespace {

using namespace turnlab::sim;  // the run loop and its log, under test here

// A hand-built run: the ego commits at t = 1.0 s at (2.75, -12) heading north at 3 m/s and
// later crosses lane 0 (x = -2.75) at y = 0.5 and lane 1 (x = -6.25) at y = 2.0; lane 0 has
// vehicles 7 (front at station 150, 4.7 m long) and 8 (front at 140: the gap to 7's rear is
// 150 - 4.7 - 140 = 5.3 m), lane 1 vehicle 9 (front at 120), lane 2 vehicle 10 (front at
// 130; the path crosses x = -9.75 on its last segment, from (-6.25, 2) to (-12, 2.75)).
RunLog ConstructedRun(const world::Intersection& ix) {
  RunLog log;
  log.scenario.seed = 42;
  log.scenario.traffic.flow_rate_vph = 700.0;
  log.status = RunStatus::kCompleted;
  const double dt = 0.01;
  // straight north to (2.75, -12) at t = 1, then straight segments through the crossings
  const std::vector<std::pair<double, Vec2>> knots = {{0.0, {2.75, -15.0}}, {1.0, {2.75, -12.0}},
                                                      {3.0, {0.0, -2.0}},   {4.0, {-2.75, 0.5}},
                                                      {5.0, {-6.25, 2.0}},  {6.0, {-12.0, 2.75}}};
  for (int k = 0; k <= 600; ++k) {
    const double t = k * dt;
    std::size_t i = 1;
    while (i + 1 < knots.size() && knots[i].first < t - 1e-12) ++i;
    const auto& [t0, p0] = knots[i - 1];
    const auto& [t1, p1] = knots[i];
    const double f = (t - t0) / (t1 - t0);
    EgoSample e;
    e.state.t = t;
    e.state.position = p0 + (p1 - p0) * f;
    e.state.yaw = kPi / 2.0 + (k == 100 ? 0.1 : 0.0);  // heading at commit: approach + 0.1 rad
    e.state.speed = 3.0;
    log.ego.push_back(e);
  }
  PlanRecord wait, commit, after;
  wait.t = 0.9;
  wait.result.message = "wait";
  commit.t = 1.0;
  commit.result.message = "commit";
  after.t = 1.1;
  after.result.message = "committed";
  log.plans = {wait, commit, after};
  auto sample = [&](double t, int id, int lane, double s, double v, double len) {
    VehicleSample vs;
    vs.t = t;
    vs.id = id;
    vs.lane = lane;
    vs.s = s;
    vs.box = {len, 1.8};
    vs.state.position = ix.oncoming_lanes()[lane].PositionAt(s - len / 2.0);
    vs.state.yaw = -kPi / 2.0;
    vs.state.speed = v;
    return vs;
  };
  // at t = 0.9 (ignored) and t = 1.0 (the commit instant)
  log.vehicles = {sample(0.9, 7, 0, 149.0, 10.0, 4.7), sample(1.0, 7, 0, 150.0, 10.0, 4.7),
                  sample(1.0, 8, 0, 140.0, 9.0, 4.5), sample(1.0, 9, 1, 120.0, 12.0, 4.7),
                  sample(1.0, 10, 2, 130.0, 11.0, 4.7)};
  return log;
}

TEST(NaturalisticData, RecordedDistanceMatchesAHandCheck) {
  const Scenario s;
  const world::Intersection ix = MakeIntersection(s);
  const RunLog log = ConstructedRun(ix);
  const auto rows = ExtractInteractions(log, ix, InteractionOptions{}, 3);
  ASSERT_EQ(rows.size(), 4u);
  // lane stations: s = lane.start.y - y with lane.start.y = 16.5 + 150 = 166.5
  const double start_y = ix.stop_line_distance() + s.intersection.approach_length_m;
  ASSERT_DOUBLE_EQ(start_y, 166.5);
  // vehicle 7, lane 0: the path crossed x = -2.75 at y = 0.5 -> station 166.0; d = 166 - 150
  const InteractionRow& a = rows[0];
  EXPECT_EQ(a.vehicle, 7);
  EXPECT_EQ(a.lane, 0);
  EXPECT_FALSE(a.following);
  EXPECT_NEAR(a.d, 16.0, 1e-9);
  EXPECT_EQ(a.run, 3);
  EXPECT_EQ(a.seed, 42);
  EXPECT_DOUBLE_EQ(a.flow_rate_vph, 700.0);
  // inputs in the approach frame: front bumper of 7 at (-2.75, 166.5 - 150 = 16.5), ego rear axle
  // at (2.75, -12): dx (north) = 28.5, dy (west) = 5.5
  EXPECT_NEAR(a.dx, 28.5, 1e-9);
  EXPECT_NEAR(a.dy, 5.5, 1e-9);
  EXPECT_NEAR(a.b_l, 0.1, 1e-12);
  EXPECT_DOUBLE_EQ(a.v_l, 3.0);
  EXPECT_DOUBLE_EQ(a.v_s, 10.0);
  // vehicle 8 follows 7 at a 5.3 m gap: d = 166 - 140 = 26
  const InteractionRow& b = rows[1];
  EXPECT_EQ(b.vehicle, 8);
  EXPECT_TRUE(b.following);
  EXPECT_NEAR(b.d_f, 5.3, 1e-9);
  EXPECT_DOUBLE_EQ(b.v_f, 10.0);
  EXPECT_NEAR(b.d, 26.0, 1e-9);
  // vehicle 9, lane 1: crossed x = -6.25 at y = 2.0 -> station 164.5; d = 44.5
  const InteractionRow& c = rows[2];
  EXPECT_EQ(c.vehicle, 9);
  EXPECT_EQ(c.lane, 1);
  EXPECT_FALSE(c.following);
  EXPECT_NEAR(c.d, 44.5, 1e-9);
  // vehicle 10, lane 2: y = 2 + 0.75 * 3.5 / 5.75 at x = -9.75; d = 166.5 - y - 130
  const InteractionRow& e = rows[3];
  EXPECT_EQ(e.vehicle, 10);
  EXPECT_NEAR(e.d, 166.5 - (2.0 + 0.75 * 3.5 / 5.75) - 130.0, 1e-9);
  EXPECT_NEAR(e.dy, 9.75 + 2.75, 1e-9);
}

TEST(NaturalisticData, NoCommitMeansNoRows) {
  const Scenario s;
  const world::Intersection ix = MakeIntersection(s);
  RunLog log = ConstructedRun(ix);
  log.plans.erase(log.plans.begin() + 1);
  EXPECT_TRUE(ExtractInteractions(log, ix, InteractionOptions{}, 0).empty());
}

TEST(NaturalisticData, SameSeedGivesAnIdenticalCsv) {
  SynthOptions o;
  o.count = 25;
  o.seed = 11;
  SynthStats sa, sb;
  const std::string a = InteractionsCsv(Synthesize(o, &sa));
  const std::string b = InteractionsCsv(Synthesize(o, &sb));
  EXPECT_EQ(a, b);
  EXPECT_GE(sa.rows, 25);
  EXPECT_EQ(sa.runs, sb.runs);
  EXPECT_EQ(a.substr(0, a.find('\n')),
            "run,seed,flow_rate_vph,lane,vehicle,model,v_l,b_l,dx,dy,v_s,d_f,v_f,d");
  o.seed = 12;
  EXPECT_NE(a, InteractionsCsv(Synthesize(o)));
}

TEST(NaturalisticData, RunsCycleThroughTheThreeFlowGroups) {
  const SynthOptions o;
  for (int run = 0; run < 9; ++run) {
    const double q = SynthScenario(o, run).traffic.flow_rate_vph;
    const int group = q <= 800.0 ? 0 : q <= 1200.0 ? 1 : 2;
    EXPECT_EQ(group, run % 3) << "run " << run << " flow " << q;
  }
}

std::filesystem::path WriteTemp(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::temp_directory_path() / ("turnlab_nat_" + name);
  std::ofstream(p) << text;
  return p;
}

TEST(NaturalisticData, CsvErrorsNameFileLineAndColumn) {
  const auto p = WriteTemp("bad.csv", "a,b,model\n1,2,leading\n3,x,leading\n");
  try {
    LoadCsvColumns(p, {"a", "b"});
    FAIL() << "expected CsvError";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find(p.string() + ":3: column \"b\": \"x\""), std::string::npos)
        << e.what();
  }
  try {
    LoadCsvColumns(p, {"a", "c"});
    FAIL() << "expected CsvError";
  } catch (const CsvError& e) {
    EXPECT_NE(std::string(e.what()).find(":1: no column \"c\""), std::string::npos) << e.what();
  }
  EXPECT_THROW(LoadCsvColumns("/nonexistent/turnlab.csv", {"a"}), CsvError);
  // the bad line is filtered out: fine
  const auto ok = WriteTemp("ok.csv", "a,b,model\n1,2,leading\n3,x,following\n");
  const CsvColumns c = LoadCsvColumns(ok, {"a", "b"}, {{"model", "leading"}});
  ASSERT_EQ(c.data.rows(), 1);
  EXPECT_DOUBLE_EQ(c.data(0, 1), 2.0);
  EXPECT_EQ(c.lines_read, 2);
}

// Exit status and stderr of the turnlab binary of this build, when it has been built.
int RunCli(const std::string& args, std::string* err) {
  const std::string bin = std::string(TURNLAB_BINARY_DIR) + "/app/turnlab";
  const auto log = std::filesystem::temp_directory_path() / "turnlab_nat_cli.err";
  const int status = std::system((bin + " " + args + " >/dev/null 2>" + log.string()).c_str());
  std::ifstream in(log);
  err->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return WEXITSTATUS(status);
}

TEST(NaturalisticData, CliErrorsExitTwoNamingTheProblem) {
  if (!std::filesystem::exists(std::string(TURNLAB_BINARY_DIR) + "/app/turnlab")) {
    GTEST_SKIP() << "the turnlab binary is not built in this build folder";
  }
  const auto bad = WriteTemp("cli.csv", "v_l,d\n1,2\n3,abc\n");
  std::string err;
  EXPECT_EQ(RunCli("gmm fit --data /nonexistent.csv --inputs v_l --outputs d", &err), 2);
  EXPECT_NE(err.find("/nonexistent.csv"), std::string::npos) << err;
  EXPECT_EQ(RunCli("gmm fit --data " + bad.string() + " --inputs v_l,dx --outputs d", &err), 2);
  EXPECT_NE(err.find(":1: no column \"dx\""), std::string::npos) << err;
  EXPECT_EQ(RunCli("gmm fit --data " + bad.string() + " --inputs v_l --outputs d", &err), 2);
  EXPECT_NE(err.find(":3: column \"d\": \"abc\""), std::string::npos) << err;
  EXPECT_EQ(RunCli("gmm condition --model assets/models/leading.yaml --input 1,2", &err), 2);
  EXPECT_NE(err.find("2 values, expected 5"), std::string::npos) << err;
}

// The shipped models are the fits that docs/naturalistic-data.md lists: refitting the shipped
// data with the same options gives the same mean log-likelihood, and the shipped model scores
// that on the data.
void CheckShippedFit(const std::string& model_file, const std::vector<std::string>& dims,
                     const std::string& model_kind) {
  const CsvColumns table =
      LoadCsvColumns("assets/data/naturalistic.csv", dims, {{"model", model_kind}});
  const planner::GaussianMixture shipped = planner::LoadGmmYaml(model_file);
  ASSERT_EQ(shipped.dims, dims);
  double ll = 0.0;
  for (Eigen::Index r = 0; r < table.data.rows(); ++r) {
    ll += planner::GmmLogDensity(shipped, table.data.row(r).transpose());
  }
  ll /= static_cast<double>(table.data.rows());
  RandomStream rng(1);
  const planner::GmmFit fit = planner::FitGmm(table.data, planner::GmmFitOptions{}, rng, dims);
  EXPECT_EQ(fit.model.components(), shipped.components());
  EXPECT_NEAR(fit.mean_log_likelihood, ll, 1e-6 * std::abs(ll) + 1e-9);
}

TEST(NaturalisticData, RefitOfShippedDataReproducesTheLeadingModel) {
  CheckShippedFit("assets/models/leading.yaml", {"v_l", "b_l", "dx", "dy", "v_s", "d"}, "leading");
}

TEST(NaturalisticData, RefitOfShippedDataReproducesTheFollowingModel) {
  CheckShippedFit("assets/models/following.yaml",
                  {"v_l", "b_l", "dx", "dy", "v_s", "d_f", "v_f", "d"}, "following");
}

}  // namespace
}  // namespace turnlab::datasets
