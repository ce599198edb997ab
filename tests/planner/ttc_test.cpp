#include "planner/ttc.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "common/angles.h"
#include "common/random.h"

#include "tests/malloc_counter.h"

using turnlab::testing::g_count_mallocs;
using turnlab::testing::g_mallocs;
using turnlab::testing::kCountsMallocs;

namespace turnlab::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const double kSqrt2 = std::sqrt(2.0);

OrientedBox Box(double x, double y, double yaw, double length, double width) {
  return {{x, y}, yaw, length, width};
}

// An overlap test independent of the separating-axis code: two convex quadrilaterals overlap
// when an edge of one crosses an edge of the other or a corner of one lies inside the other.
bool InsideConvex(const std::array<Vec2, 4>& poly, const Vec2& p) {
  for (int i = 0; i < 4; ++i) {
    if (Cross(poly[(i + 1) % 4] - poly[i], p - poly[i]) < 0.0) return false;  // ccw corners
  }
  return true;
}
bool SegmentsCross(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = Cross(b - a, c - a), d2 = Cross(b - a, d - a);
  const double d3 = Cross(d - c, a - c), d4 = Cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}
bool PolygonsOverlap(const OrientedBox& a, const OrientedBox& b) {
  const auto pa = a.Corners(), pb = b.Corners();
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      if (SegmentsCross(pa[i], pa[(i + 1) % 4], pb[j], pb[(j + 1) % 4])) return true;
    }
  }
  return InsideConvex(pa, pb[0]) || InsideConvex(pb, pa[0]);
}
// Box `b` moved for tau seconds at velocity v and grown by `inflate` on every side.
OrientedBox MovedInflated(const OrientedBox& b, const Vec2& v, double tau, double inflate) {
  return {b.center + v * tau, b.yaw, b.length + 2 * inflate, b.width + 2 * inflate};
}

TEST(Ttc, CrossingCoursesMatchHandComputation) {
  // A: 4 x 2 m at (-20, 0) heading east at 10 m/s; B: 4 x 2 m at (0, -15) heading north at 5 m/s.
  // Inflated by 0.2 m: A's half-extents (2.2 along x, 1.2 along y), B's (1.2 along x, 2.2 along
  // y). Relative position of B from A: (20, -15) + (-10, 5) tau.
  //   x axis: |20 - 10 tau| <= 2.2 + 1.2 = 3.4  =>  tau in [1.66, 2.34]
  //   y axis: |-15 + 5 tau| <= 1.2 + 2.2 = 3.4  =>  tau in [2.32, 3.68]
  // Both hold first at tau = 2.32 (B's front reaches A's right side while their x ranges
  // [1.0, 5.4] and [-1.2, 1.2] still overlap).
  const OrientedBox a = Box(-20, 0, 0.0, 4, 2), b = Box(0, -15, kPi / 2, 4, 2);
  EXPECT_NEAR(TimeToCollision(a, {10, 0}, b, {0, 5}), 2.32, 1e-12);
  EXPECT_NEAR(TimeToCollision(b, {0, 5}, a, {10, 0}), 2.32, 1e-12);
  // Without the margin the x interval is [1.7, 2.3] and the y interval [2.4, 3.6]: a near miss.
  EXPECT_EQ(TimeToCollision(a, {10, 0}, b, {0, 5}, 5.0, 0.0), kInf);
}

TEST(Ttc, HeadOnClosesTheGapBetweenFrontBumpers) {
  // 4.8 x 1.85 m cars 50 m apart (centres), 0.5 m lateral offset, each at 10 m/s towards the other:
  // |50 - 20 tau| <= 2 * (2.4 + 0.2)  =>  tau = (50 - 5.2) / 20 = 2.24; lateral 0.5 <= 2 * 1.125.
  const OrientedBox a = Box(0, 0, 0.0, 4.8, 1.85), b = Box(50, 0.5, kPi, 4.8, 1.85);
  EXPECT_NEAR(TimeToCollision(a, {10, 0}, b, {-10, 0}), 2.24, 1e-12);
}

TEST(Ttc, ParallelLanesNeverMeet) {
  // 3.5 m between centre lines > 2 * (0.925 + 0.2) = 2.25 m; B overtakes A
  const OrientedBox a = Box(0, 0, 0.0, 4.8, 1.85), b = Box(-20, 3.5, 0.0, 4.8, 1.85);
  EXPECT_EQ(TimeToCollision(a, {10, 0}, b, {15, 0}), kInf);
  EXPECT_EQ(TimeToCollision(a, {10, 0}, b, {15, 0}, kInf), kInf);
  // same velocity, no relative motion, apart
  EXPECT_EQ(TimeToCollision(a, {10, 0}, b, {10, 0}), kInf);
}

