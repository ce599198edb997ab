#include "render/internal/mesh_builder.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace turnlab::render::internal {

namespace {

// the sun: shade = ambient + (1 - ambient) * max(0, n . kSun) with kSun.z = 1, so faces that
// point up get exactly 1
constexpr double kSunX = 0.35, kSunY = 0.55, kSunZ = 1.0;
constexpr double kAmbient = 0.42;

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 CrossV(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
double DotV(const Vec3& a, const Vec3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
Vec3 Scale(const Vec3& a, double k) { return {a.x * k, a.y * k, a.z * k}; }
Vec3 Add(const Vec3& a, const Vec3& b) { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
Vec3 Unit(const Vec3& a) {
  const double n = std::sqrt(DotV(a, a));
  return n > 0.0 ? Scale(a, 1.0 / n) : Vec3{0.0, 0.0, 1.0};
}

std::uint8_t ToByte(double c) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(c, 0.0, 1.0) * 255.0));
}
std::array<std::uint8_t, 4> Bake(const Color& c, double shade) {
  return {ToByte(c.r * shade), ToByte(c.g * shade), ToByte(c.b * shade), ToByte(c.a)};
}

Vec3 At(const Pose2& pose, double x, double y, double z) {
  const Vec2 w = pose.ToWorld({x, y});
  return {w.x, w.y, z};
}

// a quad whose shade follows the normal that points away from `inside`
void OutwardQuad(MeshBuilder& mb, const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                 const Vec3& inside, const Color& color) {
  const Vec3 n = CrossV(Sub(b, a), Sub(c, a));
  if (DotV(n, Sub(a, inside)) < 0.0) {
    mb.Quad(d, c, b, a, color);
  } else {
    mb.Quad(a, b, c, d, color);
  }
}

std::vector<Vec2> WithoutDuplicates(const std::vector<Vec2>& points) {
  std::vector<Vec2> out;
  out.reserve(points.size());
  for (const Vec2& p : points) {
    if (out.empty() || SquaredNorm(p - out.back()) > 1e-12) out.push_back(p);
  }
  return out;
}

}  // namespace

float Shade(double nx, double ny, double nz) {
  const double d = std::max(0.0, nx * kSunX + ny * kSunY + nz * kSunZ);
  return static_cast<float>(kAmbient + (1.0 - kAmbient) * d);
}

std::vector<std::array<int, 3>> TriangulatePolygon(const std::vector<Vec2>& outline) {
  const int n = static_cast<int>(outline.size());
  if (n < 3) {
    throw std::invalid_argument("polygon needs at least 3 points, got " + std::to_string(n));
  }
  double area2 = 0.0;
  for (int i = 0; i < n; ++i) area2 += Cross(outline[i], outline[(i + 1) % n]);
  if (std::abs(area2) < 1e-9) throw std::invalid_argument("polygon has zero area");
  std::vector<int> ring(n);
  for (int i = 0; i < n; ++i) ring[i] = area2 > 0.0 ? i : n - 1 - i;  // counter-clockwise

  std::vector<std::array<int, 3>> tris;
  tris.reserve(n - 2);
  while (ring.size() > 3) {
    const int m = static_cast<int>(ring.size());
    bool clipped = false;
    for (int k = 0; k < m && !clipped; ++k) {
      const int ia = ring[(k + m - 1) % m], ib = ring[k], ic = ring[(k + 1) % m];
      const Vec2 a = outline[ia], b = outline[ib], c = outline[ic];
      const double turn = Cross(b - a, c - b);
      if (turn < 0.0) continue;  // reflex vertex
      if (turn == 0.0) {         // collinear: drop the middle vertex
        ring.erase(ring.begin() + k);
        clipped = true;
        break;
      }
      bool empty = true;
      for (int j = 0; j < m && empty; ++j) {
        const int ip = ring[j];
        if (ip == ia || ip == ib || ip == ic) continue;
        const Vec2 p = outline[ip];
        if (Cross(b - a, p - a) >= 0.0 && Cross(c - b, p - b) >= 0.0 &&
            Cross(a - c, p - c) >= 0.0) {
          empty = false;
        }
      }
      if (!empty) continue;
      tris.push_back({ia, ib, ic});
      ring.erase(ring.begin() + k);
      clipped = true;
    }
    if (!clipped) {
      throw std::invalid_argument("polygon outline intersects itself (no ear left to clip)");
    }
  }
  tris.push_back({ring[0], ring[1], ring[2]});
  return tris;
}

