#include "render/scene_renderer.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

#include "render/internal/gl_api.h"
#include "render/internal/glyph_atlas.h"
#include "render/internal/mesh_builder.h"
#include "render/osmesa_context.h"

namespace turnlab::render {

namespace gl = internal::gl;
using internal::MeshBuilder;
using internal::Vertex;

namespace {

// heights of the flat layers [m]; drawn in painter's order, so these only matter for picking
constexpr double kZMarking = 0.01;
constexpr double kZOverlay = 0.02;
constexpr double kGroundHalfSize = 2000.0;  // [m] grass plane under everything
constexpr int kGroundVertices = 6;          // the grass plane's two triangles
constexpr Color kSky = {0.80f, 0.86f, 0.92f, 1.0f};

struct HudVertex {
  float x, y, u, v;
  std::uint8_t r, g, b, a;
};
static_assert(sizeof(HudVertex) == 20);

constexpr const char* kWorldVs = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec4 a_color;
uniform mat4 u_view_proj;
out vec4 v_color;
void main() {
  gl_Position = u_view_proj * vec4(a_pos, 1.0);
  v_color = a_color;
})";
constexpr const char* kWorldFs = R"(#version 330 core
in vec4 v_color;
out vec4 frag_color;
void main() { frag_color = v_color; })";
constexpr const char* kHudVs = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
layout(location = 1) in vec2 a_uv;
layout(location = 2) in vec4 a_color;
uniform vec2 u_viewport;
out vec2 v_uv;
out vec4 v_color;
void main() {
  gl_Position = vec4(a_pos.x / u_viewport.x * 2.0 - 1.0, 1.0 - a_pos.y / u_viewport.y * 2.0,
                     0.0, 1.0);
  v_uv = a_uv;
  v_color = a_color;
})";
constexpr const char* kHudFs = R"(#version 330 core
in vec2 v_uv;
in vec4 v_color;
uniform sampler2D u_atlas;
out vec4 frag_color;
void main() { frag_color = vec4(v_color.rgb, v_color.a * texture(u_atlas, v_uv).r); })";

GLuint Compile(GLenum type, const char* source) {
  const GLuint s = gl::CreateShader(type);
  gl::ShaderSource(s, 1, &source, nullptr);
  gl::CompileShader(s);
  GLint ok = 0;
  gl::GetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl::GetShaderInfoLog(s, sizeof log, nullptr, log);
    gl::DeleteShader(s);
    throw std::runtime_error(std::string("GL shader compilation failed: ") + log);
  }
  return s;
}

GLuint Link(const char* vs, const char* fs) {
  const GLuint v = Compile(GL_VERTEX_SHADER, vs), f = Compile(GL_FRAGMENT_SHADER, fs);
  const GLuint p = gl::CreateProgram();
  gl::AttachShader(p, v);
  gl::AttachShader(p, f);
  gl::LinkProgram(p);
  gl::DeleteShader(v);
  gl::DeleteShader(f);
  GLint ok = 0;
  gl::GetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[2048] = {};
    gl::GetProgramInfoLog(p, sizeof log, nullptr, log);
    gl::DeleteProgram(p);
    throw std::runtime_error(std::string("GL program link failed: ") + log);
  }
  return p;
}

Color Mix(const Color& a, const Color& b, double t) {
  const auto f = static_cast<float>(t);
  return {a.r + (b.r - a.r) * f, a.g + (b.g - a.g) * f, a.b + (b.b - a.b) * f, a.a};
}

std::array<std::uint8_t, 4> Bytes(const Color& c) {
  const auto b = [](float x) {
    return static_cast<std::uint8_t>(std::lround(std::clamp(x, 0.0f, 1.0f) * 255.0f));
  };
  return {b(c.r), b(c.g), b(c.b), b(c.a)};
}

const Vehicle* FindEgo(const FrameScene& frame) {
  for (const Vehicle& v : frame.vehicles) {
    if (v.role == VehicleRole::kEgo) return &v;
  }
  return nullptr;
}

