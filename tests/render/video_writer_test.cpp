// Claims about VideoWriter and ExportFrames: a real H.264 file of the right size and length, and
// clear errors that keep the PNG frames when ffmpeg is missing.
#include "render/video_writer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "render/frame_export.h"
#include "render/png_writer.h"
#include "render/scene_renderer.h"

namespace turnlab::render {
namespace {

namespace fs = std::filesystem;

fs::path OutDir(const std::string& name) {
  const fs::path dir = fs::path(TURNLAB_BINARY_DIR) / "test-out/render" / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// key=value lines of ffprobe for the first video stream, frames counted by decoding
std::map<std::string, std::string> Probe(const fs::path& video) {
  const std::string cmd =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames -of default=noprint_wrappers=1 '" +
      video.string() + "'";
  std::map<std::string, std::string> out;
  std::FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return out;
  char line[256];
  while (std::fgets(line, sizeof line, p) != nullptr) {
    std::string s(line);
    while (!s.empty() && (s.back() == '\n' || s.back() == '\r')) s.pop_back();
    const auto eq = s.find('=');
    if (eq != std::string::npos) out[s.substr(0, eq)] = s.substr(eq + 1);
  }
  pclose(p);
  return out;
}

RenderOptions Small() {
  RenderOptions o;
  o.width = 320;
  o.height = 180;
  o.camera.half_extent = 15.0;
  return o;
}

// 12 frames of one car driving east 1 m per frame, with a HUD clock
std::vector<FrameScene> DrivingCar() {
  std::vector<FrameScene> frames;
  for (int i = 0; i < 12; ++i) {
    FrameScene f;
    f.time = i / 12.0;
    Vehicle ego;
    ego.role = VehicleRole::kEgo;
    ego.pose = {{-6.0 + i, 0.0}, 0.0};
    f.vehicles.push_back(ego);
    f.hud.time = f.time;
    frames.push_back(f);
  }
  return frames;
}

TEST(VideoWriter, TwelveFramesGiveH264Yuv420pOfThatSizeAndLength) {
  const fs::path dir = OutDir("video_ok");
  SceneRenderer r(Small(), StaticScene{});
  const fs::path video = dir / "clip.mp4";
  {
    VideoWriter w(video, 320, 180, {.fps = 12.0});
    for (const FrameScene& f : DrivingCar()) w.WriteFrame(r.Render(f));
    EXPECT_FALSE(fs::exists(video)) << "the video appears only once complete";
    w.Close();
    EXPECT_EQ(w.frames_written(), 12);
  }
  ASSERT_TRUE(fs::exists(video));
  EXPECT_FALSE(fs::exists(dir / "clip.mp4.partial"));
  const auto info = Probe(video);
  EXPECT_EQ(info.at("codec_name"), "h264");
  EXPECT_EQ(info.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(info.at("width"), "320");
  EXPECT_EQ(info.at("height"), "180");
  EXPECT_EQ(info.at("nb_read_frames"), "12");
}

TEST(VideoWriter, OddSizeIsRejected) {
  const fs::path dir = OutDir("video_odd");
  EXPECT_THROW(VideoWriter(dir / "x.mp4", 321, 180), std::invalid_argument);
}

TEST(VideoWriter, MissingFfmpegGivesAClearError) {
  const fs::path dir = OutDir("video_missing");
  try {
    VideoWriter w(dir / "x.mp4", 320, 180, {.ffmpeg = "/nonexistent/bin/ffmpeg"});
    FAIL() << "started a nonexistent ffmpeg";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("ffmpeg not found"), std::string::npos) << what;
    EXPECT_NE(what.find("/nonexistent/bin/ffmpeg"), std::string::npos) << what;
  }
  EXPECT_THROW(VideoWriter(dir / "x.mp4", 320, 180, {.ffmpeg = "no-such-ffmpeg-turnlab"}),
               std::runtime_error);
}

// an "ffmpeg" that complains on stderr and exits with status 3 without reading its input
fs::path FakeFailingFfmpeg(const fs::path& dir) {
  const fs::path exe = dir / "bin/ffmpeg";
  fs::create_directories(exe.parent_path());
  std::FILE* f = std::fopen(exe.c_str(), "w");
  std::fputs("#!/bin/sh\necho 'fake ffmpeg: Unknown encoder libx264' >&2\nexit 3\n", f);
  std::fclose(f);
  fs::permissions(exe, fs::perms::owner_all);
  return exe;
}

TEST(VideoWriter, FailingEncoderReportsExitStatusAndStderr) {
  const fs::path dir = OutDir("video_fail");
  SceneRenderer r(Small(), StaticScene{});
  VideoWriter w(dir / "x.mp4", 320, 180, {.ffmpeg = FakeFailingFfmpeg(dir)});
  Image wrong{16, 16, std::vector<std::uint8_t>(16 * 16 * 4, 0)};
  EXPECT_THROW(w.WriteFrame(wrong), std::invalid_argument);  // refused before reaching ffmpeg
  std::string what;
  try {
    // a 320x180 frame (230 kB) exceeds the pipe buffer: the write fails once the child exits,
    // without SIGPIPE killing the test
    for (int i = 0; i < 3; ++i) w.WriteFrame(r.Render(FrameScene{}));
    w.Close();
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("exited with status 3"), std::string::npos) << what;
  EXPECT_NE(what.find("fake ffmpeg: Unknown encoder libx264"), std::string::npos) << what;
  EXPECT_NE(what.find("x.mp4"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(dir / "x.mp4"));
  EXPECT_FALSE(fs::exists(dir / "x.mp4.partial"));
}

TEST(ExportFrames, WritesPngFramesAndTheVideo) {
  const fs::path dir = OutDir("export_ok");
  SceneRenderer r(Small(), StaticScene{});
  const auto frames = DrivingCar();
  ExportOptions o;
  o.frames_dir = dir / "frames";
  o.video_path = dir / "video.mp4";
  const ExportResult res = ExportFrames(r, frames, o);
  ASSERT_TRUE(res.ok()) << res.message;
  EXPECT_EQ(res.frames, 12);
  EXPECT_EQ(res.video_path, o.video_path);
  EXPECT_EQ(Probe(o.video_path).at("nb_read_frames"), "12");
  // the PNG frames hold exactly the rendered pixels
  EXPECT_TRUE(ReadPng(o.frames_dir / FrameFileName(5)) == r.Render(frames[5]));
  EXPECT_TRUE(fs::exists(o.frames_dir / "frame_000011.png"));
  EXPECT_FALSE(fs::exists(o.frames_dir / "frame_000012.png"));
}

TEST(ExportFrames, MissingFfmpegKeepsThePngFramesAndSaysWhere) {
  const fs::path dir = OutDir("export_missing");
  SceneRenderer r(Small(), StaticScene{});
  const auto frames = DrivingCar();
  ExportOptions o;
  o.video_path = dir / "video.mp4";
  o.video.ffmpeg = dir / "bin/ffmpeg";  // bogus executable path
  const ExportResult res = ExportFrames(r, frames, o);
  EXPECT_EQ(res.status, ExportStatus::kEncodeFailed);
  EXPECT_EQ(res.frames_dir, dir / "video_frames");
  EXPECT_TRUE(res.video_path.empty());
  EXPECT_FALSE(fs::exists(o.video_path));
  EXPECT_NE(res.message.find("ffmpeg not found"), std::string::npos) << res.message;
  EXPECT_NE(res.message.find(res.frames_dir.string()), std::string::npos) << res.message;
  for (int i = 0; i < 12; ++i) EXPECT_TRUE(fs::exists(res.frames_dir / FrameFileName(i))) << i;
  EXPECT_TRUE(ReadPng(res.frames_dir / FrameFileName(11)) == r.Render(frames[11]));
}

TEST(ExportFrames, FailedEncodeKeepsTheAskedForFramesFolder) {
  const fs::path dir = OutDir("export_fail");
  SceneRenderer r(Small(), StaticScene{});
  ExportOptions o;
  o.frames_dir = dir / "frames";
  o.video_path = dir / "video.mp4";
  o.video.ffmpeg = FakeFailingFfmpeg(dir);
  const ExportResult res = ExportFrames(r, DrivingCar(), o);
  EXPECT_EQ(res.status, ExportStatus::kEncodeFailed);
  EXPECT_EQ(res.frames_dir, o.frames_dir);
  EXPECT_NE(res.message.find("Unknown encoder"), std::string::npos) << res.message;
  EXPECT_NE(res.message.find(o.frames_dir.string()), std::string::npos) << res.message;
  EXPECT_TRUE(fs::exists(o.frames_dir / "frame_000011.png"));
  EXPECT_FALSE(fs::exists(o.video_path));
}

TEST(ExportFrames, NoOutputIsRejected) {
  SceneRenderer r(Small(), StaticScene{});
  const auto frames = DrivingCar();
  EXPECT_THROW(ExportFrames(r, frames, ExportOptions{}), std::invalid_argument);
}

}  // namespace
}  // namespace turnlab::render