void MeshBuilder::Emit(const Vec3& p, const std::array<std::uint8_t, 4>& c) {
  out_->push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z), c[0],
                   c[1], c[2], c[3]});
}

void MeshBuilder::FringeLoop(const std::vector<Vec3>& loop, const std::array<std::uint8_t, 4>& c) {
  const std::size_t n = loop.size();
  if (fringe_ <= 0.0 || n < 3) return;
  std::vector<Vertex>& out = fringe_out_ != nullptr ? *fringe_out_ : *out_;
  // outward offsets at the vertices: mitred right-hand normals of the edges
  std::vector<Vec2> outer(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3& p = loop[(i + n - 1) % n];
    const Vec3& q = loop[i];
    const Vec3& r = loop[(i + 1) % n];
    const Vec2 n0 = -Perp(Normalized(Vec2{q.x - p.x, q.y - p.y}));
    const Vec2 n1 = -Perp(Normalized(Vec2{r.x - q.x, r.y - q.y}));
    const Vec2 miter = Normalized(n0 + n1);
    const double cos_half = std::max(Dot(miter, n1), 0.5);  // mitre limit 2
    outer[i] = Vec2{q.x, q.y} + miter * (fringe_ / cos_half);
  }
  const std::array<std::uint8_t, 4> clear = {c[0], c[1], c[2], 0};
  const auto emit = [&](const Vec3& p, const std::array<std::uint8_t, 4>& col) {
    out.push_back({static_cast<float>(p.x), static_cast<float>(p.y), static_cast<float>(p.z),
                   col[0], col[1], col[2], col[3]});
  };
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    // edges along the x or y axis do not alias in a north-up view from above: no fringe
    const double dx = std::abs(loop[j].x - loop[i].x), dy = std::abs(loop[j].y - loop[i].y);
    if (dx <= 1e-4 * dy || dy <= 1e-4 * dx) continue;
    const Vec3 oi{outer[i].x, outer[i].y, loop[i].z}, oj{outer[j].x, outer[j].y, loop[j].z};
    emit(loop[i], c);
    emit(loop[j], c);
    emit(oj, clear);
    emit(loop[i], c);
    emit(oj, clear);
    emit(oi, clear);
  }
}

void MeshBuilder::Triangle(const Vec3& a, const Vec3& b, const Vec3& c, const Color& color) {
  const Vec3 n = Unit(CrossV(Sub(b, a), Sub(c, a)));
  const auto baked = Bake(color, Shade(n.x, n.y, n.z));
  Emit(a, baked);
  Emit(b, baked);
  Emit(c, baked);
}

void MeshBuilder::Quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d,
                       const Color& color) {
  const Vec3 n = Unit(CrossV(Sub(b, a), Sub(c, a)));
  const auto baked = Bake(color, Shade(n.x, n.y, n.z));
  Emit(a, baked);
  Emit(b, baked);
  Emit(c, baked);
  Emit(a, baked);
  Emit(c, baked);
  Emit(d, baked);
}

void MeshBuilder::FlatPolygon(const std::vector<Vec2>& outline, double z, const Color& color) {
  const auto baked = Bake(color, 1.0);
  for (const auto& t : TriangulatePolygon(outline)) {
    for (int i : t) Emit({outline[i].x, outline[i].y, z}, baked);
  }
  if (fringe_ > 0.0) {
    double area2 = 0.0;
    for (std::size_t i = 0; i < outline.size(); ++i) {
      area2 += Cross(outline[i], outline[(i + 1) % outline.size()]);
    }
    std::vector<Vec3> loop;
    for (const Vec2& q : outline) loop.push_back({q.x, q.y, z});
    if (area2 < 0.0) std::reverse(loop.begin(), loop.end());
    FringeLoop(loop, baked);
  }
}