Eigen::Matrix4d ViewProjection(CameraMode mode, const CameraOptions& cam, int width, int height,
                               const FrameScene& frame) {
  const double aspect = static_cast<double>(width) / height;
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  if (mode == CameraMode::kBirdsEye) {
    // orthographic, straight down, north up; z in [-20, 80] m maps to depth 1..-1
    const double hy = cam.half_extent, hx = cam.half_extent * aspect;
    m(0, 0) = 1.0 / hx;
    m(0, 3) = -cam.center_x / hx;
    m(1, 1) = 1.0 / hy;
    m(1, 3) = -cam.center_y / hy;
    m(2, 2) = -1.0 / 50.0;
    m(2, 3) = 30.0 / 50.0;
    m(3, 3) = 1.0;
    return m;
  }
  const Vehicle* ego = FindEgo(frame);
  if (ego == nullptr) {
    throw std::invalid_argument("chase camera: the frame has no vehicle with role kEgo");
  }
  const Vec2 f2 = ego->pose.forward();
  const Eigen::Vector3d eye(ego->pose.position.x - f2.x * cam.chase_distance,
                            ego->pose.position.y - f2.y * cam.chase_distance, cam.chase_height);
  const Eigen::Vector3d target(ego->pose.position.x + f2.x * cam.chase_look_ahead,
                               ego->pose.position.y + f2.y * cam.chase_look_ahead, 0.0);
  const Eigen::Vector3d f = (target - eye).normalized();
  const Eigen::Vector3d s = f.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  view.block<1, 3>(0, 0) = s.transpose();
  view.block<1, 3>(1, 0) = u.transpose();
  view.block<1, 3>(2, 0) = -f.transpose();
  view(0, 3) = -s.dot(eye);
  view(1, 3) = -u.dot(eye);
  view(2, 3) = f.dot(eye);
  const double near = 0.5, far = 4000.0;
  const double t = 1.0 / std::tan(0.5 * cam.chase_fov * std::numbers::pi / 180.0);
  Eigen::Matrix4d proj = Eigen::Matrix4d::Zero();
  proj(0, 0) = t / aspect;
  proj(1, 1) = t;
  proj(2, 2) = (far + near) / (near - far);
  proj(2, 3) = 2.0 * far * near / (near - far);
  proj(3, 2) = -1.0;
  return proj * view;
}

void CheckFinite(bool ok, const std::string& what) {
  if (!ok) throw std::invalid_argument("static scene: " + what);
}

void ValidateStatic(const StaticScene& s) {
  for (std::size_t i = 0; i < s.surfaces.size(); ++i) {
    const std::string name = "surfaces[" + std::to_string(i) + "]";
    CheckFinite(s.surfaces[i].outline.size() >= 3, name + " has fewer than 3 points");
    for (const Vec2& p : s.surfaces[i].outline) CheckFinite(IsFinite(p), name + " not finite");
  }
  for (std::size_t i = 0; i < s.markings.size(); ++i) {
    const Marking& m = s.markings[i];
    const std::string name = "markings[" + std::to_string(i) + "]";
    CheckFinite(m.points.size() >= 2, name + " has fewer than 2 points");
    CheckFinite(m.width > 0.0, name + ".width must be > 0");
    CheckFinite(!m.dashed || (m.dash_length > 0.0 && m.gap_length >= 0.0),
                name + " dash_length must be > 0 and gap_length >= 0");
    for (const Vec2& p : m.points) CheckFinite(IsFinite(p), name + " not finite");
  }
  for (std::size_t i = 0; i < s.crosswalks.size(); ++i) {
    const Crosswalk& c = s.crosswalks[i];
    CheckFinite(c.stripe_width > 0.0 && c.gap >= 0.0 && c.depth > 0.0,
                "crosswalks[" + std::to_string(i) +
                    "] needs stripe_width > 0, gap >= 0, "
                    "depth > 0");
  }
}

}  // namespace

CameraMode ParseCameraMode(std::string_view name) {
  if (name == "birdseye") return CameraMode::kBirdsEye;
  if (name == "chase") return CameraMode::kChase;
  throw std::invalid_argument("camera mode \"" + std::string(name) +
                              "\": expected birdseye or chase");
}

Color BodyColor(const Vehicle& v, const Palette& p) {
  switch (v.role) {
    case VehicleRole::kEgo:
      return v.body_color.value_or(p.ego);
    case VehicleRole::kCooperating:
      return v.body_color.value_or(p.cooperating);
    case VehicleRole::kYielding:
      return Mix(v.body_color.value_or(p.oncoming), p.yielding, p.tint_share);
    case VehicleRole::kPreempting:
      return Mix(v.body_color.value_or(p.oncoming), p.preempting, p.tint_share);
    case VehicleRole::kOncoming:
      return v.body_color.value_or(p.oncoming);
    case VehicleRole::kOther:
      break;
  }
  return v.body_color.value_or(p.other);
}

