// Draws a StaticScene and a FrameScene off screen (OSMesa, OpenGL 3.3 core) into an RGBA image:
// flat road surfaces and markings, lit boxes for vehicles (body, glass cabin, wheels), the
// planned path as a ribbon, conflict points as discs, and a HUD with anti-aliased text.
//
// Rendering is deterministic: the same scenes and options give bit-identical pixels.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/fields.h"
#include "common/vec2.h"
#include "render/image.h"
#include "render/scene.h"

namespace turnlab::render {

enum class CameraMode {
  kBirdsEye,  // orthographic, straight down, north up, centred on (center_x, center_y)
  kChase,     // perspective, behind and above the ego, looking along its heading
};

/// "birdseye" or "chase"; throws std::invalid_argument naming the value otherwise.
CameraMode ParseCameraMode(std::string_view name);

struct CameraOptions {
  std::string mode = "birdseye";   // "birdseye" | "chase"
  double center_x = 0.0;           // [m] bird's-eye centre, east
  double center_y = 0.0;           // [m] bird's-eye centre, north
  double half_extent = 40.0;       // [m] bird's-eye: half of the visible height (width by aspect)
  double chase_distance = 16.0;    // [m] chase: camera this far behind the ego's centre
  double chase_height = 9.0;       // [m] chase: camera height above the road
  double chase_look_ahead = 10.0;  // [m] chase: looks at the road this far ahead of the ego
  double chase_fov = 55.0;         // [deg] chase: vertical field of view

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"mode",
                "",
                "camera: bird's-eye over the intersection or chase behind the ego",
                Range::Any(),
                {"birdseye", "chase"}},
      mode);
    v(FieldInfo{"center_x", "m", "bird's-eye centre, east"}, center_x);
    v(FieldInfo{"center_y", "m", "bird's-eye centre, north"}, center_y);
    v(FieldInfo{"half_extent", "m", "bird's-eye half of the visible height", Range::Positive()},
      half_extent);
    v(FieldInfo{"chase_distance", "m", "chase camera distance behind the ego",
                Range::NonNegative()},
      chase_distance);
    v(FieldInfo{"chase_height", "m", "chase camera height", Range::Positive()}, chase_height);
    v(FieldInfo{"chase_look_ahead", "m", "chase camera target ahead of the ego", Range::Any()},
      chase_look_ahead);
    v(FieldInfo{"chase_fov", "deg", "chase vertical field of view", Range::Closed(10.0, 120.0)},
      chase_fov);
  }
};

struct RenderOptions {
  int width = 1280;        // [px]
  int height = 720;        // [px]
  int msaa_samples = 1;    // 4: 4x MSAA, ~5x the time on llvmpipe; 1: no MSAA, and the
                           // bird's-eye view anti-aliases flat outlines with 1 px fringes
  bool draw_hud = true;    // HUD panel and vehicle labels
  double font_size = 0.0;  // [px] HUD text size; 0: height / 34
  std::string font_path = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
  CameraOptions camera;

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"width", "px", "image width", Range::Closed(16, 8192)}, width);
    v(FieldInfo{"height", "px", "image height", Range::Closed(16, 8192)}, height);
    v(FieldInfo{"msaa_samples", "", "multisample anti-aliasing samples (1, 2, 4 or 8)",
                Range::Closed(1, 8)},
      msaa_samples);
    v(FieldInfo{"draw_hud", "", "draw the HUD panel and vehicle labels"}, draw_hud);
    v(FieldInfo{"font_size", "px", "HUD text size, 0 for height / 34", Range::Closed(0, 200)},
      font_size);
    v(FieldInfo{"font_path", "", "TrueType font of the HUD"}, font_path);
    v.Section("camera", "camera placement", camera);
  }
};

