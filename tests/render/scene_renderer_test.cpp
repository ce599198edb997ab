// Claims about SceneRenderer: where things land in the image, their colours, determinism, HUD.
#include "render/scene_renderer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>

#include "render/example_scene.h"

namespace turnlab::render {
namespace {

std::array<int, 3> Rgb(const Image& im, int x, int y) {
  const std::uint8_t* p = im.At(x, y);
  return {p[0], p[1], p[2]};
}
std::array<int, 3> Bytes(const Color& c) {
  return {static_cast<int>(std::lround(c.r * 255)), static_cast<int>(std::lround(c.g * 255)),
          static_cast<int>(std::lround(c.b * 255))};
}
void ExpectNear(const std::array<int, 3>& got, const std::array<int, 3>& want, int tol,
                const std::string& where) {
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], want[k], tol) << where << " channel " << k;
}

RenderOptions SmallBirdsEye() {
  RenderOptions o;
  o.width = 320;
  o.height = 180;
  o.draw_hud = false;
  o.camera.center_x = 0.0;
  o.camera.center_y = 0.0;
  o.camera.half_extent = 20.0;
  return o;
}

FrameScene OneEgo(double x, double y, double yaw) {
  FrameScene f;
  Vehicle ego;
  ego.pose = {{x, y}, yaw};
  ego.role = VehicleRole::kEgo;
  f.vehicles.push_back(ego);
  return f;
}

TEST(SceneRenderer, BirdsEyeProjectionMatchesHandComputedPixel) {
  // 320x180, half extent 20 m vertically: 4.5 px/m, centre pixel (160, 90), north up
  SceneRenderer r(SmallBirdsEye(), StaticScene{});
  const auto px = r.ProjectToPixel(FrameScene{}, {10.0, -5.0, 1.0});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x, 160.0 + 10.0 * 4.5, 1e-9);
  EXPECT_NEAR(px->y, 90.0 + 5.0 * 4.5, 1e-9);
  EXPECT_FALSE(r.ProjectToPixel(FrameScene{}, {60.0, 0.0, 0.0}).has_value());  // off screen
}

TEST(SceneRenderer, EgoColourSitsAtItsProjectedPixelAndBackgroundElsewhere) {
  StaticScene scene;  // nothing but the ground colour
  SceneRenderer r(SmallBirdsEye(), scene);
  const FrameScene f = OneEgo(10.0, -5.0, 0.3);
  const Image im = r.Render(f);
  ASSERT_EQ(im.width, 320);
  ASSERT_EQ(im.height, 180);
  const auto px = r.ProjectToPixel(f, {10.0, -5.0, f.vehicles[0].height});
  ASSERT_TRUE(px.has_value());
  // the roof, seen from straight above, shows the ego's palette colour unshaded
  ExpectNear(Rgb(im, static_cast<int>(px->x), static_cast<int>(px->y)), Bytes(r.palette().ego), 2,
             "ego centre");
  // 4 m from the ego in any direction, and at the corners, only the ground remains
  for (const Vec2 d : {Vec2{4.0, 0.0}, Vec2{-4.0, 0.0}, Vec2{0.0, 4.0}, Vec2{0.0, -4.0}}) {
    const auto q = r.ProjectToPixel(f, {10.0 + d.x, -5.0 + d.y, 0.0});
    ASSERT_TRUE(q.has_value());
    ExpectNear(Rgb(im, static_cast<int>(q->x), static_cast<int>(q->y)), Bytes(scene.ground), 0,
               "ground near the ego");
  }
  ExpectNear(Rgb(im, 0, 0), Bytes(scene.ground), 0, "top-left corner");
  ExpectNear(Rgb(im, 319, 179), Bytes(scene.ground), 0, "bottom-right corner");
  // row 0 is the top: the ego (south of the centre) lies in the lower half
  EXPECT_GT(px->y, 90.0);
}

