// A top-down frame of a simple four-leg intersection matches a small golden image.
// Regenerate after an intended change of the look: TURNLAB_UPDATE_GOLDEN=1 (then look at it).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "render/png_writer.h"
#include "render/scene_renderer.h"

namespace turnlab::render {
namespace {

const std::filesystem::path kGolden =
    std::filesystem::path(TURNLAB_SOURCE_DIR) / "tests/render/golden/intersection_160x90.png";

// asphalt cross of half width 7 m, a dashed centre line on each leg, stop lines on the approach
// halves (right-hand traffic), a crosswalk on the east leg
StaticScene FourLegIntersection() {
  StaticScene s;
  const double a = 7.0, e = 60.0;
  s.surfaces.push_back({SurfaceKind::kAsphalt,
                        {{-a, -e},
                         {a, -e},
                         {a, -a},
                         {e, -a},
                         {e, a},
                         {a, a},
                         {a, e},
                         {-a, e},
                         {-a, a},
                         {-e, a},
                         {-e, -a},
                         {-a, -a}},
                        {}});
  Marking centre;
  centre.dashed = true;
  centre.width = 0.3;
  centre.dash_length = 3.0;
  centre.gap_length = 3.0;
  for (const auto& [p, q] : {std::pair<Vec2, Vec2>{{a + 1, 0}, {e, 0}},
                             {{-a - 1, 0}, {-e, 0}},
                             {{0, a + 1}, {0, e}},
                             {{0, -a - 1}, {0, -e}}}) {
    centre.points = {p, q};
    s.markings.push_back(centre);
  }
  // stop lines across the approach lanes: east leg north half, west leg south half, ...
  const double stop = a + 5.0;
  s.stop_lines.push_back({{stop, 0}, {stop, a}, 0.6});
  s.stop_lines.push_back({{-stop, 0}, {-stop, -a}, 0.6});
  s.stop_lines.push_back({{0, stop}, {-a, stop}, 0.6});
  s.stop_lines.push_back({{0, -stop}, {a, -stop}, 0.6});
  s.crosswalks.push_back({{a + 2.5, -a}, {a + 2.5, a}, 3.0, 0.8, 0.8});
  return s;
}

TEST(GoldenImage, TopDownIntersectionMatchesGolden) {
  RenderOptions o;
  o.width = 160;
  o.height = 90;
  o.draw_hud = false;
  o.msaa_samples = 4;  // the multisample path (the other tests use the default, 1)
  o.camera.half_extent = 18.0;
  SceneRenderer r(o, FourLegIntersection());
  const Image im = r.Render(FrameScene{});

  const char* update = std::getenv("TURNLAB_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    WritePng(kGolden, im, 9);
    std::printf("rewrote %s\n", kGolden.c_str());
  }
  const Image golden = ReadPng(kGolden);
  ASSERT_EQ(golden.width, im.width);
  ASSERT_EQ(golden.height, im.height);
  double sum = 0.0;
  int differing = 0;  // pixels with a channel off by more than 24
  for (std::size_t i = 0; i < im.rgba.size(); i += 4) {
    int worst = 0;
    for (int c = 0; c < 3; ++c) {
      const int d = std::abs(int(im.rgba[i + c]) - int(golden.rgba[i + c]));
      sum += d;
      worst = std::max(worst, d);
    }
    differing += worst > 24;
  }
  const double pixels = static_cast<double>(im.width) * im.height;
  EXPECT_LT(sum / (3.0 * pixels), 1.0) << "mean absolute difference per channel";
  EXPECT_LT(differing / pixels, 0.01) << "share of differing pixels";

  // and the picture is what the scene says: asphalt at the centre, grass in the corners,
  // the white stop line of the east leg
  const Palette p;
  const auto near = [](const std::uint8_t* px, const Color& c) {
    return std::abs(px[0] - std::lround(c.r * 255)) <= 2 &&
           std::abs(px[1] - std::lround(c.g * 255)) <= 2 &&
           std::abs(px[2] - std::lround(c.b * 255)) <= 2;
  };
  EXPECT_TRUE(near(im.At(80 + 6, 45 + 6), p.asphalt));
  EXPECT_TRUE(near(im.At(2, 2), StaticScene{}.ground));
  const auto stop = r.ProjectToPixel(FrameScene{}, {12.0, 3.5, 0.0});
  ASSERT_TRUE(stop.has_value());
  EXPECT_GT(im.At(static_cast<int>(stop->x), static_cast<int>(stop->y))[0], 200);
}

}  // namespace
}  // namespace turnlab::render