std::vector<std::string> HudLines(const Hud& hud) {
  std::vector<std::string> lines;
  char buf[160];
  if (hud.time || hud.ego_speed) {
    std::string line;
    if (hud.time) {
      std::snprintf(buf, sizeof buf, "t = %.2f s", *hud.time);
      line += buf;
    }
    if (hud.ego_speed) {
      std::snprintf(buf, sizeof buf, "%sv_ego = %.2f m/s", line.empty() ? "" : "    ",
                    *hud.ego_speed);
      line += buf;
    }
    lines.push_back(line);
  }
  if (!hud.decision.empty()) lines.push_back("decision: " + hud.decision);
  if (hud.a_c && hud.threshold_h) {
    // the yield criterion: a cooperating vehicle yields when a_c > H (paper eq. 4)
    const char* rel = *hud.a_c > *hud.threshold_h ? ">" : "≤";
    std::snprintf(buf, sizeof buf, "a_c = %.2f m/s²  %s  H = %.2f m/s²", *hud.a_c, rel,
                  *hud.threshold_h);
    lines.push_back(buf);
  } else if (hud.a_c) {
    std::snprintf(buf, sizeof buf, "a_c = %.2f m/s²", *hud.a_c);
    lines.push_back(buf);
  } else if (hud.threshold_h) {
    std::snprintf(buf, sizeof buf, "H = %.2f m/s²", *hud.threshold_h);
    lines.push_back(buf);
  }
  if (!hud.signal.empty()) {
    std::string line = "signal: " + hud.signal;
    if (hud.signal_left) {
      std::snprintf(buf, sizeof buf, ", %.1f s left", *hud.signal_left);
      line += buf;
    }
    lines.push_back(line);
  }
  for (const std::string& l : hud.lines) lines.push_back(l);
  return lines;
}

struct SceneRenderer::Impl {
  explicit Impl(const RenderOptions& o) : context(o.width, o.height) {}

  OsmesaContext context;
  CameraMode mode = CameraMode::kBirdsEye;
  CameraOptions camera;
  Color ground;
  std::unique_ptr<internal::GlyphAtlas> atlas;

  GLuint world_program = 0, hud_program = 0;
  GLint world_view_proj = -1, hud_viewport = -1, hud_atlas = -1;
  GLuint static_vao = 0, static_vbo = 0, dynamic_vao = 0, dynamic_vbo = 0, hud_vao = 0, hud_vbo = 0,
         atlas_texture = 0;
  GLuint fbo = 0, color_rb = 0, depth_rb = 0;
  std::size_t dynamic_capacity = 0, hud_capacity = 0;  // [bytes] of the streaming buffers
  int static_vertices = 0;
  int static_fringe_start = 0;  // static vertices from here on are fringes
  int overlay_vertices = 0, opaque_vertices = 0, fringe_vertices = 0;
  StaticScene scene;    // kept to rebuild the static geometry when the fringe width changes
  double fringe = 0.0;  // [m] edge anti-aliasing fringe: one pixel in the bird's-eye view

  // per-frame scratch, kept to avoid allocations
  std::vector<Vertex> dynamic;
  std::vector<Vertex> opaque;
  std::vector<Vertex> fringes;
  std::vector<HudVertex> hud;
  std::vector<internal::GlyphQuad> quads;

  ~Impl() {
    context.MakeCurrent();
    gl::DeleteFramebuffers(1, &fbo);
    gl::DeleteRenderbuffers(1, &color_rb);
    gl::DeleteRenderbuffers(1, &depth_rb);
    gl::DeleteTextures(1, &atlas_texture);
    const GLuint vbos[] = {static_vbo, dynamic_vbo, hud_vbo};
    gl::DeleteBuffers(3, vbos);
    const GLuint vaos[] = {static_vao, dynamic_vao, hud_vao};
    gl::DeleteVertexArrays(3, vaos);
    gl::DeleteProgram(world_program);
    gl::DeleteProgram(hud_program);
  }
};

