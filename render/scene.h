// A plain description of what to draw: road surfaces, markings, vehicles, a planned path,
// conflict points and HUD text. It knows nothing of planners or simulators; the caller fills it.
//
// World frame: x east, y north, z up, metres; yaw counter-clockwise from +x [rad]. The road lies
// in the plane z = 0.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "common/pose.h"
#include "common/vec2.h"

namespace turnlab::render {

/// A linear RGBA colour, each channel in [0, 1]; alpha < 1 blends over what lies below.
struct Color {
  float r = 0.0f;
  float g = 0.0f;
  float b = 0.0f;
  float a = 1.0f;
  bool operator==(const Color&) const = default;
};

struct Vec3 {
  double x = 0.0;  // [m] east
  double y = 0.0;  // [m] north
  double z = 0.0;  // [m] up
};

/// A unit quaternion (x, y, z, w), as btQuaternion gives it.
struct Quaternion {
  double x = 0.0;
  double y = 0.0;
  double z = 0.0;
  double w = 1.0;
};

// ---------------------------------------------------------------------------------------------
// static scene: drawn once per renderer, uploaded to the GPU once

enum class SurfaceKind { kAsphalt, kMedian, kSidewalk, kGrass };

/// A flat road surface: a simple polygon (no self-intersection, no holes), either winding.
/// Later kinds draw over earlier ones in the order grass, sidewalk, asphalt, median.
struct SurfacePolygon {
  SurfaceKind kind = SurfaceKind::kAsphalt;
  std::vector<Vec2> outline;   // [m], at least 3 points, not closed (last != first)
  std::optional<Color> color;  // overrides the kind's palette colour
};

/// A painted line along a polyline; dashed lines repeat dash_length painted, gap_length blank.
struct Marking {
  std::vector<Vec2> points;  // [m], at least 2
  double width = 0.15;       // [m]
  Color color = {0.96f, 0.96f, 0.94f, 1.0f};
  bool dashed = false;
  double dash_length = 3.0;  // [m]
  double gap_length = 6.0;   // [m]
};

/// A solid white bar across the approach lanes from a to b.
struct StopLine {
  Vec2 a;
  Vec2 b;
  double width = 0.4;  // [m], along the driving direction
};

/// Zebra stripes across the road from a to b (the crossing pedestrians' walking line); each
/// stripe is `depth` long along the traffic direction (perpendicular to a->b).
struct Crosswalk {
  Vec2 a;
  Vec2 b;
  double depth = 3.0;         // [m]
  double stripe_width = 0.5;  // [m], measured along a->b
  double gap = 0.5;           // [m], between stripes
};

struct StaticScene {
  Color ground = {0.56f, 0.68f, 0.45f, 1.0f};  // everything outside the polygons (grass)
  std::vector<SurfacePolygon> surfaces;
  std::vector<Marking> markings;
  std::vector<StopLine> stop_lines;
  std::vector<Crosswalk> crosswalks;
};

// ---------------------------------------------------------------------------------------------
// frame scene: what changes from frame to frame

/// The role of a vehicle in the interaction; it picks the palette colour and the tint.
enum class VehicleRole { kEgo, kOncoming, kCooperating, kYielding, kPreempting, kOther };

/// A wheel pose as btRaycastVehicle::getWheelTransformWS gives it: the centre, and an
/// orientation whose local x axis is the axle (Bullet's wheel basis: axle, forward, up).
struct WheelPose {
  Vec3 position;           // [m]
  Quaternion orientation;  // local x = axle direction
};

struct Vehicle {
  Pose2 pose;            // centre of the footprint [m] and heading [rad]
  double length = 4.6;   // [m]
  double width = 1.85;   // [m]
  double height = 1.45;  // [m]
  VehicleRole role = VehicleRole::kOncoming;
  std::optional<Color> body_color;  // overrides the role's palette colour (tints still apply)
  std::vector<WheelPose> wheels;    // empty: four wheels placed from the box dimensions
  double wheel_radius = 0.33;       // [m]
  double wheel_width = 0.22;        // [m]
  std::string label;                // drawn beside the vehicle when not empty, e.g. "#3"
};

/// A sampled conflict point (e.g. from the planner's GMM), drawn as a disc on the road.
struct ConflictPoint {
  Vec2 position;               // [m]
  double radius = 0.45;        // [m]
  std::optional<Color> color;  // default: the conflict-point palette colour
};

/// The lamp a signal head shows.
enum class SignalLamp { kGreen, kYellow, kRed };

/// A signal head at a stop line: a dark post with a lamp box on top lit in its phase's colour
/// (seen from above, the lamp's top shows the colour).
struct SignalHead {
  Vec2 position;  // [m] foot of the post
  SignalLamp lamp = SignalLamp::kGreen;
};

/// Heads-up display values; an empty optional or string is left out.
struct Hud {
  std::optional<double> time;         // [s]
  std::optional<double> ego_speed;    // [m/s]
  std::string decision;               // e.g. "go before #3 (yield predicted)"
  std::optional<double> a_c;          // cooperating vehicle's a_c [m/s^2], paper eq. 3
  std::optional<double> threshold_h;  // the yield threshold H [m/s^2], paper eq. 4
  std::string signal;                 // phase of the ego's approach, e.g. "yellow", "all red"
  std::optional<double> signal_left;  // [s] until that phase changes
  std::vector<std::string> lines;     // free text lines below the fields
};

struct FrameScene {
  double time = 0.0;  // [s]
  std::vector<Vehicle> vehicles;
  std::vector<Vec2> planned_path;  // ego's planned path [m], drawn as a ribbon
  double path_width = 0.8;         // [m]
  std::vector<ConflictPoint> conflict_points;
  std::vector<SignalHead> signal_heads;
  Hud hud;
};

}  // namespace turnlab::render
