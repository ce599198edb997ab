#include "planner/signal_gate.h"

#include <algorithm>
#include <utility>

#include "planner/path_speed_profile.h"

namespace turnlab::planner {

bool WillStopAtSignal(const OncomingObservation& v, const world::OncomingLane& lane,
                      const world::SignalState& state, double b) {
  if (state.phase == world::SignalPhase::kGreen) return false;
  const double d = lane.stop_line_s - v.s;
  const double speed = std::max(v.state.speed, 0.0);
  return d > 0.0 && speed * speed <= 2.0 * b * d;
}

SignalGate::SignalGate(std::unique_ptr<Planner> inner, const world::Intersection& intersection,
                       const world::SignalPlan& plan, const SignalGateOptions& options)
    : inner_(std::move(inner)), intersection_(intersection), plan_(plan), options_(options) {}

PlanResult SignalGate::Plan(const PlanningSnapshot& snapshot) {
  const world::SignalState state = plan_.StateAt(snapshot.t);
  const Path& path = intersection_.nominal_path();
  const double s = station_.Update(path, snapshot.ego.position);
  const double v = std::max(snapshot.ego.speed, 0.0);
  const double line = intersection_.ego_stop_line_s() - options_.stop_line_margin_m;
  const bool before_line = s < intersection_.ego_stop_line_s();

  // the ego's own rule: the yellow decision once, the stop on red
  if (state.phase == world::SignalPhase::kGreen) {
    yellow_decided_ = false;
    stop_ = false;
  } else if (before_line) {
    if (!yellow_decided_) {
      yellow_decided_ = true;
      stop_ = v * v <= 2.0 * options_.comfort_decel_mps2 * std::max(line - s, 0.0);
    }
    if (state.phase == world::SignalPhase::kRed) stop_ = true;
  } else {
    stop_ = false;  // past its line: it clears
  }

  // the oncoming vehicles that will stop at their line are no threat (none on green)
  PlanResult result;
  if (state.phase == world::SignalPhase::kGreen) {
    result = inner_->Plan(snapshot);
  } else {
    PlanningSnapshot view = snapshot;
    const auto& lanes = intersection_.oncoming_lanes();
    std::erase_if(view.vehicles, [&](const OncomingObservation& o) {
      return WillStopAtSignal(o, lanes[o.lane], state, options_.oncoming_stop_decel_mps2);
    });
    result = inner_->Plan(view);
  }
  if (!(before_line && stop_)) return result;

  // the stop at the stop line replaces the wrapped planner's plan
  const PathSpeedLimits limits{options_.approach_speed_mps, 2.5, options_.accel_mps2,
                               options_.comfort_decel_mps2};
  PlanResult stop;
  stop.decision = PlanDecision::kYield;
  stop.trajectory =
      FastestAlongPath(path, s, v, limits, snapshot.t, options_.horizon_s, std::max(line, s));
  stop.message = "signal " + std::string(world::PhaseName(state.phase)) +
                 ": stop at the stop line (" + result.message + ")";
  stop.step_times = std::move(result.step_times);
  return stop;
}

}  // namespace turnlab::planner
