// `turnlab run --video`, `turnlab render RUN_DIR`, run as a user would: the MP4 ffprobe sees,
// live and from-logs frames identical, the road from scenario.yaml, bad flags and malformed run
// folders exit 2.
#include <gtest/gtest.h>

#include <unistd.h>
#include "tests/app/cli_support.h"

#include <sys/wait.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using turnlab::testing::Cli;
using turnlab::testing::Result;
using turnlab::testing::Shell;
using turnlab::testing::Slurp;

const std::string kScenario = std::string(TURNLAB_SOURCE_DIR) + "/assets/scenarios/default.yaml";

// One short run shared by the tests: 3 s of the default scenario (times out), rendered live at
// 320x180, 10 frames/s, to an MP4 and PNG frames.
class RenderCli : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // one folder per process: CTest runs the tests of this suite in parallel processes
    dir_ = fs::temp_directory_path() / ("turnlab_render_cli_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    live_ = Cli("run " + kScenario + " --duration 3 --out " + (dir_ / "run").string() +
                " --video " + (dir_ / "live.mp4").string() + " --frames " +
                (dir_ / "live_frames").string() + " --size 320x180 --fps 10");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  // a copy of the shared run's folder, to damage
  static fs::path CopyOfRun(const std::string& name) {
    const fs::path copy = dir_ / name;
    fs::create_directories(copy);
    for (const auto& e : fs::directory_iterator(dir_ / "run")) {
      if (e.is_regular_file()) fs::copy_file(e.path(), copy / e.path().filename());
    }
    return copy;
  }
  static fs::path dir_;
  static Result live_;
};
fs::path RenderCli::dir_;
Result RenderCli::live_;

TEST_F(RenderCli, RunWithVideoGivesH264Yuv420pOfTheRequestedSizeAndFrameCount) {
  ASSERT_EQ(live_.exit_code, 0) << live_.output;
  const Result probe = Shell(
      "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames -of default=nw=1 " +
      (dir_ / "live.mp4").string());
  ASSERT_EQ(probe.exit_code, 0) << probe.output;
  EXPECT_NE(probe.output.find("codec_name=h264"), std::string::npos) << probe.output;
  EXPECT_NE(probe.output.find("pix_fmt=yuv420p"), std::string::npos) << probe.output;
  EXPECT_NE(probe.output.find("width=320"), std::string::npos) << probe.output;
  EXPECT_NE(probe.output.find("height=180"), std::string::npos) << probe.output;
  const auto at = probe.output.find("nb_read_frames=");
  ASSERT_NE(at, std::string::npos) << probe.output;
  const int frames = std::stoi(probe.output.substr(at + 15));
  // 3 s at 10 frames/s: frames at t = 0, 0.1, ..., 3.0
  EXPECT_NEAR(frames, 30, 1) << probe.output;
}

TEST_F(RenderCli, RenderFromLogsGivesTheSameFramesAsLive) {
  ASSERT_EQ(live_.exit_code, 0) << live_.output;
  const Result r = Cli("render " + (dir_ / "run").string() + " --frames " +
                       (dir_ / "logs_frames").string() + " --size 320x180 --fps 10");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::vector<fs::path> live;
  for (const auto& e : fs::directory_iterator(dir_ / "live_frames")) live.push_back(e.path());
  ASSERT_GE(live.size(), 29u);
  int compared = 0;
  for (const fs::path& p : live) {
    const fs::path other = dir_ / "logs_frames" / p.filename();
    ASSERT_TRUE(fs::exists(other)) << other;
    EXPECT_EQ(Slurp(p), Slurp(other)) << p.filename();
    ++compared;
  }
  EXPECT_EQ(compared, static_cast<int>(live.size()));
  // the frames differ over time (the ego moves): a constant picture would pass the check above
  EXPECT_NE(Slurp(dir_ / "live_frames" / "frame_000000.png"),
            Slurp(dir_ / "live_frames" / "frame_000020.png"));
}

TEST_F(RenderCli, RenderReadsTheRoadFromScenarioYamlNotSceneJson) {
  ASSERT_EQ(live_.exit_code, 0) << live_.output;
  const fs::path folder = dir_ / "no_scene_json";
  fs::create_directories(folder);
  for (const auto& e : fs::directory_iterator(dir_ / "run")) {
    if (e.is_regular_file() && e.path().filename() != "scene.json") {
      fs::copy_file(e.path(), folder / e.path().filename());
    }
  }
  const Result r = Cli("render " + folder.string() + " --frames " +
                       (dir_ / "no_scene_json_frames").string() + " --size 320x180 --fps 10");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* name : {"frame_000000.png", "frame_000020.png"}) {
    EXPECT_EQ(Slurp(dir_ / "live_frames" / name), Slurp(dir_ / "no_scene_json_frames" / name))
        << name;
  }
  // without scenario.yaml there is no road to draw: exit 2 naming the file
  fs::remove(folder / "scenario.yaml");
  const Result r2 = Cli("render " + folder.string() + " --frames " + (dir_ / "never2").string());
  EXPECT_EQ(r2.exit_code, 2) << r2.output;
  EXPECT_NE(r2.output.find("scenario.yaml: missing"), std::string::npos) << r2.output;
  EXPECT_FALSE(fs::exists(dir_ / "never2"));
}

