// A planner plug-in for turnlab (docs/plugins.md): the time-window planner. It follows the
// intersection's nominal left-turn path and turns only when every oncoming vehicle that has not
// yet cleared a lane's conflict zone reaches it at least `kMarginS` after the ego has left that
// lane; otherwise it stops before the first zone. Once past the hold point it keeps going.
#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "planner/plugin.h"

namespace {

using turnlab::Path;
using turnlab::Trajectory;
using turnlab::planner::PlanDecision;
using turnlab::planner::PlanningSnapshot;
using turnlab::planner::PlanResult;

constexpr double kCruiseMps = 8.0;    // [m/s] approach speed
constexpr double kLateralMps2 = 2.0;  // [m/s^2] lateral acceleration through the turn
constexpr double kAccelMps2 = 1.5;    // [m/s^2]
constexpr double kBrakeMps2 = 2.5;    // [m/s^2]
constexpr double kMarginS = 2.0;      // [s] between the ego leaving a lane and the next car
constexpr double kHorizonS = 8.0;     // [s] of every plan
constexpr double kSampleS = 0.1;      // [s] between trajectory samples

class WindowPlanner : public turnlab::planner::Planner {
 public:
  explicit WindowPlanner(const turnlab::world::Intersection& intersection)
      : intersection_(intersection),
        turn_speed_(std::min(
            kCruiseMps, std::sqrt(kLateralMps2 / intersection.nominal_path().MaxAbsCurvature()))) {}

  std::string_view name() const override { return "window"; }

  PlanResult Plan(const PlanningSnapshot& snapshot) override {
    const Path& path = intersection_.nominal_path();
    s_ = first_ ? path.Project(snapshot.ego.position).s
                : path.Project(snapshot.ego.position, s_ - 2.0, s_ + 20.0).s;
    first_ = false;
    const double hold = intersection_.hold_s();
    const double v = std::max(snapshot.ego.speed, 0.0);
    Trajectory go = Profile(snapshot.t, v, std::numeric_limits<double>::infinity());
    committed_ = committed_ || (go_ && s_ > hold - 0.5);
    go_ = committed_ || WindowOpen(snapshot, go);

    PlanResult result;
    result.decision = go_ ? PlanDecision::kGo : PlanDecision::kYield;
    result.trajectory = go_ ? std::move(go) : Profile(snapshot.t, v, hold);
    result.message = std::string(turnlab::planner::ToString(result.decision)) + ": " +
                     (committed_ ? "committed"
                      : go_      ? "window open"
                                 : "waiting for a window");
    return result;
  }

 private:
  // Whether the ego, driving `go`, leaves every oncoming lane kMarginS before the next vehicle
  // that has not cleared the lane's zone reaches it (vehicles keep their speed).
  bool WindowOpen(const PlanningSnapshot& snapshot, const Trajectory& go) const {
    const auto& lanes = intersection_.oncoming_lanes();
    for (const auto& vehicle : snapshot.vehicles) {
      const auto& lane = lanes[static_cast<std::size_t>(vehicle.lane)];
      if (vehicle.s - vehicle.box.length > lane.zone_out_s) continue;  // past the zone
      const double to_zone = lane.zone_in_s - vehicle.s;
      const double arrival = to_zone <= 0.0              ? 0.0
                             : vehicle.state.speed > 0.1 ? to_zone / vehicle.state.speed
                                                         : std::numeric_limits<double>::infinity();
      const double ego_leaves = go.TimeAtStation(lane.ego_out_s) - snapshot.t;
      if (arrival < ego_leaves + kMarginS) return false;
    }
    return true;
  }

  // The motion from (t0, s_, v) along the nominal path: towards the cruise speed (the turn
  // speed on the curve), braking to a stop at station `stop` when it is finite.
  Trajectory Profile(double t0, double v, double stop) const {
    const Path& path = intersection_.nominal_path();
    Trajectory trajectory;
    trajectory.path = path;
    double s = s_, a_prev = 0.0;
    for (double t = 0.0; t <= kHorizonS + 1e-9; t += kSampleS) {
      const double curve = std::abs(path.CurvatureAt(s + 5.0)) > 1e-3 ? turn_speed_ : kCruiseMps;
      double wanted = curve;
      if (std::isfinite(stop))
        wanted = std::min(wanted, std::sqrt(2.0 * kBrakeMps2 * std::max(stop - s, 0.0)));
      const double a = std::clamp((wanted - v) / 0.5, -kBrakeMps2 - 1.0, kAccelMps2);
      const turnlab::PathPoint p = path.At(s);
      trajectory.points.push_back({t0 + t, s, p.position, p.heading, p.curvature, v, a,
                                   t > 0.0 ? (a - a_prev) / kSampleS : 0.0});
      a_prev = a;
      s += std::max(v * kSampleS + 0.5 * a * kSampleS * kSampleS, 0.0);
      v = std::max(v + a * kSampleS, 0.0);
    }
    return trajectory;
  }

  const turnlab::world::Intersection& intersection_;
  double turn_speed_;  // [m/s]
  double s_ = 0.0;     // [m] ego station on the nominal path
  bool first_ = true;
  bool go_ = false;
  bool committed_ = false;
};

std::unique_ptr<turnlab::planner::Planner> MakeWindowPlanner(
    const turnlab::planner::PluginContext& context) {
  return std::make_unique<WindowPlanner>(*context.intersection);
}

}  // namespace

TURNLAB_PLANNER_PLUGIN("window", MakeWindowPlanner)