namespace {

void SetupWorldVao(GLuint vao, GLuint vbo) {
  gl::BindVertexArray(vao);
  gl::BindBuffer(GL_ARRAY_BUFFER, vbo);
  gl::EnableVertexAttribArray(0);
  gl::VertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, sizeof(Vertex), nullptr);
  gl::EnableVertexAttribArray(1);
  gl::VertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                          reinterpret_cast<const void*>(offsetof(Vertex, r)));
}

// uploads `bytes` into a streaming buffer, growing it when needed
void Stream(GLuint vbo, const void* data, std::size_t bytes, std::size_t& capacity) {
  gl::BindBuffer(GL_ARRAY_BUFFER, vbo);
  if (bytes > capacity) {
    capacity = std::max(bytes, 2 * capacity);
    gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(capacity), nullptr, GL_STREAM_DRAW);
  }
  if (bytes > 0) gl::BufferSubData(GL_ARRAY_BUFFER, 0, static_cast<GLsizeiptr>(bytes), data);
}

// the grass plane comes first (6 vertices): the bird's-eye view skips it and clears to its colour
// fringes go to `fringes`: drawn blended after all of the static scene (each lies outside its
// shape, so it hardly ever falls on a later layer)
void BuildStatic(const StaticScene& s, const Palette& p, double fringe, std::vector<Vertex>* out,
                 std::vector<Vertex>* fringes) {
  MeshBuilder mb(out);
  mb.SetFringe(fringe, fringes);
  const double g = kGroundHalfSize;
  mb.FlatPolygon({{-g, -g}, {g, -g}, {g, g}, {-g, g}}, 0.0, s.ground);
  const auto kind_color = [&](SurfaceKind k) {
    switch (k) {
      case SurfaceKind::kAsphalt:
        return p.asphalt;
      case SurfaceKind::kMedian:
        return p.median;
      case SurfaceKind::kSidewalk:
        return p.sidewalk;
      case SurfaceKind::kGrass:
        break;
    }
    return p.grass;
  };
  for (SurfaceKind k :
       {SurfaceKind::kGrass, SurfaceKind::kSidewalk, SurfaceKind::kAsphalt, SurfaceKind::kMedian}) {
    for (const SurfacePolygon& poly : s.surfaces) {
      if (poly.kind == k) mb.FlatPolygon(poly.outline, 0.0, poly.color.value_or(kind_color(k)));
    }
  }
  for (const Marking& m : s.markings) {
    if (m.dashed) {
      mb.DashedRibbon(m.points, m.width, m.dash_length, m.gap_length, kZMarking, m.color);
    } else {
      mb.Ribbon(m.points, m.width, kZMarking, m.color);
    }
  }
  const Color white = Marking{}.color;
  for (const StopLine& l : s.stop_lines) mb.Ribbon({l.a, l.b}, l.width, kZMarking, white);
  for (const Crosswalk& c : s.crosswalks) {
    const double length = Distance(c.a, c.b);
    if (length <= 0.0) continue;
    const Vec2 u = (c.b - c.a) / length, v = Perp(u);
    const int count = static_cast<int>((length + c.gap) / (c.stripe_width + c.gap));
    const double used = count * c.stripe_width + (count - 1) * c.gap;
    for (int k = 0; k < count; ++k) {
      const double t = 0.5 * (length - used) + k * (c.stripe_width + c.gap) + 0.5 * c.stripe_width;
      const Vec2 mid = c.a + u * t;
      mb.Ribbon({mid - v * (0.5 * c.depth), mid + v * (0.5 * c.depth)}, c.stripe_width, kZMarking,
                white);
    }
  }
}

