#include "world/intersection.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace turnlab::world {
namespace {

// Quintic Bezier through control points c[0..5], with its first two derivatives.
struct Quintic {
  std::array<Vec2, 6> c;
  Vec2 Eval(double u) const { return Bernstein(c, u); }
  std::pair<Vec2, Vec2> Derivs(double u) const {
    std::array<Vec2, 5> d1;
    for (int i = 0; i < 5; ++i) d1[i] = (c[i + 1] - c[i]) * 5.0;
    std::array<Vec2, 4> d2;
    for (int i = 0; i < 4; ++i) d2[i] = (d1[i + 1] - d1[i]) * 4.0;
    return {Bernstein(d1, u), Bernstein(d2, u)};
  }
  template <std::size_t N>
  static Vec2 Bernstein(std::array<Vec2, N> p, double u) {  // de Casteljau
    for (std::size_t k = N - 1; k > 0; --k) {
      for (std::size_t i = 0; i < k; ++i) p[i] = p[i] * (1.0 - u) + p[i + 1] * u;
    }
    return p[0];
  }
};

Path Straight(const Vec2& a, const Vec2& b, double step) {
  const int n = std::max(1, static_cast<int>(std::ceil(Distance(a, b) / step)));
  std::vector<Vec2> v;
  for (int i = 0; i <= n; ++i) v.push_back(a + (b - a) * (static_cast<double>(i) / n));
  Path p = Path::FromPolyline(v);
  return p;
}

}  // namespace

std::vector<std::string> IntersectionParams::Validate() const {
  std::vector<std::string> errors = ValidateFields(*this);
  if (ego_lane >= approach_lanes) {
    errors.push_back("ego_lane = " + std::to_string(ego_lane) +
                     ": expected a lane index below approach_lanes (" +
                     std::to_string(approach_lanes) + ")");
  }
  if (exit_lane >= exit_lanes) {
    errors.push_back("exit_lane = " + std::to_string(exit_lane) +
                     ": expected a lane index below exit_lanes (" + std::to_string(exit_lanes) +
                     ")");
  }
  if (oncoming_lanes > approach_lanes) {
    errors.push_back("oncoming_lanes = " + std::to_string(oncoming_lanes) +
                     ": expected at most approach_lanes (" + std::to_string(approach_lanes) + ")");
  }
  return errors;
}