void MeshBuilder::Ribbon(const std::vector<Vec2>& raw, double width, double z, const Color& color) {
  const std::vector<Vec2> p = WithoutDuplicates(raw);
  if (p.size() < 2) return;
  const auto baked = Bake(color, 1.0);
  const double h = 0.5 * width;
  std::vector<Vec2> left(p.size()), right(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2 n_prev = i > 0 ? Perp(Normalized(p[i] - p[i - 1])) : Vec2{};
    const Vec2 n_next = i + 1 < p.size() ? Perp(Normalized(p[i + 1] - p[i])) : Vec2{};
    Vec2 offset;
    if (i == 0) {
      offset = n_next * h;
    } else if (i + 1 == p.size()) {
      offset = n_prev * h;
    } else {
      const Vec2 miter = Normalized(n_prev + n_next);
      const double cos_half = std::max(Dot(miter, n_prev), 1.0 / 3.0);  // mitre limit 3
      offset = miter * (h / cos_half);
    }
    left[i] = p[i] + offset;
    right[i] = p[i] - offset;
  }
  for (std::size_t i = 0; i + 1 < p.size(); ++i) {
    Emit({right[i].x, right[i].y, z}, baked);
    Emit({right[i + 1].x, right[i + 1].y, z}, baked);
    Emit({left[i + 1].x, left[i + 1].y, z}, baked);
    Emit({right[i].x, right[i].y, z}, baked);
    Emit({left[i + 1].x, left[i + 1].y, z}, baked);
    Emit({left[i].x, left[i].y, z}, baked);
  }
  if (fringe_ > 0.0) {  // the outline: forward along the right edge, back along the left
    std::vector<Vec3> loop;
    for (const Vec2& q : right) loop.push_back({q.x, q.y, z});
    for (auto it = left.rbegin(); it != left.rend(); ++it) loop.push_back({it->x, it->y, z});
    FringeLoop(loop, baked);
  }
}

void MeshBuilder::DashedRibbon(const std::vector<Vec2>& raw, double width, double dash, double gap,
                               double z, const Color& color) {
  const std::vector<Vec2> p = WithoutDuplicates(raw);
  if (p.size() < 2 || dash <= 0.0) return;
  std::vector<double> s(p.size(), 0.0);
  for (std::size_t i = 1; i < p.size(); ++i) s[i] = s[i - 1] + Distance(p[i - 1], p[i]);
  const auto point_at = [&](double t) {
    const auto it = std::upper_bound(s.begin(), s.end(), t);
    const std::size_t j = std::clamp<std::size_t>(it - s.begin(), 1, p.size() - 1);
    const double seg = s[j] - s[j - 1];
    const double u = seg > 0.0 ? (t - s[j - 1]) / seg : 0.0;
    return p[j - 1] + (p[j] - p[j - 1]) * u;
  };
  const double period = dash + std::max(gap, 0.0);
  std::vector<Vec2> piece;
  for (double s0 = 0.0; s0 < s.back(); s0 += period) {
    const double s1 = std::min(s0 + dash, s.back());
    piece.clear();
    piece.push_back(point_at(s0));
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (s[i] > s0 && s[i] < s1) piece.push_back(p[i]);
    }
    piece.push_back(point_at(s1));
    Ribbon(piece, width, z, color);
  }
}

void MeshBuilder::Disc(const Vec2& center, double radius, double z, const Color& color,
                       int segments) {
  const auto baked = Bake(color, 1.0);
  for (int k = 0; k < segments; ++k) {
    const double a0 = 2.0 * std::numbers::pi * k / segments;
    const double a1 = 2.0 * std::numbers::pi * (k + 1) / segments;
    Emit({center.x, center.y, z}, baked);
    Emit({center.x + radius * std::cos(a0), center.y + radius * std::sin(a0), z}, baked);
    Emit({center.x + radius * std::cos(a1), center.y + radius * std::sin(a1), z}, baked);
  }
  if (fringe_ > 0.0) {
    std::vector<Vec3> loop;
    for (int k = 0; k < segments; ++k) {
      const double a = 2.0 * std::numbers::pi * k / segments;
      loop.push_back({center.x + radius * std::cos(a), center.y + radius * std::sin(a), z});
    }
    FringeLoop(loop, baked);
  }
}