// wheels without given poses are hidden under the body when seen from above: `draw_wheels` false
// leaves them out (saves 64 triangles a vehicle)
void BuildVehicle(const Vehicle& v, const Palette& p, bool draw_wheels, MeshBuilder& mb) {
  const Color body = BodyColor(v, p);
  const double L = v.length, W = v.width, H = v.height;
  const double clearance = std::min(0.25, 0.18 * H);
  const double body_top = 0.58 * H;
  // body, then a glass cabin whose roof shows the body colour from above
  mb.Box(v.pose, 0.0, 0.0, 0.5 * L, 0.5 * W, clearance, body_top, body);
  mb.Cabin(v.pose, -0.05 * L, 0.29 * L, 0.46 * W, -0.09 * L, 0.19 * L, 0.40 * W, body_top, H,
           p.glass, body);
  const double r = v.wheel_radius, ww = v.wheel_width;
  if (v.wheels.empty()) {
    if (!draw_wheels) return;
    const Vec2 left = v.pose.left();
    const Vec3 axle{left.x, left.y, 0.0}, up{0.0, 0.0, 1.0};
    for (double sx : {0.32, -0.32}) {
      for (double sy : {1.0, -1.0}) {
        const Vec2 c = v.pose.ToWorld({sx * L, sy * (0.5 * W - 0.5 * ww + 0.02)});
        mb.Wheel({c.x, c.y, r}, axle, up, r, ww, p.tyre);
      }
    }
    return;
  }
  for (const WheelPose& w : v.wheels) {
    const Eigen::Quaterniond q(w.orientation.w, w.orientation.x, w.orientation.y, w.orientation.z);
    const Eigen::Matrix3d R = q.normalized().toRotationMatrix();
    const Eigen::Vector3d axle = R.col(0), up = R.col(2);
    mb.Wheel(w.position, {axle.x(), axle.y(), axle.z()}, {up.x(), up.y(), up.z()}, r, ww, p.tyre);
  }
}

// a post 3 m tall and a lamp box 1.4 m wide on top of it (a few pixels in the bird's eye)
void BuildSignalHead(const SignalHead& head, const Palette& p, MeshBuilder& mb) {
  const Color lamp = head.lamp == SignalLamp::kGreen    ? p.signal_green
                     : head.lamp == SignalLamp::kYellow ? p.signal_yellow
                                                        : p.signal_red;
  const Pose2 pose{head.position, 0.0};
  mb.Box(pose, 0.0, 0.0, 0.12, 0.12, 0.0, 3.0, p.signal_post);
  mb.Box(pose, 0.0, 0.0, 0.7, 0.7, 3.0, 3.5, lamp);
}

}  // namespace

SceneRenderer::SceneRenderer(const RenderOptions& options, const StaticScene& scene,
                             const Palette& palette)
    : options_(options), palette_(palette) {
  const auto errors = ValidateFields(options_);
  if (!errors.empty()) throw std::invalid_argument("render options: " + errors.front());
  ValidateStatic(scene);
  impl_ = std::make_unique<Impl>(options_);
  impl_->ground = scene.ground;
  impl_->scene = scene;
  gl::Load(&OsmesaContext::GetProcAddress);
  SetCamera(options_.camera);
  Impl& m = *impl_;

  m.world_program = Link(kWorldVs, kWorldFs);
  m.world_view_proj = gl::GetUniformLocation(m.world_program, "u_view_proj");
  m.hud_program = Link(kHudVs, kHudFs);
  m.hud_viewport = gl::GetUniformLocation(m.hud_program, "u_viewport");
  m.hud_atlas = gl::GetUniformLocation(m.hud_program, "u_atlas");

  // static geometry: built and uploaded once (again only when SetCamera changes the fringe)
  gl::GenVertexArrays(1, &m.static_vao);
  gl::GenBuffers(1, &m.static_vbo);
  SetupWorldVao(m.static_vao, m.static_vbo);
  UploadStatic();
  gl::GenVertexArrays(1, &m.dynamic_vao);
  gl::GenBuffers(1, &m.dynamic_vbo);
  SetupWorldVao(m.dynamic_vao, m.dynamic_vbo);

  gl::GenVertexArrays(1, &m.hud_vao);
  gl::GenBuffers(1, &m.hud_vbo);
  gl::BindVertexArray(m.hud_vao);
  gl::BindBuffer(GL_ARRAY_BUFFER, m.hud_vbo);
  gl::EnableVertexAttribArray(0);
  gl::VertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(HudVertex), nullptr);
  gl::EnableVertexAttribArray(1);
  gl::VertexAttribPointer(1, 2, GL_FLOAT, GL_FALSE, sizeof(HudVertex),
                          reinterpret_cast<const void*>(offsetof(HudVertex, u)));
  gl::EnableVertexAttribArray(2);
  gl::VertexAttribPointer(2, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(HudVertex),
                          reinterpret_cast<const void*>(offsetof(HudVertex, r)));
  gl::BindVertexArray(0);

  if (options_.draw_hud) {
    const int px = options_.font_size > 0.0
                       ? static_cast<int>(std::lround(options_.font_size))
                       : std::max(8, static_cast<int>(std::lround(options_.height / 34.0)));
    m.atlas = std::make_unique<internal::GlyphAtlas>(options_.font_path, px);
    gl::GenTextures(1, &m.atlas_texture);
    gl::ActiveTexture(GL_TEXTURE0);
    gl::BindTexture(GL_TEXTURE_2D, m.atlas_texture);
    gl::PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    gl::TexImage2D(GL_TEXTURE_2D, 0, GL_R8, m.atlas->width(), m.atlas->height(), 0, GL_RED,
                   GL_UNSIGNED_BYTE, m.atlas->pixels().data());
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    gl::TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  }

  // multisample framebuffer, resolved into the context's buffer by a blit
  if (options_.msaa_samples > 1) {
    gl::GenFramebuffers(1, &m.fbo);
    gl::BindFramebuffer(GL_FRAMEBUFFER, m.fbo);
    gl::GenRenderbuffers(1, &m.color_rb);
    gl::BindRenderbuffer(GL_RENDERBUFFER, m.color_rb);
    gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, options_.msaa_samples, GL_RGBA8,
                                       options_.width, options_.height);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, m.color_rb);
    gl::GenRenderbuffers(1, &m.depth_rb);
    gl::BindRenderbuffer(GL_RENDERBUFFER, m.depth_rb);
    gl::RenderbufferStorageMultisample(GL_RENDERBUFFER, options_.msaa_samples, GL_DEPTH_COMPONENT24,
                                       options_.width, options_.height);
    gl::FramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, m.depth_rb);
    const GLenum status = gl::CheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw std::runtime_error("multisample framebuffer incomplete (status " +
                               std::to_string(status) + ") for " +
                               std::to_string(options_.msaa_samples) + " samples");
    }
    gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  if (const GLenum e = gl::GetError(); e != GL_NO_ERROR) {
    throw std::runtime_error("OpenGL error " + std::to_string(e) + " while setting up rendering");
  }
}