TEST(SceneRenderer, ChaseCameraPutsTheEgoInTheLowerMiddle) {
  RenderOptions o = SmallBirdsEye();
  o.camera.mode = "chase";
  SceneRenderer r(o, StaticScene{});
  const FrameScene f = OneEgo(30.0, 12.0, 2.0);
  const auto px = r.ProjectToPixel(f, {30.0, 12.0, f.vehicles[0].height});
  ASSERT_TRUE(px.has_value());
  EXPECT_NEAR(px->x, 160.0, 1e-6);  // the camera looks along the ego's heading
  EXPECT_GT(px->y, 90.0);
  const Image im = r.Render(f);
  // the roof faces up, so it has the unshaded palette colour in any view
  ExpectNear(Rgb(im, static_cast<int>(px->x), static_cast<int>(px->y) + 2), Bytes(r.palette().ego),
             3, "ego roof in the chase view");
}

// pixels that are neither the ground nor the disc colour (within 2 per channel)
int BlendedPixels(const Image& im, const std::array<int, 3>& a, const std::array<int, 3>& b) {
  int n = 0;
  for (int y = 0; y < im.height; ++y) {
    for (int x = 0; x < im.width; ++x) {
      const auto c = Rgb(im, x, y);
      const auto is = [&](const std::array<int, 3>& k) {
        return std::abs(c[0] - k[0]) <= 2 && std::abs(c[1] - k[1]) <= 2 &&
               std::abs(c[2] - k[2]) <= 2;
      };
      n += !is(a) && !is(b);
    }
  }
  return n;
}

TEST(SceneRenderer, BirdsEyeOutlinesAreAntiAliasedWithAndWithoutMsaa) {
  // a red disc of radius 2 m (9 px): its rim, ~57 px around, must blend into the ground
  FrameScene f;
  const Color red{1.0f, 0.0f, 0.0f, 1.0f};
  f.conflict_points.push_back({{0.3, 0.2}, 2.0, red});
  const StaticScene scene;
  for (int msaa : {1, 4}) {
    RenderOptions o = SmallBirdsEye();
    o.msaa_samples = msaa;
    SceneRenderer r(o, scene);
    const int blended = BlendedPixels(r.Render(f), Bytes(scene.ground), Bytes(red));
    EXPECT_GT(blended, 30) << "msaa " << msaa;
    EXPECT_LT(blended, 200) << "msaa " << msaa;  // only the rim
  }
}

TEST(SceneRenderer, ChaseCameraWithoutEgoIsRejected) {
  RenderOptions o = SmallBirdsEye();
  o.camera.mode = "chase";
  SceneRenderer r(o, StaticScene{});
  FrameScene f = OneEgo(0.0, 0.0, 0.0);
  f.vehicles[0].role = VehicleRole::kOncoming;
  EXPECT_THROW(r.Render(f), std::invalid_argument);
}

TEST(SceneRenderer, InvalidOptionsNameTheField) {
  RenderOptions o = SmallBirdsEye();
  o.camera.half_extent = -1.0;
  try {
    SceneRenderer r(o, StaticScene{});
    FAIL() << "accepted a negative half extent";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("camera.half_extent"), std::string::npos) << e.what();
  }
}

TEST(SceneRenderer, SameScenesGiveIdenticalPixels) {
  RenderOptions o = SmallBirdsEye();
  o.draw_hud = true;
  o.camera.half_extent = 35.0;
  const StaticScene scene = MakeExampleIntersection();
  SceneRenderer a(o, scene);
  const Image first = a.Render(MakeExampleFrame(3.0));
  a.Render(MakeExampleFrame(5.0));  // something else in between
  const Image again = a.Render(MakeExampleFrame(3.0));
  SceneRenderer b(o, scene);
  const Image other = b.Render(MakeExampleFrame(3.0));
  EXPECT_TRUE(first == again);
  EXPECT_TRUE(first == other);
  EXPECT_FALSE(first == a.Render(MakeExampleFrame(5.0)));
}

TEST(SceneRenderer, RolesPickPaletteColoursAndTints) {
  const Palette p;
  Vehicle v;
  v.role = VehicleRole::kYielding;
  const Color y = BodyColor(v, p);
  // mix(oncoming, yielding, 0.7) channel by channel
  EXPECT_NEAR(y.g, p.oncoming.g + (p.yielding.g - p.oncoming.g) * 0.7f, 1e-6);
  v.role = VehicleRole::kPreempting;
  EXPECT_NEAR(BodyColor(v, p).r, p.oncoming.r + (p.preempting.r - p.oncoming.r) * 0.7f, 1e-6);
  v.role = VehicleRole::kEgo;
  EXPECT_EQ(BodyColor(v, p), p.ego);
  v.body_color = Color{0.1f, 0.2f, 0.3f, 1.0f};
  EXPECT_EQ(BodyColor(v, p), *v.body_color);
}

