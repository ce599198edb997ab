// Parameters of the ego car (a mid-size sedan by default, docs/design.md, "Ego vehicle") and of its
// trajectory-tracking controller. SI units; the reference point is the rear-axle centre.
#pragma once

#include <string>
#include <vector>

#include "common/angles.h"
#include "common/fields.h"
#include "common/vehicle_state.h"

namespace turnlab::vehicles {

struct VehicleParams {
  // geometry
  double length_m = 4.8;         // [m] bumper to bumper
  double width_m = 1.85;         // [m]
  double height_m = 1.45;        // [m]
  double wheelbase_m = 2.8;      // [m]
  double track_m = 1.6;          // [m]
  double rear_overhang_m = 1.0;  // [m] rear bumper to rear axle
  double wheel_radius_m = 0.33;  // [m]
  // mass
  double mass_kg = 1500.0;    // [kg]
  double cg_height_m = 0.55;  // [m] centre of mass above ground
  // steering and longitudinal limits
  double max_steer_rad = DegToRad(35.0);  // [rad] road-wheel angle
  double max_steer_rate_radps = 0.7;      // [rad/s] steering actuator rate at the road wheel
  double max_accel_mps2 = 3.0;            // [m/s^2] traction limit of the powertrain
  double max_decel_mps2 = 8.0;            // [m/s^2] service brake limit
  // tyres and suspension (Bullet btRaycastVehicle; see docs/dependencies.md)
  double tyre_friction = 1.0;               // [-] frictionSlip, acts as tyre mu
  double suspension_stiffness = 20.0;       // [1/s^2] per unit chassis mass
  double suspension_compression = 2.7;      // [1/s] damping per unit mass
  double suspension_relaxation = 4.5;       // [1/s]
  double suspension_rest_length_m = 0.30;   // [m]
  double suspension_max_travel_m = 0.20;    // [m]
  double suspension_max_force_n = 20000.0;  // [N]
  double roll_influence = 0.1;              // [-]
  // resistances (Bullet applies none)
  double rolling_resistance = 0.012;  // [-] coefficient times weight
  double drag_area_m2 = 0.65;         // [m^2] Cd * frontal area

  VehicleBox box() const { return {length_m, width_m}; }
  /// Offset from the rear axle to the footprint centre along the heading [m].
  double center_offset_m() const { return length_m / 2.0 - rear_overhang_m; }
  /// Largest path curvature the steering can hold [1/m], with a 10 % margin (docs/design.md, ICMP
  /// step 5).
  double max_curvature() const;
  /// Field errors and the rules between fields: the axles inside the body (rear_overhang_m +
  /// wheelbase_m <= length_m), the track within the width, the centre of mass below the roof and
  /// the body above the raycast car's clearance.
  std::vector<std::string> Validate() const;

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"length_m", "m", "bumper-to-bumper length", Range::Closed(2.0, 12.0)}, length_m);
    v(FieldInfo{"width_m", "m", "body width", Range::Closed(1.0, 3.0)}, width_m);
    v(FieldInfo{"height_m", "m", "body height", Range::Closed(1.0, 4.0)}, height_m);
    v(FieldInfo{"wheelbase_m", "m", "axle-to-axle distance", Range::Closed(1.5, 8.0)}, wheelbase_m);
    v(FieldInfo{"track_m", "m", "distance between left and right wheels", Range::Closed(1.0, 3.0)},
      track_m);
    v(FieldInfo{"rear_overhang_m", "m", "rear bumper to rear axle", Range::Closed(0.0, 3.0)},
      rear_overhang_m);
    v(FieldInfo{"wheel_radius_m", "m", "tyre radius", Range::Closed(0.2, 0.6)}, wheel_radius_m);
    v(FieldInfo{"mass_kg", "kg", "vehicle mass", Range::Closed(500.0, 10000.0)}, mass_kg);
    v(FieldInfo{"cg_height_m", "m", "centre of mass above the ground",
                Range{0.0, 2.0, true, false}},
      cg_height_m);
    v(FieldInfo{"max_steer_rad", "rad", "largest road-wheel angle", Range{0.0, 1.2, true, false}},
      max_steer_rad);
    v(FieldInfo{"max_steer_rate_radps", "rad/s", "steering rate at the road wheel",
                Range{0.0, 2.0, true, false}},
      max_steer_rate_radps);
    v(FieldInfo{"max_accel_mps2", "m/s^2", "largest drive acceleration",
                Range{0.0, 10.0, true, false}},
      max_accel_mps2);
    v(FieldInfo{"max_decel_mps2", "m/s^2", "largest braking deceleration",
                Range{0.0, 15.0, true, false}},
      max_decel_mps2);
    v(FieldInfo{"tyre_friction", "", "tyre friction coefficient (Bullet frictionSlip)",
                Range{0.0, 2.0, true, false}},
      tyre_friction);
    v(FieldInfo{"suspension_stiffness", "1/s^2", "spring rate per unit chassis mass",
                Range{0.0, 200.0, true, false}},
      suspension_stiffness);
    v(FieldInfo{"suspension_compression", "1/s", "compression damping per unit mass",
                Range{0.0, 20.0, true, false}},
      suspension_compression);
    v(FieldInfo{"suspension_relaxation", "1/s", "rebound damping per unit mass",
                Range{0.0, 20.0, true, false}},
      suspension_relaxation);
    v(FieldInfo{"suspension_rest_length_m", "m", "spring rest length",
                Range{0.0, 1.0, true, false}},
      suspension_rest_length_m);
    v(FieldInfo{"suspension_max_travel_m", "m", "largest spring travel",
                Range{0.0, 0.5, true, false}},
      suspension_max_travel_m);
    v(FieldInfo{"suspension_max_force_n", "N", "largest spring force",
                Range{0.0, 1e6, true, false}},
      suspension_max_force_n);
    v(FieldInfo{"roll_influence", "", "share of lateral force that rolls the body",
                Range::Closed(0.0, 1.0)},
      roll_influence);
    v(FieldInfo{"rolling_resistance", "", "rolling-resistance coefficient",
                Range::Closed(0.0, 0.1)},
      rolling_resistance);
    v(FieldInfo{"drag_area_m2", "m^2", "drag coefficient times frontal area",
                Range::Closed(0.0, 10.0)},
      drag_area_m2);
  }
};

