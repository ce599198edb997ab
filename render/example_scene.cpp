#include "render/example_scene.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace turnlab::render {

namespace {

constexpr double kPi = std::numbers::pi;

// the ego's path: north in the innermost approach lane, a cubic Bezier left turn, west out
std::vector<Vec2> EgoPath(const ExampleIntersection& g) {
  const double road = 0.5 * g.median_width + g.lanes * g.lane_width;
  const double lane_c = 0.5 * g.median_width + 0.5 * g.lane_width;
  std::vector<Vec2> path;
  for (double y = -45.0; y < -road; y += 3.0) path.push_back({lane_c, y});
  const Vec2 p0{lane_c, -road}, p3{-road, lane_c};
  const Vec2 p1{lane_c, -road + 0.55 * (road + lane_c)}, p2{-road + 0.55 * (road + lane_c), lane_c};
  for (int k = 0; k <= 24; ++k) {
    const double u = k / 24.0, v = 1.0 - u;
    path.push_back(p0 * (v * v * v) + p1 * (3 * v * v * u) + p2 * (3 * v * u * u) +
                   p3 * (u * u * u));
  }
  for (double x = -road - 3.0; x > -45.0; x -= 3.0) path.push_back({x, lane_c});
  return path;
}

// position and heading at arc length s along a polyline
Pose2 PoseAt(const std::vector<Vec2>& path, double s) {
  for (std::size_t i = 1; i < path.size(); ++i) {
    const double seg = Distance(path[i - 1], path[i]);
    if (s <= seg || i + 1 == path.size()) {
      const Vec2 d = path[i] - path[i - 1];
      const double u = std::clamp(s / seg, 0.0, 1.0);
      return {path[i - 1] + d * u, std::atan2(d.y, d.x)};
    }
    s -= seg;
  }
  return {path.front(), 0.0};
}

}  // namespace

StaticScene MakeExampleIntersection(const ExampleIntersection& g) {
  StaticScene s;
  const double m = 0.5 * g.median_width;
  const double a = m + g.lanes * g.lane_width;  // half road width
  const double e = g.leg_length;
  const auto cross = [&](double h) {
    return std::vector<Vec2>{{-h, -e}, {h, -e}, {h, -h}, {e, -h}, {e, h},   {h, h},
                             {h, e},   {-h, e}, {-h, h}, {-e, h}, {-e, -h}, {-h, -h}};
  };
  s.surfaces.push_back({SurfaceKind::kSidewalk, cross(a + g.sidewalk_width), {}});
  s.surfaces.push_back({SurfaceKind::kAsphalt, cross(a), {}});
  const double cw0 = a + 1.0, cw1 = cw0 + g.crosswalk_depth;  // crosswalk band along the leg
  const double stop = cw1 + 1.0;                              // stop line position
  for (int leg = 0; leg < 4; ++leg) {
    // build the east leg (x > 0, approach lanes on the north half), then turn it by leg * 90 deg
    const double yaw = leg * 0.5 * kPi;
    const auto R = [&](Vec2 p) { return Rotate(p, yaw); };
    const auto Rv = [&](std::vector<Vec2> pts) {
      for (Vec2& p : pts) p = R(p);
      return pts;
    };
    s.surfaces.push_back({SurfaceKind::kMedian, Rv({{stop, -m}, {e, -m}, {e, m}, {stop, m}}), {}});
    for (int k = 1; k < g.lanes; ++k) {
      const double y = m + k * g.lane_width;
      for (double side : {1.0, -1.0}) {
        Marking lane;
        lane.points = Rv({{stop + 12.0, side * y}, {e, side * y}});
        lane.dashed = true;
        s.markings.push_back(lane);
        Marking solid;  // solid lane lines close to the stop line
        solid.points = Rv({{stop, side * y}, {stop + 12.0, side * y}});
        s.markings.push_back(solid);
      }
    }
    for (double side : {1.0, -1.0}) {
      Marking edge;
      edge.points = Rv({{cw1, side * (a - 0.3)}, {e, side * (a - 0.3)}});
      s.markings.push_back(edge);
    }
    s.stop_lines.push_back({R({stop, m}), R({stop, a}), 0.45});
    s.crosswalks.push_back(
        {R({0.5 * (cw0 + cw1), -a}), R({0.5 * (cw0 + cw1), a}), g.crosswalk_depth, 0.5, 0.6});
  }
  return s;
}