SceneRenderer::~SceneRenderer() = default;

void SceneRenderer::SetCamera(const CameraOptions& camera) {
  const auto errors = ValidateFields(camera, "camera.");
  if (!errors.empty()) throw std::invalid_argument("render options: " + errors.front());
  Impl& m = *impl_;
  m.mode = ParseCameraMode(camera.mode);
  m.camera = camera;
  options_.camera = camera;
  // without MSAA, flat outlines seen from above get a one-pixel alpha fringe
  const double fringe = m.mode == CameraMode::kBirdsEye && options_.msaa_samples <= 1
                            ? 2.0 * camera.half_extent / options_.height
                            : 0.0;
  if (fringe != m.fringe) {
    m.fringe = fringe;
    if (m.static_vbo != 0) UploadStatic();
  }
}

void SceneRenderer::UploadStatic() {
  Impl& m = *impl_;
  m.context.MakeCurrent();
  std::vector<Vertex> vertices, fringes;
  BuildStatic(m.scene, palette_, m.fringe, &vertices, &fringes);
  m.static_fringe_start = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), fringes.begin(), fringes.end());
  m.static_vertices = static_cast<int>(vertices.size());
  gl::BindBuffer(GL_ARRAY_BUFFER, m.static_vbo);
  gl::BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(Vertex)),
                 vertices.data(), GL_STATIC_DRAW);
}

std::string SceneRenderer::gl_description() const { return impl_->context.description(); }
int SceneRenderer::static_triangles() const { return impl_->static_vertices / 3; }
int SceneRenderer::dynamic_triangles() const {
  return (impl_->overlay_vertices + impl_->opaque_vertices + impl_->fringe_vertices) / 3;
}

std::optional<Vec2> SceneRenderer::ProjectToPixel(const FrameScene& frame, const Vec3& p) const {
  const Eigen::Matrix4d vp =
      ViewProjection(impl_->mode, impl_->camera, options_.width, options_.height, frame);
  const Eigen::Vector4d clip = vp * Eigen::Vector4d(p.x, p.y, p.z, 1.0);
  if (clip.w() <= 0.0) return std::nullopt;
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  if (ndc.cwiseAbs().maxCoeff() > 1.0) return std::nullopt;
  return Vec2{0.5 * (ndc.x() + 1.0) * options_.width, 0.5 * (1.0 - ndc.y()) * options_.height};
}

Image SceneRenderer::Render(const FrameScene& frame) {
  Image image;
  RenderInto(frame, image);
  return image;
}