/// Gains of the trajectory-tracking controller (lateral + longitudinal). These are parameters of
/// tracking-error studies.
struct ControllerParams {
  // lateral
  double lookahead_min_m = 3.0;      // [m] shortest look-ahead distance
  double lookahead_time_s = 0.5;     // [s] look-ahead grows with speed: l = max(min, v * time)
  double lateral_gain = 1.0;         // [-] gain on the cross-track term 2 e / l^2
  double heading_gain = 1.0;         // [-] gain on the heading error
  double curvature_preview_s = 0.0;  // [s] feed-forward read v * this ahead
  // longitudinal
  double speed_kp = 1.0;                // [1/s] on speed error
  double speed_ki = 0.1;                // [1/s^2] on the speed-error integral
  double station_kp = 0.5;              // [1/s^2] on station error
  double accel_feedforward = 1.0;       // [-] weight of the planned acceleration
  double speed_integral_limit_m = 2.0;  // [m] bound on the speed-error integral (anti-windup)
  double station_error_limit_m = 3.0;   // [m] bound on the station error fed back
  // standstill
  double stop_speed_mps = 0.05;     // [m/s] reference speed below which the reference stands
  double stop_station_tol_m = 0.5;  // [m] station error within which the car has arrived
  double hold_decel_mps2 = 3.0;     // [m/s^2] firm brake commanded to stop and hold

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"lookahead_min_m", "m", "shortest look-ahead distance",
                Range{0.0, 30.0, true, false}},
      lookahead_min_m);
    v(FieldInfo{"lookahead_time_s", "s", "look-ahead time (distance = speed * time)",
                Range::Closed(0.0, 5.0)},
      lookahead_time_s);
    v(FieldInfo{"lateral_gain", "", "gain on the cross-track error", Range::Closed(0.0, 10.0)},
      lateral_gain);
    v(FieldInfo{"heading_gain", "", "gain on the heading error", Range::Closed(0.0, 10.0)},
      heading_gain);
    v(FieldInfo{"curvature_preview_s", "s",
                "curvature feed-forward taken this far ahead (speed * time) of the foot point",
                Range::Closed(0.0, 3.0)},
      curvature_preview_s);
    v(FieldInfo{"speed_kp", "1/s", "proportional gain on speed error", Range::Closed(0.0, 20.0)},
      speed_kp);
    v(FieldInfo{"speed_ki", "1/s^2", "integral gain on speed error", Range::Closed(0.0, 20.0)},
      speed_ki);
    v(FieldInfo{"station_kp", "1/s^2", "proportional gain on station error",
                Range::Closed(0.0, 20.0)},
      station_kp);
    v(FieldInfo{"accel_feedforward", "", "weight of the planned acceleration",
                Range::Closed(0.0, 2.0)},
      accel_feedforward);
    v(FieldInfo{"speed_integral_limit_m", "m", "bound on the speed-error integral",
                Range::Closed(0.0, 20.0)},
      speed_integral_limit_m);
    v(FieldInfo{"station_error_limit_m", "m", "bound on the station error fed back",
                Range::Closed(0.0, 20.0)},
      station_error_limit_m);
    v(FieldInfo{"stop_speed_mps", "m/s", "reference speed below which the reference stands still",
                Range::Closed(0.0, 1.0)},
      stop_speed_mps);
    v(FieldInfo{"stop_station_tol_m", "m", "station error within which the car has arrived",
                Range::Closed(0.0, 5.0)},
      stop_station_tol_m);
    v(FieldInfo{"hold_decel_mps2", "m/s^2", "firm brake commanded to stop and hold",
                Range{0.0, 10.0, true, false}},
      hold_decel_mps2);
  }
};

}  // namespace turnlab::vehicles
