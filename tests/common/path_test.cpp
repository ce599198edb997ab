#include "common/path.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "common/angles.h"
#include "common/trajectory.h"

namespace turnlab {
namespace {

Path Circle(double r, int n) {
  return Path::FromCurve(
      [r](double u) {
        return Vec2{r * std::cos(u * kPi), r * std::sin(u * kPi)};
      },
      n,
      [r](double u) {
        const double a = u * kPi;
        return std::pair<Vec2, Vec2>{{-r * kPi * std::sin(a), r * kPi * std::cos(a)},
                                     {-r * kPi * kPi * std::cos(a), -r * kPi * kPi * std::sin(a)}};
      });
}

TEST(Path, StationsAreArcLength) {
  const Path p = Path::FromPolyline({{0, 0}, {3, 4}, {3, 10}});
  EXPECT_DOUBLE_EQ(p.length(), 11.0);
  EXPECT_EQ(p.PositionAt(5.0), (Vec2{3, 4}));
  EXPECT_NEAR(p.PositionAt(8.0).y, 7.0, 1e-12);
  // clamped outside [0, length]
  EXPECT_EQ(p.PositionAt(-1.0), (Vec2{0, 0}));
  EXPECT_EQ(p.PositionAt(20.0), (Vec2{3, 10}));
}

TEST(Path, CircleHasCurvatureOneOverRadius) {
  const Path p = Circle(20.0, 400);
  EXPECT_NEAR(p.length(), kPi * 20.0, 1e-3);
  for (double s = 1.0; s < p.length() - 1.0; s += 5.0) EXPECT_NEAR(p.CurvatureAt(s), 0.05, 1e-9);
  const Path poly = Path::FromPolyline([&] {
    std::vector<Vec2> v;
    for (const auto& q : p.points()) v.push_back(q.position);
    return v;
  }());
  EXPECT_NEAR(poly.CurvatureAt(30.0), 0.05, 1e-4);  // estimated from chords
}

TEST(Path, ProjectionGivesStationAndSignedOffset) {
  const Path p = Path::FromPolyline({{0, 0}, {10, 0}, {20, 0}});
  const PathProjection left = p.Project({12.5, 2.0});
  EXPECT_NEAR(left.s, 12.5, 1e-12);
  EXPECT_NEAR(left.lateral, 2.0, 1e-12);
  const PathProjection right = p.Project({3.0, -1.5});
  EXPECT_NEAR(right.lateral, -1.5, 1e-12);
  // a window restricts the search to stations in it
  EXPECT_NEAR(p.Project({3.0, -1.5}, 10.0, 20.0).s, 10.0, 1e-12);
}

TEST(Path, AppendContinuesStations) {
  Path a = Path::FromPolyline({{0, 0}, {5, 0}});
  a.Append(Path::FromPolyline({{5, 0}, {5, 5}}));
  EXPECT_DOUBLE_EQ(a.length(), 10.0);
  EXPECT_EQ(a.PositionAt(7.5), (Vec2{5, 2.5}));
}

TEST(Path, FirstCrossingOfALine) {
  const Path p = Path::FromPolyline({{0, 0}, {10, 10}});
  EXPECT_NEAR(FirstCrossing(p, {4, 0}, {1, 0}), 4.0 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(FirstCrossing(p, {40, 0}, {1, 0}), -1.0);
}

TEST(Trajectory, InterpolatesAndHoldsTheEnds) {
  Trajectory t;
  t.points = {{0.0, 0.0, {0, 0}, 0, 0, 2.0, 1.0, 0}, {1.0, 2.5, {2.5, 0}, 0, 0, 3.0, 1.0, 0}};
  EXPECT_NEAR(t.At(0.5).s, 1.25, 1e-12);
  EXPECT_NEAR(t.At(0.5).speed, 2.5, 1e-12);
  EXPECT_NEAR(t.At(-1.0).s, 0.0, 1e-12);
  EXPECT_NEAR(t.At(5.0).s, 2.5, 1e-12);
  EXPECT_NEAR(t.At(5.0).t, 5.0, 1e-12);
}

TEST(Angles, WrapAngleIsInHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_NEAR(WrapAngle(3 * kPi + 0.1), -kPi + 0.1, 1e-12);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2 * kPi, 1e-12);
  EXPECT_NEAR(AngleDiff(0.1, 2 * kPi - 0.1), 0.2, 1e-12);
}

TEST(Path, FromCurveTakesChordStationsAndDerivativeHeadings) {
  // stations are those of the polyline through the samples; heading and curvature are the exact
  // atan2(f') and Cross(f', f'') / |f'|^3 at every sample (bit for bit)
  const auto f = [](double u) { return Vec2{10.0 * u, 4.0 * u * u - 3.0 * u * u * u}; };
  const auto d = [](double u) {
    return std::pair<Vec2, Vec2>{{10.0, 8.0 * u - 9.0 * u * u}, {0.0, 8.0 - 18.0 * u}};
  };
  const int n = 17;
  const Path path = Path::FromCurve(f, n, d);
  std::vector<Vec2> vertices;
  for (int i = 0; i <= n; ++i) vertices.push_back(f(static_cast<double>(i) / n));
  const Path poly = Path::FromPolyline(vertices);
  ASSERT_EQ(path.points().size(), poly.points().size());
  for (int i = 0; i <= n; ++i) {
    const PathPoint& p = path.points()[i];
    EXPECT_EQ(p.position, poly.points()[i].position);
    EXPECT_EQ(p.s, poly.points()[i].s);
    const auto [d1, d2] = d(static_cast<double>(i) / n);
    const double norm = Norm(d1);
    EXPECT_EQ(p.heading, std::atan2(d1.y, d1.x));
    EXPECT_EQ(p.curvature, Cross(d1, d2) / (norm * norm * norm));
  }
}

TEST(Path, FromCurveUsesChordsWhereTheDerivativeVanishes) {
  // f(u) = (u^2, 0): f'(0) = 0, so the first sample takes the polyline's heading and curvature
  const auto f = [](double u) { return Vec2{u * u, 0.0}; };
  const auto d = [](double u) { return std::pair<Vec2, Vec2>{{2.0 * u, 0.0}, {2.0, 0.0}}; };
  const Path path = Path::FromCurve(f, 4, d);
  const Path poly = Path::FromPolyline({f(0.0), f(0.25), f(0.5), f(0.75), f(1.0)});
  EXPECT_EQ(path.points()[0].heading, poly.points()[0].heading);
  EXPECT_EQ(path.points()[0].curvature, poly.points()[0].curvature);
  EXPECT_EQ(path.points()[0].heading, 0.0);
  EXPECT_EQ(path.points()[2].curvature, 0.0);
}

}  // namespace
}  // namespace turnlab