TEST(Ttc, OverlappingNowIsZero) {
  const OrientedBox a = Box(0, 0, 0.0, 4, 2), b = Box(3, 0.5, 0.3, 4, 2);
  EXPECT_EQ(TimeToCollision(a, {10, 0}, b, {-3, 1}), 0.0);
  EXPECT_EQ(TimeToCollision(a, {0, 0}, b, {0, 0}), 0.0);
  // 0.3 m apart: overlapping with 0.2 m on each side (0.4 m), not with 0.1 m (0.2 m) at rest
  const OrientedBox c = Box(4.3, 0, 0.0, 4, 2);
  EXPECT_EQ(TimeToCollision(a, {0, 0}, c, {0, 0}, 5.0, 0.2), 0.0);
  EXPECT_EQ(TimeToCollision(a, {0, 0}, c, {0, 0}, 5.0, 0.1), kInf);
  // moving apart while overlapping is still 0
  EXPECT_EQ(TimeToCollision(a, {-5, 0}, c, {5, 0}, 5.0, 0.2), 0.0);
}

TEST(Ttc, CollisionBeyondTheHorizonIsInfinite) {
  // closing at 5 m/s over 50 - 5.2 = 44.8 m: contact at 8.96 s
  const OrientedBox a = Box(0, 0, 0.0, 4.8, 1.85), b = Box(50, 0, kPi, 4.8, 1.85);
  EXPECT_EQ(TimeToCollision(a, {2.5, 0}, b, {-2.5, 0}), kInf);
  EXPECT_NEAR(TimeToCollision(a, {2.5, 0}, b, {-2.5, 0}, 10.0), 8.96, 1e-12);
  EXPECT_NEAR(TimeToCollision(a, {2.5, 0}, b, {-2.5, 0}, 8.96 + 1e-9), 8.96, 1e-12);
}

TEST(Ttc, RotatedSquareCornerHitsTheFrontFace) {
  // A: 4 x 2 m at rest at the origin. B: a 2 x 2 m square turned 45 degrees at (10, 0) moving
  // west at 2 m/s; its corner points at A, sqrt(2) (half the diagonal) ahead of its centre.
  // No margin: the corner meets A's front face x = 2 when 10 - 2 tau - sqrt(2) = 2, i.e.
  // tau = 4 - sqrt(2)/2 = 3.29289. (B's own axes give earlier bounds: (10 - 2 tau)/sqrt(2) <=
  // 1 + 3 sqrt(2)/2 gives tau >= 2.79.)
  const OrientedBox a = Box(0, 0, 0.0, 4, 2), b = Box(10, 0, kPi / 4, 2, 2);
  EXPECT_NEAR(TimeToCollision(a, {0, 0}, b, {-2, 0}, 5.0, 0.0), 4.0 - kSqrt2 / 2, 1e-12);
  // With 0.2 m: the half-diagonal becomes 1.2 sqrt(2) and the face x = 2.2:
  // tau = (10 - 2.2 - 1.2 sqrt(2)) / 2 = 3.9 - 0.6 sqrt(2) = 3.05147.
  EXPECT_NEAR(TimeToCollision(a, {0, 0}, b, {-2, 0}), 3.9 - 0.6 * kSqrt2, 1e-12);
}

TEST(Ttc, RotatedBoxCornerHitsTheSquaresFace) {
  // A: 4 x 2 m turned 45 degrees at rest at the origin; its corners are +-2u +-v with
  // u = (1, 1)/sqrt(2), v = (-1, 1)/sqrt(2); the rightmost, 2u - v = (3 sqrt(2)/2, sqrt(2)/2).
  // B: a 2 x 2 m square (axis-aligned) at (10, 0) moving west at 2 m/s; its left face x = 9 - 2 tau
  // spans y in [-1, 1], which contains sqrt(2)/2. Contact when 9 - 2 tau = 3 sqrt(2)/2:
  // tau = (9 - 1.5 sqrt(2)) / 2 = 3.43934; A's own axes give the earlier bounds 4 - sqrt(2) and
  // (8 - sqrt(2)) / 2.
  const OrientedBox a = Box(0, 0, kPi / 4, 4, 2), b = Box(10, 0, 0.0, 2, 2);
  EXPECT_NEAR(TimeToCollision(a, {0, 0}, b, {-2, 0}, 5.0, 0.0), (9.0 - 1.5 * kSqrt2) / 2, 1e-12);
}