TEST_F(RenderCli, ChaseCameraRendersFromLogs) {
  ASSERT_EQ(live_.exit_code, 0) << live_.output;
  const Result r = Cli("render " + (dir_ / "run").string() + " --camera chase --frames " +
                       (dir_ / "chase").string() + " --size 320x180 --fps 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "chase" / "frame_000006.png"));  // t = 0, 0.5, ..., 3.0
  EXPECT_FALSE(fs::exists(dir_ / "chase" / "frame_000007.png"));
}

TEST_F(RenderCli, BadRenderFlagsExitTwoNamingTheFlag) {
  ASSERT_EQ(live_.exit_code, 0) << live_.output;
  const std::string run = (dir_ / "run").string();
  const std::string video = " --video " + (dir_ / "bad.mp4").string();
  struct Case {
    std::string args, flag;
  };
  const Case cases[] = {
      {"render " + run + video + " --size 320x181", "--size"},
      {"render " + run + video + " --size 320", "--size"},
      {"render " + run + video + " --size axb", "--size"},
      {"render " + run + video + " --fps 0", "--fps"},
      {"render " + run + video + " --fps fast", "--fps"},
      {"render " + run + video + " --camera drone", "--camera"},
      {"render " + run + video + " --preset turbo", "--preset"},
      {"render " + run + video + " --msaa 3", "--msaa"},
      {"run " + kScenario + " --duration 1 --out " + (dir_ / "bad_run").string() + video +
           " --camera drone",
       "--camera"},
      {"render " + run, "--video"},
  };
  for (const Case& c : cases) {
    const Result r = Cli(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.flag), std::string::npos) << c.args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad.mp4"));
  EXPECT_FALSE(fs::exists(dir_ / "bad_run"));  // flags are checked before simulating
}

TEST_F(RenderCli, MalformedEgoCsvExitsTwoNamingFileAndLine) {
  ASSERT_EQ(live_.exit_code, 0) << live_.output;
  const fs::path bad = CopyOfRun("bad_ego");
  // line 4 (the third data row): y is not a number
  std::string text = Slurp(bad / "ego.csv");
  std::size_t pos = 0;
  for (int k = 0; k < 3; ++k) pos = text.find('\n', pos) + 1;
  const std::size_t c1 = text.find(',', pos), c2 = text.find(',', c1 + 1),
                    c3 = text.find(',', c2 + 1);
  text.replace(c2 + 1, c3 - c2 - 1, "abc");
  std::ofstream(bad / "ego.csv", std::ios::binary) << text;
  const Result r = Cli("render " + bad.string() + " --frames " + (dir_ / "never").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("ego.csv:4: column y: \"abc\""), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "never"));

  // a row with a field missing
  text = Slurp(dir_ / "run" / "ego.csv");
  pos = text.find('\n') + 1;  // line 2
  text.erase(pos, text.find(',', pos) + 1 - pos);
  std::ofstream(bad / "ego.csv", std::ios::binary) << text;
  const Result r2 = Cli("render " + bad.string() + " --frames " + (dir_ / "never").string());
  EXPECT_EQ(r2.exit_code, 2) << r2.output;
  EXPECT_NE(r2.output.find("ego.csv:2: expected"), std::string::npos) << r2.output;
}

TEST_F(RenderCli, ARunTooLongToRenderExitsTwoSayingHowManyFrames) {
  ASSERT_EQ(live_.exit_code, 0) << live_.output;
  const fs::path dir = CopyOfRun("long");
  // the run's folder as an hour-long run would leave it: 3600 s in scenario.yaml and
  // summary.json, the last ego sample at 1000 s
  std::string scenario = Slurp(dir / "scenario.yaml");
  const std::size_t d = scenario.find("duration_s: ");
  scenario.replace(d, scenario.find('\n', d) - d, "duration_s: 3600");
  std::ofstream(dir / "scenario.yaml", std::ios::binary) << scenario;
  std::string summary = Slurp(dir / "summary.json");
  const std::size_t s = summary.find("\"duration_s\": ");
  summary.replace(s, summary.find(',', s) - s, "\"duration_s\": 3600");
  std::ofstream(dir / "summary.json", std::ios::binary) << summary;
  std::string ego = Slurp(dir / "ego.csv");
  const std::size_t last = ego.rfind('\n', ego.size() - 2) + 1;
  ego.replace(last, ego.find(',', last) - last, "1000");
  std::ofstream(dir / "ego.csv", std::ios::binary) << ego;
  const Result r =
      Cli("render " + dir.string() + " --fps 240 --frames " + (dir_ / "never").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("the run lasts 1000 s, 240001 frames at 240 frames/s; expected at most "
                          "108001 frames: lower --fps"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

TEST_F(RenderCli, MissingFfmpegKeepsTheFramesAndExitsOne) {
  ASSERT_EQ(live_.exit_code, 0) << live_.output;
  const fs::path out = dir_ / "noffmpeg";
  const Result r = Shell("PATH=/nonexistent " + std::string(TURNLAB_CLI) + " run " + kScenario +
                         " --duration 1 --out " + out.string() + " --video " +
                         (out / "v.mp4").string() + " --size 320x180 --fps 10");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("ffmpeg not found"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(out / "summary.json"));  // the run's logs are written
  EXPECT_FALSE(fs::exists(out / "v.mp4"));
  EXPECT_TRUE(fs::exists(out / "v_frames" / "frame_000010.png"));  // t = 0 .. 1 s
}

}  // namespace