FrameScene MakeExampleFrame(double t, const ExampleIntersection& g) {
  FrameScene f;
  f.time = t;
  const double m = 0.5 * g.median_width, w = g.lane_width;
  const std::vector<Vec2> path = EgoPath(g);

  // the ego: slows to 3 m/s at the turn, then accelerates
  const double s_ego = 26.0 + 3.0 * t + 0.15 * t * t;
  Vehicle ego;
  ego.pose = PoseAt(path, s_ego);
  ego.role = VehicleRole::kEgo;
  ego.label = "ego";
  f.vehicles.push_back(ego);
  // the planned path from the ego onwards
  f.planned_path.push_back(ego.pose.position);
  double s_acc = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    s_acc += Distance(path[i - 1], path[i]);
    if (s_acc > s_ego) f.planned_path.push_back(path[i]);
  }

  // oncoming southbound lanes (x < 0): lane k centre at x = -(m + (k + 0.5) w)
  struct Oncoming {
    int lane;
    double y0, speed;
    VehicleRole role;
    const char* label;
  };
  const Oncoming oncoming[] = {
      {0, 32.0, 8.0, VehicleRole::kCooperating, "#3"}, {0, 58.0, 9.0, VehicleRole::kOncoming, ""},
      {1, 20.0, 11.0, VehicleRole::kPreempting, "#5"}, {1, 48.0, 10.5, VehicleRole::kOncoming, ""},
      {1, 75.0, 10.0, VehicleRole::kOncoming, ""},     {2, 40.0, 6.0, VehicleRole::kYielding, "#7"},
      {2, 66.0, 7.0, VehicleRole::kOncoming, ""}};
  for (const Oncoming& o : oncoming) {
    Vehicle v;
    v.pose = {{-(m + (o.lane + 0.5) * w), o.y0 - o.speed * t}, -0.5 * kPi};
    v.role = o.role;
    v.label = o.label;
    if (o.role == VehicleRole::kOncoming && o.lane == 1) v.length = 5.2;
    f.vehicles.push_back(v);
  }
  // cross traffic waiting at the red light on the east and west legs, one car behind the ego
  const double stop = m + g.lanes * w + 1.0 + g.crosswalk_depth + 1.0;
  for (int k = 0; k < 3; ++k) {
    Vehicle east;
    east.pose = {{stop + 3.0 + k * 7.5, m + (k + 0.5) * w}, kPi};
    east.role = VehicleRole::kOther;
    f.vehicles.push_back(east);
    Vehicle west;
    west.pose = {{-stop - 3.0 - k * 7.0, -(m + (2 - k + 0.5) * w)}, 0.0};
    west.role = VehicleRole::kOther;
    west.body_color = Color{0.55f, 0.35f, 0.30f, 1.0f};
    f.vehicles.push_back(west);
  }
  Vehicle behind;
  behind.pose = PoseAt(path, std::max(0.0, s_ego - 14.0));
  behind.role = VehicleRole::kOther;
  f.vehicles.push_back(behind);

  // conflict points sampled around where the path crosses the first oncoming lane
  for (int k = 0; k < 10; ++k) {
    const double phi = 2.399963 * k;  // golden angle spiral, deterministic
    const double r = 0.35 * std::sqrt(k + 0.5);
    f.conflict_points.push_back(
        {{-(m + 0.5 * w) + 1.6 * r * std::cos(phi), -1.5 + 1.0 * r * std::sin(phi)}, 0.35, {}});
  }

  f.hud.time = t;
  f.hud.ego_speed = 3.0 + 0.3 * t;
  f.hud.decision = "go before #3 (yield predicted)";
  f.hud.a_c = -0.42 - 0.05 * t;
  f.hud.threshold_h = -1.13;
  char line[96];
  std::snprintf(line, sizeof line, "candidates tried: 1    T_e = %.2f s", 4.2 - 0.3 * t);
  f.hud.lines.push_back(line);
  return f;
}

}  // namespace turnlab::render
