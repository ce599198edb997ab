// Frames per second of the off-screen renderer at 1280x720 on the example intersection
// (render/example_scene.h: ~500 static triangles, 15 vehicles, path, conflict points, HUD).
//   BM_Render/<msaa>/<camera>: render + read-back (camera 0 = bird's-eye, 1 = chase)
//   BM_Export/<msaa>: render + pipe to ffmpeg (libx264 veryfast, yuv420p) until the MP4 is done
// Run: build/bench/render_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "render/example_scene.h"
#include "render/frame_export.h"
#include "render/scene_renderer.h"

namespace {

using namespace turnlab::render;

RenderOptions Options(int msaa, int camera) {
  RenderOptions o;
  o.width = 1280;
  o.height = 720;
  o.msaa_samples = msaa;
  o.camera.mode = camera == 0 ? "birdseye" : "chase";
  o.camera.half_extent = 32.0;
  return o;
}

std::vector<FrameScene> Frames(int n) {
  std::vector<FrameScene> frames;
  for (int i = 0; i < n; ++i) frames.push_back(MakeExampleFrame(10.0 * i / n));
  return frames;
}

void BM_Render(benchmark::State& state) {
  SceneRenderer renderer(
      Options(static_cast<int>(state.range(0)), static_cast<int>(state.range(1))),
      MakeExampleIntersection());
  const std::vector<FrameScene> frames = Frames(100);
  Image image;
  std::size_t i = 0;
  for (auto _ : state) {
    renderer.RenderInto(frames[i++ % frames.size()], image);
    benchmark::DoNotOptimize(image.rgba.data());
  }
  state.counters["fps"] =
      benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["static_tris"] = renderer.static_triangles();
  state.counters["dynamic_tris"] = renderer.dynamic_triangles();
}
BENCHMARK(BM_Render)
    ->ArgsProduct({{1, 4}, {0, 1}})
    ->ArgNames({"msaa", "camera"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_Export(benchmark::State& state) {
  SceneRenderer renderer(Options(static_cast<int>(state.range(0)), 0), MakeExampleIntersection());
  const std::vector<FrameScene> frames = Frames(150);  // 5 s of video at 30 frames/s
  const std::filesystem::path video =
      std::filesystem::temp_directory_path() / "turnlab_render_bench.mp4";
  ExportOptions options;
  options.video_path = video;
  for (auto _ : state) {
    const ExportResult result = ExportFrames(renderer, frames, options);
    if (!result.ok()) state.SkipWithError(result.message.c_str());
  }
  std::filesystem::remove(video);
  state.counters["fps"] = benchmark::Counter(
      static_cast<double>(state.iterations() * frames.size()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Export)
    ->Arg(1)
    ->Arg(4)
    ->ArgName("msaa")
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
