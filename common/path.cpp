#include "common/path.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "common/angles.h"

namespace turnlab {

Path::Path(std::vector<PathPoint> points) : points_(std::move(points)) {}

Path Path::FromPolyline(const std::vector<Vec2>& vertices) {
  if (vertices.size() < 2) throw std::invalid_argument("Path::FromPolyline: needs two points");
  std::vector<PathPoint> pts(vertices.size());
  double s = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (i > 0) s += Distance(vertices[i], vertices[i - 1]);
    pts[i].position = vertices[i];
    pts[i].s = s;
  }
  // heading: central chord inside, one-sided at the ends
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 == pts.size() ? i : i + 1;
    const Vec2 d = pts[b].position - pts[a].position;
    pts[i].heading = std::atan2(d.y, d.x);
  }
  // curvature: turning of the heading over the local arc length
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1;
    const std::size_t b = i + 1 == pts.size() ? i : i + 1;
    const double ds = pts[b].s - pts[a].s;
    pts[i].curvature = ds > 0.0 ? AngleDiff(pts[b].heading, pts[a].heading) / ds : 0.0;
  }
  return Path(std::move(pts));
}

Path Path::FromCurve(const std::function<Vec2(double)>& f, int samples,
                     const std::function<std::pair<Vec2, Vec2>(double)>& derivs) {
  if (samples < 1) throw std::invalid_argument("Path::FromCurve: needs at least one segment");
  std::vector<Vec2> vertices;
  vertices.reserve(samples + 1);
  for (int i = 0; i <= samples; ++i) vertices.push_back(f(static_cast<double>(i) / samples));
  if (!derivs) return FromPolyline(vertices);
  // stations as FromPolyline; heading and curvature from the exact derivatives, the chord
  // estimates of FromPolyline only where f' vanishes (so no atan2 is computed twice)
  const std::size_t n = vertices.size();
  std::vector<PathPoint> pts(n);
  double s = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > 0) s += Distance(vertices[i], vertices[i - 1]);
    pts[i].position = vertices[i];
    pts[i].s = s;
  }
  const auto chord_heading = [&](std::size_t i) {
    const Vec2 d = vertices[i + 1 == n ? i : i + 1] - vertices[i == 0 ? 0 : i - 1];
    return std::atan2(d.y, d.x);
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto [d1, d2] = derivs(static_cast<double>(i) / samples);
    const double norm = Norm(d1);
    if (!(norm <= 0.0)) {
      pts[i].heading = std::atan2(d1.y, d1.x);
      pts[i].curvature = Cross(d1, d2) / (norm * norm * norm);
    } else {
      const std::size_t a = i == 0 ? 0 : i - 1;
      const std::size_t b = i + 1 == n ? i : i + 1;
      const double ds = pts[b].s - pts[a].s;
      pts[i].heading = chord_heading(i);
      pts[i].curvature = ds > 0.0 ? AngleDiff(chord_heading(b), chord_heading(a)) / ds : 0.0;
    }
  }
  return Path(std::move(pts));
}

std::size_t Path::SegmentIndex(double s) const {
  assert(points_.size() >= 2);
  const auto it = std::upper_bound(points_.begin(), points_.end(), s,
                                   [](double v, const PathPoint& p) { return v < p.s; });
  const std::size_t idx = static_cast<std::size_t>(it - points_.begin());
  return std::clamp<std::size_t>(idx == 0 ? 0 : idx - 1, 0, points_.size() - 2);
}

PathPoint Path::At(double s) const {
  if (points_.empty()) return {};
  if (points_.size() == 1) return points_.front();
  const std::size_t i = SegmentIndex(s);
  const PathPoint& a = points_[i];
  const PathPoint& b = points_[i + 1];
  const double ds = b.s - a.s;
  const double u = ds > 0.0 ? std::clamp((s - a.s) / ds, 0.0, 1.0) : 0.0;
  PathPoint p;
  p.s = a.s + u * ds;
  p.position = a.position + (b.position - a.position) * u;
  p.heading = a.heading + AngleDiff(b.heading, a.heading) * u;
  p.curvature = a.curvature + (b.curvature - a.curvature) * u;
  return p;
}

Vec2 Path::PositionAt(double s) const { return At(s).position; }
double Path::HeadingAt(double s) const { return At(s).heading; }
double Path::CurvatureAt(double s) const { return At(s).curvature; }

PathProjection Path::Project(const Vec2& p, double s_min, double s_max) const {
  PathProjection best;
  double best_d2 = std::numeric_limits<double>::infinity();
  if (points_.size() < 2) return best;
  // only the segments overlapping [s_min, s_max]
  const std::size_t first = s_min <= points_.front().s ? 0 : SegmentIndex(s_min);
  for (std::size_t i = first; i + 1 < points_.size(); ++i) {
    const PathPoint& a = points_[i];
    const PathPoint& b = points_[i + 1];
    if (a.s > s_max) break;
    if (b.s < s_min) continue;
    const Vec2 ab = b.position - a.position;
    const double len2 = SquaredNorm(ab);
    const double u = len2 > 0.0 ? std::clamp(Dot(p - a.position, ab) / len2, 0.0, 1.0) : 0.0;
    const Vec2 foot = a.position + ab * u;
    const double d2 = SquaredNorm(p - foot);
    if (d2 < best_d2) {
      best_d2 = d2;
      best.s = a.s + u * (b.s - a.s);
      best.foot = foot;
      best.heading = a.heading + AngleDiff(b.heading, a.heading) * u;
      const Vec2 dir = len2 > 0.0 ? ab / std::sqrt(len2) : Heading(best.heading);
      best.lateral = Cross(dir, p - foot) >= 0.0 ? std::sqrt(d2) : -std::sqrt(d2);
    }
  }
  return best;
}

void Path::Append(const Path& other) {
  if (other.points_.empty()) return;
  if (points_.empty()) {
    points_ = other.points_;
    return;
  }
  const double s0 = points_.back().s;
  const double other_s0 = other.points_.front().s;
  std::size_t first = 0;
  if (Distance(other.points_.front().position, points_.back().position) < 1e-9) first = 1;
  for (std::size_t i = first; i < other.points_.size(); ++i) {
    PathPoint q = other.points_[i];
    q.s = s0 + (q.s - other_s0) +
          (first == 0 ? Distance(other.points_.front().position, points_.back().position) : 0.0);
    points_.push_back(q);
  }
}

double Path::MaxAbsCurvature() const {
  double k = 0.0;
  for (const auto& p : points_) k = std::max(k, std::abs(p.curvature));
  return k;
}

double FirstCrossing(const Path& path, const Vec2& point, const Vec2& normal) {
  const auto& pts = path.points();
  if (pts.size() < 2) return -1.0;
  double prev = Dot(pts[0].position - point, normal);
  if (prev == 0.0) return pts[0].s;
  for (std::size_t i = 1; i < pts.size(); ++i) {
    const double cur = Dot(pts[i].position - point, normal);
    if ((prev < 0.0) != (cur < 0.0) || cur == 0.0) {
      const double u = prev / (prev - cur);
      return pts[i - 1].s + u * (pts[i].s - pts[i - 1].s);
    }
    prev = cur;
  }
  return -1.0;
}

}  // namespace turnlab