void SceneRenderer::RenderInto(const FrameScene& frame, Image& image) {
  Impl& m = *impl_;
  m.context.MakeCurrent();
  const int w = options_.width, h = options_.height;
  const Eigen::Matrix4f vp = ViewProjection(m.mode, m.camera, w, h, frame).cast<float>();

  // dynamic geometry: flat overlays first (ring, path, conflict points), then vehicles
  m.dynamic.clear();
  m.opaque.clear();
  m.fringes.clear();
  MeshBuilder overlay(&m.dynamic), solid(&m.opaque);
  overlay.SetFringe(m.fringe);
  solid.SetFringe(m.fringe, &m.fringes);
  for (const Vehicle& v : frame.vehicles) {
    if (v.role == VehicleRole::kCooperating) {
      overlay.RectRing(v.pose, 0.5 * v.length, 0.5 * v.width, 0.35, 0.45, kZOverlay,
                       palette_.highlight);
    }
  }
  if (frame.planned_path.size() >= 2) {
    overlay.Ribbon(frame.planned_path, frame.path_width, kZOverlay, palette_.path);
  }
  for (const ConflictPoint& c : frame.conflict_points) {
    overlay.Disc(c.position, c.radius, kZOverlay, c.color.value_or(palette_.conflict_point));
  }
  const bool wheels = m.mode == CameraMode::kChase;
  for (const Vehicle& v : frame.vehicles) BuildVehicle(v, palette_, wheels, solid);
  for (const SignalHead& head : frame.signal_heads) BuildSignalHead(head, palette_, solid);
  m.overlay_vertices = static_cast<int>(m.dynamic.size());
  m.opaque_vertices = static_cast<int>(m.opaque.size());
  m.fringe_vertices = static_cast<int>(m.fringes.size());
  m.dynamic.insert(m.dynamic.end(), m.opaque.begin(), m.opaque.end());
  m.dynamic.insert(m.dynamic.end(), m.fringes.begin(), m.fringes.end());
  gl::BindVertexArray(m.dynamic_vao);
  Stream(m.dynamic_vbo, m.dynamic.data(), m.dynamic.size() * sizeof(Vertex), m.dynamic_capacity);

  gl::BindFramebuffer(GL_FRAMEBUFFER, m.fbo);
  gl::Viewport(0, 0, w, h);
  const bool chase = m.mode == CameraMode::kChase;
  const Color clear = chase ? kSky : m.ground;
  gl::ClearColor(clear.r, clear.g, clear.b, 1.0f);
  gl::DepthMask(GL_TRUE);
  gl::Clear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  gl::UseProgram(m.world_program);
  gl::UniformMatrix4fv(m.world_view_proj, 1, GL_FALSE, vp.data());

  // ground layers in painter's order without depth: the camera is above the road, so the road
  // never hides a vehicle, and vehicles need only test against each other
  gl::Disable(GL_DEPTH_TEST);
  gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
  gl::Disable(GL_BLEND);
  gl::BindVertexArray(m.static_vao);
  const int skip = chase ? 0 : kGroundVertices;
  gl::DrawArrays(GL_TRIANGLES, skip, m.static_fringe_start - skip);
  gl::Enable(GL_BLEND);
  if (m.static_vertices > m.static_fringe_start) {
    gl::DrawArrays(GL_TRIANGLES, m.static_fringe_start, m.static_vertices - m.static_fringe_start);
  }
  gl::BindVertexArray(m.dynamic_vao);
  if (m.overlay_vertices > 0) gl::DrawArrays(GL_TRIANGLES, 0, m.overlay_vertices);
  gl::Disable(GL_BLEND);
  gl::Enable(GL_DEPTH_TEST);
  gl::DepthFunc(GL_LESS);
  if (m.opaque_vertices > 0) gl::DrawArrays(GL_TRIANGLES, m.overlay_vertices, m.opaque_vertices);
  if (m.fringe_vertices > 0) {  // vehicle outlines seen from above, blended over what is below
    gl::Enable(GL_BLEND);
    gl::DepthMask(GL_FALSE);
    gl::DepthFunc(GL_LEQUAL);
    gl::DrawArrays(GL_TRIANGLES, m.overlay_vertices + m.opaque_vertices, m.fringe_vertices);
    gl::DepthMask(GL_TRUE);
    gl::Disable(GL_BLEND);
  }
  gl::Disable(GL_DEPTH_TEST);

  // HUD: panel and text in pixel coordinates
  m.hud.clear();
  if (m.atlas) {
    const internal::GlyphAtlas& atlas = *m.atlas;
    const float su = atlas.solid_u(), sv = atlas.solid_v();
    const auto rect = [&](float x0, float y0, float x1, float y1, const Color& c) {
      const auto b = Bytes(c);
      for (auto [x, y] : {std::pair{x0, y0}, {x1, y0}, {x1, y1}, {x0, y0}, {x1, y1}, {x0, y1}}) {
        m.hud.push_back({x, y, su, sv, b[0], b[1], b[2], b[3]});
      }
    };
    const auto text = [&](const std::string& s, float x, float baseline, const Color& c) {
      m.quads.clear();
      atlas.Layout(s, x, baseline, &m.quads);
      const auto b = Bytes(c);
      for (const auto& q : m.quads) {
        const HudVertex v[4] = {{q.x0, q.y0, q.u0, q.v0, b[0], b[1], b[2], b[3]},
                                {q.x1, q.y0, q.u1, q.v0, b[0], b[1], b[2], b[3]},
                                {q.x1, q.y1, q.u1, q.v1, b[0], b[1], b[2], b[3]},
                                {q.x0, q.y1, q.u0, q.v1, b[0], b[1], b[2], b[3]}};
        for (int i : {0, 1, 2, 0, 2, 3}) m.hud.push_back(v[i]);
      }
    };
    const float lh = static_cast<float>(atlas.line_height());
    const float pad = std::round(0.45f * lh);
    // vehicle labels beside their roofs
    for (const Vehicle& v : frame.vehicles) {
      if (v.label.empty()) continue;
      const auto px = ProjectToPixel(frame, {v.pose.position.x, v.pose.position.y, v.height});
      if (!px) continue;
      const float x = std::round(static_cast<float>(px->x) + 0.6f * lh);
      const float y = std::round(static_cast<float>(px->y) - 0.6f * lh);
      const float tw = atlas.Measure(v.label);
      rect(x - 0.25f * pad, y - atlas.ascender() - 0.2f * pad, x + tw + 0.25f * pad, y + 0.35f * lh,
           palette_.hud_panel);
      text(v.label, x, y, palette_.hud_text);
    }
    const std::vector<std::string> lines = HudLines(frame.hud);
    if (!lines.empty()) {
      float tw = 0.0f;
      for (const std::string& l : lines) tw = std::max(tw, atlas.Measure(l));
      const float x0 = pad, y0 = pad;
      rect(x0, y0, x0 + tw + 2.0f * pad, y0 + lines.size() * lh + 1.2f * pad, palette_.hud_panel);
      for (std::size_t i = 0; i < lines.size(); ++i) {
        text(lines[i], x0 + pad, y0 + 0.6f * pad + atlas.ascender() + i * lh, palette_.hud_text);
      }
    }
  }
  if (!m.hud.empty()) {
    gl::UseProgram(m.hud_program);
    gl::Uniform2f(m.hud_viewport, static_cast<float>(w), static_cast<float>(h));
    gl::Uniform1i(m.hud_atlas, 0);
    gl::ActiveTexture(GL_TEXTURE0);
    gl::BindTexture(GL_TEXTURE_2D, m.atlas_texture);
    gl::BindVertexArray(m.hud_vao);
    Stream(m.hud_vbo, m.hud.data(), m.hud.size() * sizeof(HudVertex), m.hud_capacity);
    gl::Enable(GL_BLEND);
    gl::BlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
    gl::DrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(m.hud.size()));
    gl::Disable(GL_BLEND);
  }
  gl::BindVertexArray(0);

  // resolve the samples into the context's buffer and read it back (row 0 at the top)
  if (m.fbo != 0) {
    gl::BindFramebuffer(GL_READ_FRAMEBUFFER, m.fbo);
    gl::BindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
    gl::BlitFramebuffer(0, 0, w, h, 0, 0, w, h, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    gl::BindFramebuffer(GL_FRAMEBUFFER, 0);
  }
  m.context.Finish();
  image.width = w;
  image.height = h;
  image.rgba.resize(static_cast<std::size_t>(w) * h * 4);
  std::memcpy(image.rgba.data(), m.context.pixels(), image.rgba.size());
}

}  // namespace turnlab::render