void MeshBuilder::RectRing(const Pose2& pose, double hx, double hy, double margin, double band,
                           double z, const Color& color) {
  const double ix = hx + margin, iy = hy + margin, ox = ix + band, oy = iy + band;
  const Vec3 in[4] = {At(pose, ix, iy, z), At(pose, -ix, iy, z), At(pose, -ix, -iy, z),
                      At(pose, ix, -iy, z)};
  const Vec3 out[4] = {At(pose, ox, oy, z), At(pose, -ox, oy, z), At(pose, -ox, -oy, z),
                       At(pose, ox, -oy, z)};
  const auto baked = Bake(color, 1.0);
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) % 4;
    for (const Vec3& v : {out[k], out[n], in[n], out[k], in[n], in[k]}) Emit(v, baked);
  }
  // pose-frame order +x+y, -x+y, -x-y, +x-y is counter-clockwise; the inner edge reversed
  FringeLoop({out[0], out[1], out[2], out[3]}, baked);
  FringeLoop({in[3], in[2], in[1], in[0]}, baked);
}

void MeshBuilder::Box(const Pose2& pose, double cx, double cy, double hx, double hy, double z0,
                      double z1, const Color& color) {
  const Vec3 c = At(pose, cx, cy, 0.5 * (z0 + z1));
  Vec3 b[4], t[4];
  const double xs[4] = {hx, -hx, -hx, hx}, ys[4] = {hy, hy, -hy, -hy};
  for (int k = 0; k < 4; ++k) {
    b[k] = At(pose, cx + xs[k], cy + ys[k], z0);
    t[k] = At(pose, cx + xs[k], cy + ys[k], z1);
  }
  OutwardQuad(*this, t[0], t[1], t[2], t[3], c, color);
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) % 4;
    OutwardQuad(*this, b[k], b[n], t[n], t[k], c, color);
  }
  FringeLoop({t[0], t[1], t[2], t[3]}, Bake(color, 1.0));  // the top face's outline
}

void MeshBuilder::Cabin(const Pose2& pose, double bcx, double bx, double by, double rcx, double rx,
                        double ry, double z0, double z1, const Color& glass, const Color& roof) {
  const Vec3 c = At(pose, 0.5 * (bcx + rcx), 0.0, 0.5 * (z0 + z1));
  Vec3 b[4], t[4];
  const double sx[4] = {1, -1, -1, 1}, sy[4] = {1, 1, -1, -1};
  for (int k = 0; k < 4; ++k) {
    b[k] = At(pose, bcx + sx[k] * bx, sy[k] * by, z0);
    t[k] = At(pose, rcx + sx[k] * rx, sy[k] * ry, z1);
  }
  OutwardQuad(*this, t[0], t[1], t[2], t[3], c, roof);
  for (int k = 0; k < 4; ++k) {
    const int n = (k + 1) % 4;
    OutwardQuad(*this, b[k], b[n], t[n], t[k], c, glass);
  }
  FringeLoop({t[0], t[1], t[2], t[3]}, Bake(roof, 1.0));  // the roof's outline
}

void MeshBuilder::Wheel(const Vec3& center, const Vec3& axle, const Vec3& up, double radius,
                        double width, const Color& color, int sides) {
  const Vec3 side = CrossV(up, axle);
  const Vec3 half = Scale(axle, 0.5 * width);
  std::vector<Vec3> rim(sides);
  for (int k = 0; k < sides; ++k) {
    const double a = 2.0 * std::numbers::pi * (k + 0.5) / sides;
    rim[k] = Add(center, Add(Scale(up, radius * std::cos(a)), Scale(side, radius * std::sin(a))));
  }
  for (int k = 0; k < sides; ++k) {
    const int n = (k + 1) % sides;
    OutwardQuad(*this, Add(rim[k], half), Add(rim[n], half), Sub(rim[n], half), Sub(rim[k], half),
                center, color);
  }
  for (int k = 1; k + 1 < sides; ++k) {
    // caps as fans from rim vertex 0, facing out along +axle and -axle
    const Vec3 a0 = Add(rim[0], half), a1 = Add(rim[k], half), a2 = Add(rim[k + 1], half);
    const Vec3 na = CrossV(Sub(a1, a0), Sub(a2, a0));
    if (DotV(na, axle) >= 0.0)
      Triangle(a0, a1, a2, color);
    else
      Triangle(a0, a2, a1, color);
    const Vec3 b0 = Sub(rim[0], half), b1 = Sub(rim[k], half), b2 = Sub(rim[k + 1], half);
    const Vec3 nb = CrossV(Sub(b1, b0), Sub(b2, b0));
    if (DotV(nb, axle) <= 0.0)
      Triangle(b0, b1, b2, color);
    else
      Triangle(b0, b2, b1, color);
  }
}

}  // namespace turnlab::render::internal