/// The colours of the legend (docs/rendering.md); every field can be changed.
struct Palette {
  Color asphalt = {0.33f, 0.34f, 0.36f, 1.0f};
  Color median = {0.70f, 0.70f, 0.66f, 1.0f};
  Color sidewalk = {0.78f, 0.76f, 0.72f, 1.0f};
  Color grass = {0.56f, 0.68f, 0.45f, 1.0f};
  Color ego = {0.10f, 0.42f, 0.95f, 1.0f};
  Color oncoming = {0.80f, 0.80f, 0.82f, 1.0f};
  Color cooperating = {1.00f, 0.75f, 0.05f, 1.0f};
  Color yielding = {0.15f, 0.72f, 0.30f, 1.0f};
  Color preempting = {0.90f, 0.18f, 0.15f, 1.0f};
  Color other = {0.62f, 0.55f, 0.48f, 1.0f};
  Color glass = {0.12f, 0.15f, 0.20f, 1.0f};
  Color tyre = {0.08f, 0.08f, 0.08f, 1.0f};
  Color highlight = {1.00f, 0.85f, 0.10f, 0.85f};  // ring under the cooperating vehicle
  Color path = {0.00f, 0.85f, 0.95f, 0.75f};
  Color conflict_point = {0.95f, 0.10f, 0.60f, 0.85f};
  Color hud_panel = {0.05f, 0.06f, 0.08f, 0.72f};
  Color hud_text = {1.0f, 1.0f, 1.0f, 1.0f};
  Color signal_green = {0.10f, 0.90f, 0.30f, 1.0f};
  Color signal_yellow = {1.00f, 0.78f, 0.00f, 1.0f};
  Color signal_red = {0.95f, 0.08f, 0.05f, 1.0f};
  Color signal_post = {0.12f, 0.12f, 0.13f, 1.0f};
  double tint_share = 0.7;  // yielding / preempting body = mix(body, tint, share)
};

/// The colour a vehicle's body is drawn in: its body_color or the role's palette colour, mixed
/// with the yielding / preempting tint (Palette::tint_share).
Color BodyColor(const Vehicle& vehicle, const Palette& palette);

/// The HUD text lines a frame shows, in order ("t = 3.20 s    v_ego = 4.51 m/s", ...).
std::vector<std::string> HudLines(const Hud& hud);

/// Renders scenes with one off-screen context. Construction uploads the static scene once;
/// Render() then uploads only the frame's dynamic geometry. Not thread-safe.
class SceneRenderer {
 public:
  /// Creates the GL context, shaders, framebuffers, the font atlas and the static geometry.
  /// Throws std::invalid_argument for invalid options (the message names the field) or a
  /// malformed static scene, std::runtime_error when GL or the font cannot be set up.
  SceneRenderer(const RenderOptions& options, const StaticScene& scene,
                const Palette& palette = {});
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  /// Draws `frame` over the static scene and reads the pixels back.
  /// Precondition for the chase camera: one vehicle has role kEgo (else std::invalid_argument).
  Image Render(const FrameScene& frame);
  /// As Render(), into `image` (reusing its storage: no allocation after the first frame).
  void RenderInto(const FrameScene& frame, Image& image);

  /// Where the world point `p` lands in the image for `frame`'s camera: pixel coordinates
  /// (x right, y down; pixel (i, j) covers [i, i+1) x [j, j+1)), nullopt when p lies behind the
  /// camera or outside the view volume.
  std::optional<Vec2> ProjectToPixel(const FrameScene& frame, const Vec3& p) const;

  /// Replaces the camera for the following frames (validated like the constructor's options).
  void SetCamera(const CameraOptions& camera);

  const RenderOptions& options() const { return options_; }
  const Palette& palette() const { return palette_; }
  /// GL version and renderer strings of the context.
  std::string gl_description() const;
  /// Triangles of the static scene (uploaded once) and of the last frame's dynamic geometry.
  int static_triangles() const;
  int dynamic_triangles() const;

 private:
  void UploadStatic();
  struct Impl;
  RenderOptions options_;
  Palette palette_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace turnlab::render