Intersection::Intersection(const IntersectionParams& params, const VehicleBox& ego_box,
                           double rear_overhang_m)
    : params_(params), ego_length_(ego_box.length), ego_rear_(rear_overhang_m) {
  if (const auto errors = params.Validate(); !errors.empty()) {
    throw std::invalid_argument("invalid intersection: " + errors.front());
  }
  const double w = params.lane_width_m;
  const double half_median = params.median_width_m / 2.0;
  box_half_ = half_median + std::max(params.approach_lanes, params.exit_lanes) * w;
  ego_lane_x_ = half_median + (params.ego_lane + 0.5) * w;
  exit_lane_y_ = half_median + (params.exit_lane + 0.5) * w;
  const double stop_dist = stop_line_distance();

  // nominal path: approach straight, G2 quintic turn from the south to the west box edge (zero
  // curvature at both ends, like a clothoid-arc-clothoid), exit straight
  const Vec2 start{ego_lane_x_, -(stop_dist + params.approach_length_m)};
  const Vec2 turn_in{ego_lane_x_, -box_half_};
  const Vec2 turn_out{-box_half_, exit_lane_y_};
  const Vec2 end{-box_half_ - params.exit_length_m, exit_lane_y_};
  const double dx = turn_in.x - turn_out.x;  // the turn spans dx east-west, dy north-south
  const double dy = turn_out.y - turn_in.y;
  Quintic q;
  q.c = {turn_in,
         turn_in + Vec2{0.0, 0.28 * dy},
         turn_in + Vec2{0.0, 0.56 * dy},
         turn_out + Vec2{0.56 * dx, 0.0},
         turn_out + Vec2{0.28 * dx, 0.0},
         turn_out};
  Path turn = Path::FromCurve([&q](double u) { return q.Eval(u); }, 400,
                              [&q](double u) { return q.Derivs(u); });
  nominal_path_ = Straight(start, turn_in, 1.0);
  nominal_path_.Append(turn);
  nominal_path_.Append(Straight(turn_out, end, 1.0));

  ego_stop_line_s_ = params.approach_length_m - (ego_length_ - ego_rear_);
  const double turn_end_s = nominal_path_.length() - params.exit_length_m;
  exit_line_s_ = turn_end_s + params.crosswalk_width_m;

  // oncoming lanes and their conflict zones, swept with the ego footprint along the path
  for (int i = 0; i < params.oncoming_lanes; ++i) {
    OncomingLane lane;
    lane.index = i;
    lane.center_x = -(half_median + (i + 0.5) * w);
    lane.start = {lane.center_x, stop_dist + params.approach_length_m};
    lane.direction = {0.0, -1.0};
    lane.length = 2.0 * (stop_dist + params.approach_length_m);
    lane.stop_line_s = params.approach_length_m;
    const double x_lo = lane.center_x - w / 2.0, x_hi = lane.center_x + w / 2.0;
    double y_min = std::numeric_limits<double>::infinity();
    double y_max = -std::numeric_limits<double>::infinity();
    double s_in = -1.0, s_out = -1.0;
    const double ds = 0.05;
    for (double s = ego_stop_line_s_; s <= exit_line_s_ + ego_length_; s += ds) {
      const PathPoint p = nominal_path_.At(s);
      const auto corners = Footprint({p.position, p.heading}, ego_box, ego_rear_);
      double cx_lo = 1e300, cx_hi = -1e300, cy_lo = 1e300, cy_hi = -1e300;
      for (const Vec2& c : corners) {
        cx_lo = std::min(cx_lo, c.x);
        cx_hi = std::max(cx_hi, c.x);
        cy_lo = std::min(cy_lo, c.y);
        cy_hi = std::max(cy_hi, c.y);
      }
      if (cx_hi >= x_lo && cx_lo <= x_hi) {
        if (s_in < 0.0) s_in = s;
        s_out = s;
        y_min = std::min(y_min, cy_lo);
        y_max = std::max(y_max, cy_hi);
      }
    }
    if (s_in < 0.0) throw std::logic_error("nominal path does not cross oncoming lane");
    lane.ego_in_s = s_in;
    lane.ego_out_s = s_out + ds;
    const double cross_s = FirstCrossing(nominal_path_, {lane.center_x, 0.0}, {1.0, 0.0});
    lane.ego_cross_s = cross_s;
    lane.conflict_point = nominal_path_.PositionAt(cross_s);
    lane.conflict_s = lane.StationOf(lane.conflict_point);
    lane.zone_in_s = lane.StationOf({lane.center_x, y_max});
    lane.zone_out_s = lane.StationOf({lane.center_x, y_min});
    lanes_.push_back(lane);
  }
}

double Intersection::hold_s(double margin) const { return lanes_.front().ego_in_s - margin; }

int Intersection::OncomingLaneAt(const Vec2& p) const {
  const double w = params_.lane_width_m;
  for (const auto& lane : lanes_) {
    if (std::abs(p.x - lane.center_x) <= w / 2.0) return lane.index;
  }
  return -1;
}

VehicleState Intersection::EgoStart(double distance_to_stop_line, double speed) const {
  VehicleState s;
  s.position = nominal_path_.PositionAt(ego_stop_line_s_ - distance_to_stop_line);
  s.yaw = nominal_path_.HeadingAt(0.0);
  s.speed = speed;
  return s;
}

std::vector<Vec2> Intersection::Footprint(const Pose2& pose, const VehicleBox& box, double rear) {
  const double front = box.length - rear;
  const double half_w = box.width / 2.0;
  return {pose.ToWorld({-rear, -half_w}), pose.ToWorld({front, -half_w}),
          pose.ToWorld({front, half_w}), pose.ToWorld({-rear, half_w})};
}

}  // namespace turnlab::world