TEST(Hud, LinesShowFieldsWithUnitsAndTheYieldComparison) {
  Hud hud;
  hud.time = 3.2;
  hud.ego_speed = 4.505;
  hud.decision = "go before #3";
  hud.a_c = -0.5;
  hud.threshold_h = -1.13;
  hud.lines = {"free text"};
  const auto lines = HudLines(hud);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_EQ(lines[0], "t = 3.20 s    v_ego = 4.50 m/s");
  EXPECT_EQ(lines[1], "decision: go before #3");
  EXPECT_EQ(lines[2], "a_c = -0.50 m/s²  >  H = -1.13 m/s²");  // -0.5 > -1.13: yields
  EXPECT_EQ(lines[3], "free text");
  hud.a_c = -2.0;
  EXPECT_EQ(HudLines(hud)[2], "a_c = -2.00 m/s²  ≤  H = -1.13 m/s²");
  EXPECT_TRUE(HudLines(Hud{}).empty());
}

TEST(Hud, SignalLineShowsThePhaseAndTheTimeLeft) {
  Hud hud;
  hud.signal = "yellow";
  hud.signal_left = 3.04;
  ASSERT_EQ(HudLines(hud).size(), 1u);
  EXPECT_EQ(HudLines(hud)[0], "signal: yellow, 3.0 s left");
}

TEST(SceneRenderer, SignalHeadLampShowsItsPhaseColourFromAbove) {
  StaticScene scene;
  SceneRenderer r(SmallBirdsEye(), scene);
  FrameScene f;
  f.signal_heads.push_back({{-6.0, 4.0}, SignalLamp::kRed});
  f.signal_heads.push_back({{6.0, 4.0}, SignalLamp::kYellow});
  f.signal_heads.push_back({{0.0, -6.0}, SignalLamp::kGreen});
  const Image im = r.Render(f);
  const auto at = [&](double x, double y) {
    const auto px = r.ProjectToPixel(f, {x, y, 3.5});
    EXPECT_TRUE(px.has_value());
    return Rgb(im, static_cast<int>(px->x), static_cast<int>(px->y));
  };
  ExpectNear(at(-6.0, 4.0), Bytes(r.palette().signal_red), 2, "red lamp");
  ExpectNear(at(6.0, 4.0), Bytes(r.palette().signal_yellow), 2, "yellow lamp");
  ExpectNear(at(0.0, -6.0), Bytes(r.palette().signal_green), 2, "green lamp");
  ExpectNear(at(0.0, 4.0), Bytes(scene.ground), 0, "between the heads");
}

// bright pixels (all channels > 200) in the top-left quarter, where the HUD panel sits
int BrightPixelsTopLeft(const Image& im) {
  int n = 0;
  for (int y = 0; y < im.height / 2; ++y) {
    for (int x = 0; x < im.width / 2; ++x) {
      const std::uint8_t* p = im.At(x, y);
      n += p[0] > 200 && p[1] > 200 && p[2] > 200;
    }
  }
  return n;
}

TEST(Hud, TextDrawsBrightPixelsInsideThePanel) {
  RenderOptions o = SmallBirdsEye();
  o.width = 640;
  o.height = 360;
  o.draw_hud = true;
  StaticScene dark;
  dark.ground = {0.2f, 0.2f, 0.2f, 1.0f};
  SceneRenderer r(o, dark);
  FrameScene f;
  EXPECT_EQ(BrightPixelsTopLeft(r.Render(f)), 0);
  f.hud.time = 12.5;
  f.hud.ego_speed = 5.0;
  f.hud.decision = "yield to #4";
  const Image im = r.Render(f);
  const int bright = BrightPixelsTopLeft(im);
  EXPECT_GT(bright, 150);  // three lines of white glyphs at ~11 px
  // and anti-aliased: glyph edges have intermediate greys, not just panel and white
  int grey = 0;
  for (int y = 0; y < 60; ++y) {
    for (int x = 0; x < 200; ++x) {
      const int v = im.At(x, y)[0];
      grey += v > 80 && v < 190;
    }
  }
  EXPECT_GT(grey, 50);
}

}  // namespace
}  // namespace turnlab::render
