// The parametric four-leg intersection of docs/design.md ("World") and its left-turn geometry.
//
// Frame: origin at the centre of the intersection, x east, y north. Right-hand traffic. The ego
// approaches on the south leg heading north (+y) in approach lane `ego_lane` (0 = next to the
// median), turns left and leaves on the west leg heading west (-x) in exit lane `exit_lane`.
// The oncoming vehicles come from the north leg heading south (-y) on approach lanes 0..n-1
// (0 = next to the median) and go straight through. Oncoming lane stations s [m] grow along the
// direction of travel from the lane's start, `approach_length_m` before its stop line.
#pragma once

#include <string>
#include <vector>

#include "common/fields.h"
#include "common/path.h"
#include "common/vec2.h"
#include "common/vehicle_state.h"

namespace turnlab::world {

struct IntersectionParams {
  int approach_lanes = 3;            // per leg, incoming
  int exit_lanes = 3;                // per leg, outgoing
  double lane_width_m = 3.5;         // [m]
  double median_width_m = 2.0;       // [m] painted or raised median between directions
  double crosswalk_width_m = 4.0;    // [m] band just outside the box on every leg
  double stop_line_gap_m = 1.0;      // [m] from the crosswalk to the stop line
  double approach_length_m = 150.0;  // [m] simulated length of each leg before its stop line
  int ego_lane = 0;                  // ego's approach lane on the south leg (0 = inner)
  int exit_lane = 0;                 // ego's exit lane on the west leg (0 = inner)
  int oncoming_lanes = 3;            // oncoming through lanes the ego crosses (1..approach_lanes)
  double exit_length_m = 40.0;       // [m] of the exit leg in the ego's path after the box

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"approach_lanes", "", "incoming lanes per leg", Range::Closed(1, 6)},
      approach_lanes);
    v(FieldInfo{"exit_lanes", "", "outgoing lanes per leg", Range::Closed(1, 6)}, exit_lanes);
    v(FieldInfo{"lane_width_m", "m", "lane width", Range::Closed(2.5, 5.0)}, lane_width_m);
    v(FieldInfo{"median_width_m", "m", "median between the two directions of a road",
                Range::Closed(0.0, 20.0)},
      median_width_m);
    v(FieldInfo{"crosswalk_width_m", "m", "crosswalk band outside the box",
                Range::Closed(0.0, 10.0)},
      crosswalk_width_m);
    v(FieldInfo{"stop_line_gap_m", "m", "gap from crosswalk to stop line",
                Range::Closed(0.0, 10.0)},
      stop_line_gap_m);
    v(FieldInfo{"approach_length_m", "m", "simulated leg length before the stop line",
                Range::Closed(30.0, 1000.0)},
      approach_length_m);
    v(FieldInfo{"ego_lane", "", "ego approach lane (0 = next to the median)", Range::Closed(0, 5)},
      ego_lane);
    v(FieldInfo{"exit_lane", "", "ego exit lane (0 = next to the median)", Range::Closed(0, 5)},
      exit_lane);
    v(FieldInfo{"oncoming_lanes", "", "oncoming through lanes the ego crosses",
                Range::Closed(1, 6)},
      oncoming_lanes);
    v(FieldInfo{"exit_length_m", "m", "length of the exit leg in the ego's path",
                Range::Closed(5.0, 200.0)},
      exit_length_m);
  }
  /// Field messages plus the cross-field rules (lane indices within the lane counts).
  std::vector<std::string> Validate() const;
};

