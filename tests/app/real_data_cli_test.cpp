// turnlab data import and turnlab intent eval on the project's own fictional crossing
// (tests/datasets/files: a left turn preempted by an oncoming car, a second left turn with one
// oncoming car that passed before the turn started and one that yields).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/app/cli_support.h"

namespace turnlab::testing {
namespace {

const std::string kFiles = std::string(TURNLAB_SOURCE_DIR) + "/tests/datasets/files/";

std::filesystem::path Out(const std::string& name) {
  const auto dir = std::filesystem::path(TURNLAB_BINARY_DIR) / "real_data_cli_test" / name;
  std::filesystem::remove_all(dir);
  return dir;
}

TEST(RealDataCli, ImportWritesPairsAndIntentEvalScoresThem) {
  const auto out = Out("import");
  const Result r = Cli("data import --format interaction --tracks " + kFiles + "tracks.csv --map " +
                       kFiles + "crossing.osm --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 track files, 5 vehicles"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  permissive,3,2,1,2\n"), std::string::npos) << r.output;
  const std::string pairs = Slurp(out / "interactions.csv");
  EXPECT_NE(pairs.find("\n0,1,2,permissive,"), std::string::npos) << pairs;
  EXPECT_NE(pairs.find("\n0,4,3,permissive,"), std::string::npos) << pairs;
  EXPECT_NE(pairs.find("\n0,4,5,permissive,"), std::string::npos) << pairs;
  EXPECT_EQ(pairs.find("\n0,1,3,"), std::string::npos) << pairs;  // 8.5 s apart
  EXPECT_NE(Slurp(out / "left_turns.csv").find("\n0,4,S,W,priority,stop_line,8.000,"),
            std::string::npos);
  const std::string manoeuvres = Slurp(out / "manoeuvres.csv");
  EXPECT_NE(manoeuvres.find("\n0,2,car,through,trajectory,"), std::string::npos) << manoeuvres;

  const Result e = Cli("intent eval --data " + (out / "interactions.csv").string() + " --json");
  ASSERT_EQ(e.exit_code, 0) << e.output;
  EXPECT_NE(e.output.find("{\"records\": 2, \"accuracy\": 100, \"recall\": 100, \"h\": -0.15"),
            std::string::npos)
      << e.output;
  const Result fit = Cli("intent eval --data " + (out / "interactions.csv").string() + " --fit");
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  EXPECT_NE(fit.output.find("majority class"), std::string::npos) << fit.output;
  EXPECT_NE(fit.output.find("paper rule: H* = "), std::string::npos) << fit.output;
  const Result curve =
      Cli("intent eval --data " + (out / "interactions.csv").string() + " --curve --json");
  ASSERT_EQ(curve.exit_code, 0) << curve.output;
  // the yielding pair has ã_c in (4, 8] m/s^2 (the left-turner 15 m from P, the oncoming car 25 m)
  EXPECT_NE(curve.output.find("{\"lo\": 4, \"hi\": 8, \"records\": 1, \"yields\": 1}"),
            std::string::npos)
      << curve.output;

  // the imported rows are what gmm fit takes
  const Result gmm =
      Cli("gmm fit --data " + (out / "naturalistic.csv").string() +
          " --inputs v_l,dx,dy,v_s --outputs d --components 1 --filter model=leading");
  EXPECT_EQ(gmm.exit_code, 0) << gmm.output;
}

TEST(RealDataCli, DemoTracksPassTheInteractionReaderOfTheImporter) {
  const auto out = Out("demo");
  const Result run = Cli("run embedded:default --out " + (out / "run").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  // the importer reads tracks with the rules of INTERACTION's reader (sorted, ids from 1)
  const Result r = Cli("data import --tracks " + (out / "run" / "tracks.csv").string() + " --map " +
                       kFiles + "crossing.osm --out " + (out / "import").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("1 track files, "), std::string::npos) << r.output;
  const std::string manoeuvres = Slurp(out / "import" / "manoeuvres.csv");
  EXPECT_NE(manoeuvres.find(",left,trajectory,"), std::string::npos) << manoeuvres;  // the ego
}

TEST(RealDataCli, HeldOutLogLikelihoodOfFitIsWhatScoreGivesOnTheSameRows) {
  const auto out = Out("holdout");
  std::filesystem::create_directories(out);
  const std::string data = std::string(TURNLAB_SOURCE_DIR) + "/assets/data/naturalistic.csv";
  const Result fit = Cli("gmm fit --data " + data +
                         " --inputs v_l,dx,dy,v_s --outputs d --filter model=following "
                         "--components 2 --holdout-every 3 --out " +
                         (out / "m.yaml").string());
  ASSERT_EQ(fit.exit_code, 0) << fit.output;
  const auto at =
      fit.output.find("held out every 3-th row: 124 rows (fit on 248), mean log-likelihood ");
  ASSERT_NE(at, std::string::npos) << fit.output;
  const std::string value = fit.output.substr(fit.output.find("likelihood ", at) + 11, 10);
  const Result score = Cli("gmm score --model " + (out / "m.yaml").string() + " --data " + data +
                           " --filter model=following --every 3");
  ASSERT_EQ(score.exit_code, 0) << score.output;
  EXPECT_NE(score.output.find("124 rows (every 3-th)"), std::string::npos) << score.output;
  EXPECT_NE(score.output.find("mean log-likelihood per sample: " + value), std::string::npos)
      << score.output << " vs " << value;
}

TEST(RealDataCli, FitDriversGivesTheThresholdDistributionOrSaysWhyNot) {
  const auto out = Out("fit_drivers");
  std::filesystem::create_directories(out);
  // yields rise with ã_c and overlap the preempts between 0 and 1 m/s^2
  {
    std::ofstream f(out / "pairs.csv");
    f << "control,preempt,scored,a_c,a_c_physical\n";
    const char* rows[] = {"1,-2", "1,-1", "1,0", "0,0.2", "1,0.5", "0,0.8", "1,1", "0,2", "0,3"};
    for (const char* r : rows) {
      const std::string row(r);
      f << "permissive," << row.substr(0, 1) << ",1,0," << row.substr(2) << "\n";
    }
  }
  const std::string data = (out / "pairs.csv").string();
  Result r = Cli("intent eval --data " + data + " --fit-drivers --resamples 50 --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("\"drivers\": {\"mu\": 0."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("\"records\": 9, \"yields\": 4, \"resamples\": 50"), std::string::npos)
      << r.output;
  r = Cli("intent eval --data " + data + " --fit-drivers --resamples 50");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("on 9 interactions (4 yields)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("  sigma = "), std::string::npos) << r.output;
  // the fictional crossing's two scored pairs are separated: no fit
  const Result import = Cli("data import --tracks " + kFiles + "tracks.csv --map " + kFiles +
                            "crossing.osm --out " + (out / "import").string());
  ASSERT_EQ(import.exit_code, 0) << import.output;
  r = Cli("intent eval --data " + (out / "import" / "interactions.csv").string() +
          " --fit-drivers");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("interactions.csv: --fit-drivers on the permissive interactions: every "
                          "yield is at or above every preempt"),
            std::string::npos)
      << r.output;
}

TEST(RealDataCli, BadFilesExitTwoNamingFileLineAndColumn) {
  const auto out = Out("bad");
  std::filesystem::create_directories(out);
  { std::ofstream(out / "bad.osm") << "<osm>\n<node id=\"1\" lat=\"0\"/>\n</osm>\n"; }
  Result r = Cli("data import --tracks " + kFiles + "tracks.csv --map " +
                 (out / "bad.osm").string() + " --out " + (out / "o").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.osm:2:1: node 1: expected lat and lon"), std::string::npos)
      << r.output;
  {
    std::ofstream(out / "bad.csv") << "track_id,frame_id,timestamp_ms,agent_type,x,y,vx,vy,psi_rad,"
                                      "length,width\n1,1,100,car,1,2,3,4,5,x,2\n";
  }
  r = Cli("data import --tracks " + (out / "bad.csv").string() + " --map " + kFiles +
          "crossing.osm --out " + (out / "o").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.csv:2:23: column \"length\": \"x\" is not a number"),
            std::string::npos)
      << r.output;
  r = Cli("intent eval --data " + (out / "bad.csv").string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("bad.csv:1: no column \"preempt\""), std::string::npos) << r.output;
}

}  // namespace
}  // namespace turnlab::testing