TEST(Ttc, VehicleStateOverloadPlacesTheEgoFootprintAheadOfTheRearAxle) {
  // ego rear axle at the origin heading east at 10 m/s, footprint centre 1.4 m ahead
  // (4.8 / 2 - 1.0 overhang); oncoming car centred at (50, 0) heading west at 10 m/s.
  // Inflated fronts at 1.4 + 2.4 + 0.2 = 4.0 and 50 - 2.6 = 47.4: tau = 43.4 / 20 = 2.17.
  VehicleState ego, other;
  ego.speed = 10.0;
  other.position = {50.0, 0.0};
  other.yaw = kPi;
  other.speed = 10.0;
  const VehicleBox box{4.8, 1.85};
  EXPECT_NEAR(TimeToCollision(ego, box, other, box, 5.0, 0.2, 1.4, 0.0), 2.17, 1e-12);
  EXPECT_NEAR(TimeToCollision(ego, box, other, box), 2.24, 1e-12);  // centres as reference points
}

TEST(Ttc, AgreesWithAnIndependentPolygonOverlapTest) {
  // random boxes and velocities: at the TTC the (slightly more) inflated polygons overlap, just
  // before it they do not; an infinite TTC means no overlap on a fine grid over the horizon
  RandomStream rng(7);
  int finite = 0, zero = 0, never = 0;
  for (int i = 0; i < 3000; ++i) {
    const OrientedBox a = Box(0, 0, rng.Uniform(-kPi, kPi), rng.Uniform(1, 6), rng.Uniform(1, 3));
    const OrientedBox b = Box(rng.Uniform(-30, 30), rng.Uniform(-30, 30), rng.Uniform(-kPi, kPi),
                              rng.Uniform(1, 6), rng.Uniform(1, 3));
    const Vec2 va{rng.Uniform(-10, 10), rng.Uniform(-10, 10)};
    const Vec2 vb{rng.Uniform(-10, 10), rng.Uniform(-10, 10)};
    const double inflate = rng.Uniform(0.0, 0.5);
    const double ttc = TimeToCollision(a, va, b, vb, 5.0, inflate);
    ASSERT_EQ(ttc, TimeToCollision(b, vb, a, va, 5.0, inflate));
    auto overlap_at = [&](double tau, double extra) {
      return PolygonsOverlap(MovedInflated(a, va, tau, inflate + extra),
                             MovedInflated(b, vb, tau, inflate + extra));
    };
    if (ttc == 0.0) {
      ++zero;
      ASSERT_TRUE(overlap_at(0.0, 1e-9));
    } else if (std::isfinite(ttc)) {
      ++finite;
      ASSERT_GE(ttc, 0.0);
      ASSERT_LE(ttc, 5.0);
      ASSERT_TRUE(overlap_at(ttc, 1e-7)) << i;
      ASSERT_FALSE(overlap_at(ttc - 1e-6, 0.0)) << i;
      ASSERT_FALSE(overlap_at(0.0, 0.0)) << i;
    } else {
      ++never;
      for (double tau = 0.0; tau <= 5.0; tau += 0.01) ASSERT_FALSE(overlap_at(tau, 0.0)) << i;
    }
  }
  EXPECT_GT(finite, 100);
  EXPECT_GT(zero, 5);
  EXPECT_GT(never, 100);
}

TEST(Ttc, DoesNotAllocate) {
  const OrientedBox a = Box(-20, 0, 0.0, 4, 2), b = Box(0, -15, kPi / 2, 4, 2);
  double sum = 0.0;
  if (!kCountsMallocs) GTEST_SKIP() << "AddressSanitizer owns malloc: no allocation count";
  g_mallocs = 0;
  g_count_mallocs = true;
  for (int i = 0; i < 1000; ++i) sum += TimeToCollision(a, {10, 0}, b, {0, 5.0 + 1e-3 * i});
  g_count_mallocs = false;
  EXPECT_EQ(g_mallocs, 0);
  EXPECT_GT(sum, 0.0);
}

TEST(Ttc, RejectsInvalidBoxes) {
  const OrientedBox a = Box(0, 0, 0, 4, 2);
  EXPECT_THROW(TimeToCollision(a, {0, 0}, Box(1, 1, 0, 0, 2), {0, 0}), std::invalid_argument);
  EXPECT_THROW(TimeToCollision(a, {0, 0}, Box(NAN, 1, 0, 4, 2), {0, 0}), std::invalid_argument);
  EXPECT_THROW(TimeToCollision(a, {0, INFINITY}, a, {0, 0}), std::invalid_argument);
  EXPECT_THROW(TimeToCollision(a, {0, 0}, a, {0, 0}, -1.0), std::invalid_argument);
  EXPECT_THROW(TimeToCollision(a, {0, 0}, a, {0, 0}, 5.0, -0.1), std::invalid_argument);
}

