// A run's tracks.csv read with the rules of INTERACTION's own reader
// (datasets/interaction_tracks.h: sorted by track and frame, ids and frames from 1, no "-0.000"),
// and the tracks it gives back are the run's.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "datasets/interaction_tracks.h"
#include "logs/outputs.h"
#include "sim/simulation.h"

namespace turnlab::datasets {
namespace {

sim::Scenario Medium() {
  sim::Scenario s;
  s.name = "medium";
  s.seed = 3;
  s.duration_s = 12.0;
  s.traffic.flow_rate_vph = 900.0;
  s.planner.name = "gap";
  return s;
}

TEST(RunTracks, InteractionsReaderTakesATracksCsvAndGivesTheRunsTracksBack) {
  const sim::RunLog log = sim::RunScenario(Medium());
  ASSERT_FALSE(log.vehicles.empty());
  const std::string text = logs::TracksCsv(log);
  EXPECT_EQ(text.find(",-0.000"), std::string::npos);
  const std::vector<RecordedTrack> tracks = ParseInteractionTracks(text, "tracks.csv");

  // every oncoming sample under its id, at frame k + 1 of recording instant k
  std::map<std::pair<int, int>, const TrackSample*> read;
  int ego = 0;
  for (const auto& t : tracks) {
    for (const auto& s : t.samples) read[{t.id, s.frame}] = &s;
    ego = std::max(ego, t.id);
  }
  int largest = 0;
  for (const auto& v : log.vehicles) {
    largest = std::max(largest, v.id);
    const int frame = static_cast<int>(std::lround(v.t / 0.1)) + 1;
    const auto it = read.find({v.id, frame});
    ASSERT_NE(it, read.end()) << "vehicle " << v.id << " at t = " << v.t;
    EXPECT_NEAR(it->second->position.x, v.state.position.x, 5e-4);
    EXPECT_NEAR(it->second->position.y, v.state.position.y, 5e-4);
    EXPECT_NEAR(it->second->psi, v.state.yaw, 5e-5);
    EXPECT_EQ(it->second->timestamp_ms, std::lround(v.t * 1000.0));
  }
  // the ego is the last track, one above the oncoming ids, at every recording instant
  EXPECT_EQ(ego, largest + 1);
  EXPECT_EQ(tracks.back().id, ego);
  EXPECT_EQ(tracks.back().samples.size(), log.record_times.size());
  EXPECT_EQ(tracks.back().samples.front().frame, 1);
  EXPECT_EQ(read.size(), log.vehicles.size() + log.record_times.size());
}

TEST(RunTracks, ALastStateBetweenRecordingInstantsRepeatsNoFrame) {
  // a run that ends on a collision at 20.11 s records its state then, after the one of 20.1 s
  sim::RunLog log = sim::RunScenario(Medium());
  ASSERT_FALSE(log.vehicles.empty());
  sim::VehicleSample late = log.vehicles.back();
  late.t += 0.01;
  log.vehicles.push_back(late);
  log.record_times.push_back(log.record_times.back() + 0.01);
  const std::string text = logs::TracksCsv(log);
  const std::vector<RecordedTrack> tracks = ParseInteractionTracks(text, "tracks.csv");
  std::size_t rows = 0;
  for (const auto& t : tracks) rows += t.samples.size();
  EXPECT_EQ(rows, log.vehicles.size() + log.record_times.size() - 2);
}

TEST(RunTracks, NegativeZeroIsWrittenAsZero) {
  sim::RunLog log = sim::RunScenario(Medium());
  ASSERT_FALSE(log.vehicles.empty());
  log.vehicles.front().state.position.x = -0.0002;
  const std::string text = logs::TracksCsv(log);
  const sim::VehicleSample& v = log.vehicles.front();
  const std::string row = "\n" + std::to_string(v.id) + "," +
                          std::to_string(std::lround(v.t / 0.1) + 1) + "," +
                          std::to_string(std::lround(v.t * 1000.0)) + ",car,0.000,";
  EXPECT_NE(text.find(row), std::string::npos) << text.substr(0, 300);
}

}  // namespace
}  // namespace turnlab::datasets
