// Internal to render/: CPU-side triangle meshes. Lighting is a fixed sun, so each face's shade is
// computed here and baked into its vertex colour; the shader only transforms and blends.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "common/vec2.h"
#include "render/scene.h"

namespace turnlab::render::internal {

/// One vertex: world position [m] and a shaded RGBA8 colour (16 bytes).
struct Vertex {
  float x, y, z;
  std::uint8_t r, g, b, a;
};
static_assert(sizeof(Vertex) == 16);

/// Triangles (index triples into `outline`, counter-clockwise) covering a simple polygon of
/// either winding, by ear clipping. Throws std::invalid_argument for fewer than 3 points, zero
/// area, or a self-intersecting outline where no ear can be found.
std::vector<std::array<int, 3>> TriangulatePolygon(const std::vector<Vec2>& outline);

/// The brightness factor of a face with outward normal n under the renderer's sun:
/// 1 for faces pointing straight up (so the road shows its palette colours exactly), darker
/// for faces turned away; a face toward the sun may exceed 1 (clamped when baked).
float Shade(double nx, double ny, double nz);

/// Appends triangles to a vertex list (three vertices per triangle, no index buffer).
class MeshBuilder {
 public:
  explicit MeshBuilder(std::vector<Vertex>* out) : out_(out) {}

  /// Edge anti-aliasing for views from straight above: every flat outline then gets a fringe
  /// `width` [m] wide (one pixel) outside it whose alpha falls from the colour's to 0. Fringes
  /// go to `fringe_out`, or right after their shape (painter's order) when it is null.
  /// Width 0 turns fringes off.
  void SetFringe(double width, std::vector<Vertex>* fringe_out = nullptr) {
    fringe_ = width;
    fringe_out_ = fringe_out;
  }

  void Triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Color& color);
  /// A quad a-b-c-d (in order around its edge), shaded by its normal (from a, b, c).
  void Quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d, const Color& color);
  /// A flat polygon at height z (unlit: its normal is up).
  void FlatPolygon(const std::vector<Vec2>& outline, double z, const Color& color);
  /// A flat band of `width` along a polyline at height z, with mitred joints.
  void Ribbon(const std::vector<Vec2>& points, double width, double z, const Color& color);
  /// Dashes of a polyline: painted [k (dash + gap), k (dash + gap) + dash] along its length.
  void DashedRibbon(const std::vector<Vec2>& points, double width, double dash, double gap,
                    double z, const Color& color);
  /// A flat disc of `segments` sides at height z.
  void Disc(const Vec2& center, double radius, double z, const Color& color, int segments = 16);
  /// A flat rectangular ring around a footprint: the outline of pose's box (half sizes hx, hy)
  /// grown by `margin`, of band width `band`.
  void RectRing(const Pose2& pose, double hx, double hy, double margin, double band, double z,
                const Color& color);

  /// A box in the body frame of `pose` (x forward, y left, z up): centred at (cx, cy),
  /// half sizes hx, hy, from z0 to z1; the bottom face is left out.
  void Box(const Pose2& pose, double cx, double cy, double hx, double hy, double z0, double z1,
           const Color& color);
  /// A car cabin in the body frame of `pose`: a frustum whose base (half sizes bx, by, centred
  /// at x = bcx) sits at z0 and whose roof (rx, ry, at x = rcx) at z1. Sides in `glass`, roof in
  /// `roof`.
  void Cabin(const Pose2& pose, double bcx, double bx, double by, double rcx, double rx, double ry,
             double z0, double z1, const Color& glass, const Color& roof);
  /// A wheel: an n-sided prism of `radius` and `width` centred at `center`, its axis along
  /// `axle` (unit), its "up" spoke along `up` (unit, perpendicular to axle).
  void Wheel(const Vec3& center, const Vec3& axle, const Vec3& up, double radius, double width,
             const Color& color, int sides = 6);

 private:
  void Emit(const Vec3& p, const std::array<std::uint8_t, 4>& c);
  // the fringe of a closed counter-clockwise outline (in x-y) at its vertices' heights
  void FringeLoop(const std::vector<Vec3>& loop, const std::array<std::uint8_t, 4>& c);
  std::vector<Vertex>* out_;
  std::vector<Vertex>* fringe_out_ = nullptr;
  double fringe_ = 0.0;
};

}  // namespace turnlab::render::internal