// Ego straight east at 10 m/s from x = 0; a 4 x 2 m car stands at (60, 0); another drives west in
// the next lane (3.5 m north) and never meets the ego.
struct StraightScene {
  Trajectory ego;
  std::vector<VehicleBox> boxes{{4.0, 2.0}, {4.8, 1.85}};
  PredictedStatesFn predict = [](double t, std::vector<VehicleState>& states) {
    states.assign(2, VehicleState{});
    states[0].t = t;
    states[0].position = {60.0, 0.0};
    states[1].t = t;
    states[1].position = {80.0 - 12.0 * t, 3.5};
    states[1].yaw = kPi;
    states[1].speed = 12.0;
  };
  explicit StraightScene(double t_end) {
    for (double t = 0.0; t < t_end + 1e-12; t += 0.5) {
      ego.points.push_back({t, 10 * t, {10 * t, 0.0}, 0.0, 0.0, 10.0, 0.0, 0.0});
    }
    if (ego.points.back().t < t_end) {
      ego.points.push_back({t_end, 10 * t_end, {10 * t_end, 0.0}, 0.0, 0.0, 10.0, 0.0, 0.0});
    }
  }
};

TEST(Ttc, MinAlongPlanFindsTheClosestApproach) {
  // at t_k the gap of the inflated boxes is 60 - 10 t_k - 4.4, closed at 10 m/s:
  // TTC_k = 5.56 - t_k (infinite while above the 5 s horizon), smallest at the plan's end t = 3
  const StraightScene scene(3.0);
  const VehicleBox ego_box{4.0, 2.0};
  const MinTtc m = MinTtcAlong(scene.ego, ego_box, 0.0, scene.boxes, scene.predict);
  EXPECT_NEAR(m.ttc, 2.56, 1e-9);
  EXPECT_NEAR(m.t, 3.0, 1e-12);
  EXPECT_EQ(m.vehicle, 0);
  EXPECT_EQ(m.steps, 31);  // 0, 0.1, ..., 3.0
}

TEST(Ttc, MinAlongPlanChecksTheOffGridEnd) {
  const StraightScene scene(3.05);
  const MinTtc m = MinTtcAlong(scene.ego, {4.0, 2.0}, 0.0, scene.boxes, scene.predict);
  EXPECT_EQ(m.steps, 32);
  EXPECT_NEAR(m.t, 3.05, 1e-12);
  EXPECT_NEAR(m.ttc, 2.51, 1e-9);
}

TEST(Ttc, MinAlongPlanStopsAtTheFirstTtcBelowTheThreshold) {
  // 5.56 - t_k < 3 first at t_k = 2.6
  const StraightScene scene(3.0);
  TtcOptions options;
  options.stop_below_s = 3.0;
  const MinTtc m = MinTtcAlong(scene.ego, {4.0, 2.0}, 0.0, scene.boxes, scene.predict, options);
  EXPECT_NEAR(m.t, 2.6, 1e-9);
  EXPECT_NEAR(m.ttc, 2.96, 1e-9);
  EXPECT_EQ(m.steps, 27);
}

TEST(Ttc, MinAlongPlanWithNoConflictIsInfinite) {
  const StraightScene scene(0.5);  // TTC_k = 5.56 - t_k > 5 for t_k <= 0.5
  const MinTtc m = MinTtcAlong(scene.ego, {4.0, 2.0}, 0.0, scene.boxes, scene.predict);
  EXPECT_EQ(m.ttc, kInf);
  EXPECT_EQ(m.vehicle, -1);
  EXPECT_EQ(m.steps, 6);
}

TEST(Ttc, MinAlongPlanRejectsAPredictionOfTheWrongSize) {
  const StraightScene scene(1.0);
  const std::vector<VehicleBox> one_box{{4.0, 2.0}};
  EXPECT_THROW(MinTtcAlong(scene.ego, {4.0, 2.0}, 0.0, one_box, scene.predict),
               std::invalid_argument);
  EXPECT_THROW(MinTtcAlong(Trajectory{}, {4.0, 2.0}, 0.0, scene.boxes, scene.predict),
               std::invalid_argument);
}

}  // namespace
}  // namespace turnlab::planner
