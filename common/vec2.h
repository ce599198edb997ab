// Planar vectors in the world frame: x east, y north [m]. Yaw is counter-clockwise from +x.
#pragma once

#include <cmath>

namespace turnlab {

struct Vec2 {
  double x = 0.0;
  double y = 0.0;

  constexpr Vec2 operator+(const Vec2& o) const { return {x + o.x, y + o.y}; }
  constexpr Vec2 operator-(const Vec2& o) const { return {x - o.x, y - o.y}; }
  constexpr Vec2 operator-() const { return {-x, -y}; }
  constexpr Vec2 operator*(double k) const { return {x * k, y * k}; }
  constexpr Vec2 operator/(double k) const { return {x / k, y / k}; }
  constexpr Vec2& operator+=(const Vec2& o) {
    x += o.x;
    y += o.y;
    return *this;
  }
  constexpr Vec2& operator-=(const Vec2& o) {
    x -= o.x;
    y -= o.y;
    return *this;
  }
  constexpr bool operator==(const Vec2&) const = default;
};

constexpr Vec2 operator*(double k, const Vec2& v) { return v * k; }
constexpr double Dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }
/// z component of the 3-D cross product: positive when b is counter-clockwise of a.
constexpr double Cross(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }
inline double Norm(const Vec2& v) { return std::hypot(v.x, v.y); }
constexpr double SquaredNorm(const Vec2& v) { return v.x * v.x + v.y * v.y; }
inline double Distance(const Vec2& a, const Vec2& b) { return Norm(a - b); }
/// Unit vector of heading `yaw` [rad].
inline Vec2 Heading(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }
/// The vector turned +90 degrees (to its left).
constexpr Vec2 Perp(const Vec2& v) { return {-v.y, v.x}; }
/// v / |v|; the zero vector stays zero.
inline Vec2 Normalized(const Vec2& v) {
  const double n = Norm(v);
  return n > 0.0 ? v / n : Vec2{};
}
/// v rotated counter-clockwise by `angle` [rad].
inline Vec2 Rotate(const Vec2& v, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  return {c * v.x - s * v.y, s * v.x + c * v.y};
}
inline bool IsFinite(const Vec2& v) { return std::isfinite(v.x) && std::isfinite(v.y); }

}  // namespace turnlab