/// One oncoming through lane and where the ego's nominal left turn crosses it.
struct OncomingLane {
  int index = 0;             // 0 = next to the median
  double center_x = 0.0;     // [m] lane centreline x
  Vec2 start;                // [m] station 0 of the lane
  Vec2 direction{0, -1};     // unit direction of travel
  double length = 0.0;       // [m] lane length from start through the intersection to its end
  double stop_line_s = 0.0;  // [m] station of the stop line
  // conflict zone: stations of the lane where the ego's footprint, swept along the nominal
  // path, overlaps the lane strip; and the conflict point, where the ego reference point's
  // nominal path crosses the lane centreline (the d of eqs. 3-4 is measured to it)
  double zone_in_s = 0.0;   // [m] lane station where the zone begins
  double zone_out_s = 0.0;  // [m] lane station where the zone ends
  double conflict_s = 0.0;  // [m] lane station of the conflict point
  Vec2 conflict_point;      // [m]
  // the same zone in ego stations along the nominal path (reference point)
  double ego_in_s = 0.0;     // [m] first station at which the ego footprint touches the lane
  double ego_out_s = 0.0;    // [m] station at which it has left the lane
  double ego_cross_s = 0.0;  // [m] station of the conflict point

  Vec2 PositionAt(double s) const { return start + direction * s; }
  /// Station of the foot of `p` on the lane centreline.
  double StationOf(const Vec2& p) const { return Dot(p - start, direction); }
};

class Intersection {
 public:
  /// Builds the geometry; `params` must be valid (Validate() empty) and `ego_box` /
  /// `rear_overhang_m` describe the ego footprint around its rear axle, used to sweep the
  /// conflict zones. Throws std::invalid_argument on invalid parameters.
  Intersection(const IntersectionParams& params, const VehicleBox& ego_box, double rear_overhang_m);

  const IntersectionParams& params() const { return params_; }
  /// Half size of the square box of the intersection [m].
  double box_half() const { return box_half_; }
  /// Distance from the centre to every leg's stop line [m].
  double stop_line_distance() const {
    return box_half_ + params_.crosswalk_width_m + params_.stop_line_gap_m;
  }
  /// Centre x of the ego's approach lane (south leg, northbound) [m].
  double ego_lane_x() const { return ego_lane_x_; }
  /// Centre y of the ego's exit lane (west leg, westbound) [m].
  double exit_lane_y() const { return exit_lane_y_; }

  /// The nominal path of the ego's reference point: straight along the approach lane from
  /// `approach_length_m` before the stop line, a G2 left turn, and the exit lane to its end.
  const Path& nominal_path() const { return nominal_path_; }
  /// Station on the nominal path of the ego's stop line and of the exit line (the point D,
  /// where the ego leaves the intersection: the outer edge of the west crosswalk).
  double ego_stop_line_s() const { return ego_stop_line_s_; }
  double exit_line_s() const { return exit_line_s_; }
  Vec2 destination() const { return nominal_path_.PositionAt(exit_line_s_); }
  /// Station at which the ego holds (waits) before its first conflict zone: its footprint
  /// stays `margin` [m] short of the zone.
  double hold_s(double margin = 0.5) const;

  const std::vector<OncomingLane>& oncoming_lanes() const { return lanes_; }
  /// Lane index for a point, or -1 when it lies in no oncoming lane strip.
  int OncomingLaneAt(const Vec2& p) const;

  /// Pose of the ego's start: rear axle on the approach lane centre, front bumper
  /// `distance_to_stop_line` [m] before the stop line, heading north.
  VehicleState EgoStart(double distance_to_stop_line, double speed) const;

  /// Corners (counter-clockwise) of a footprint with reference point `pose`, extending
  /// `rear` [m] behind it and `box.length - rear` ahead.
  static std::vector<Vec2> Footprint(const Pose2& pose, const VehicleBox& box, double rear);

 private:
  IntersectionParams params_;
  double box_half_ = 0.0;
  double ego_lane_x_ = 0.0;
  double exit_lane_y_ = 0.0;
  Path nominal_path_;
  double ego_stop_line_s_ = 0.0;
  double exit_line_s_ = 0.0;
  double ego_length_ = 0.0;
  double ego_rear_ = 0.0;
  std::vector<OncomingLane> lanes_;
};

}  // namespace turnlab::world
