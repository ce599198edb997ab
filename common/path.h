// A planar path as a densely sampled polyline with arc length (station) s [m], heading [rad]
// and signed curvature [1/m] (positive turning left) at every sample. Queries between samples
// interpolate linearly; queries outside [0, length] clamp to the ends.
#pragma once

#include <functional>
#include <vector>

#include "common/vec2.h"

namespace turnlab {

struct PathPoint {
  Vec2 position;           // [m]
  double s = 0.0;          // [m] arc length from the first point
  double heading = 0.0;    // [rad]
  double curvature = 0.0;  // [1/m], positive to the left
};

/// Where a point projects onto a path.
struct PathProjection {
  double s = 0.0;        // [m] station of the foot point
  double lateral = 0.0;  // [m] signed offset, positive to the left of the path
  Vec2 foot;             // [m] foot point on the path
  double heading = 0.0;  // [rad] path heading at the foot point
};

class Path {
 public:
  Path() = default;
  /// Builds a path from points with stations, headings and curvatures already filled in.
  explicit Path(std::vector<PathPoint> points);

  /// Builds a path through `vertices` (at least two, consecutive ones distinct), estimating
  /// heading from the chords and curvature from the turning of the heading per unit length.
  static Path FromPolyline(const std::vector<Vec2>& vertices);
  /// Samples a parametric curve f(u), u in [0, 1], at `samples` + 1 points. `derivs`, when
  /// given, returns (f', f'') at u for exact heading and curvature.
  static Path FromCurve(const std::function<Vec2(double)>& f, int samples,
                        const std::function<std::pair<Vec2, Vec2>(double)>& derivs = nullptr);

  bool empty() const { return points_.size() < 2; }
  double length() const { return points_.empty() ? 0.0 : points_.back().s; }
  const std::vector<PathPoint>& points() const { return points_; }

  Vec2 PositionAt(double s) const;
  double HeadingAt(double s) const;
  double CurvatureAt(double s) const;
  PathPoint At(double s) const;

  /// Projects `p` onto the path, searching samples whose station lies in [s_min, s_max].
  PathProjection Project(const Vec2& p, double s_min = -1e300, double s_max = 1e300) const;

  /// Appends `other`, shifting its stations so it continues this path. The first point of
  /// `other` is dropped when it coincides with this path's last point.
  void Append(const Path& other);

  /// Largest |curvature| over all samples [1/m].
  double MaxAbsCurvature() const;

 private:
  std::size_t SegmentIndex(double s) const;  // i such that s lies in [s_i, s_{i+1}]
  std::vector<PathPoint> points_;
};

/// First station s of `path` at which the signed distance to the line through `point` with
/// normal `normal` changes sign, i.e. the path crosses that line; -1 when it never does.
double FirstCrossing(const Path& path, const Vec2& point, const Vec2& normal);

}  // namespace turnlab
