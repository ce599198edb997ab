// Permitted left turns at a fixed-time signal (docs/design.md, "Signals"): a planner wrapped in
// a SignalGate knows the phase of the ego's approach and its remaining time (as a V2I message
// gives them) and obeys three rules, the same for every planner (ICMP, PF, gap acceptance, a
// plug-in):
//
// - on green the wrapped planner plans as without a signal: it may pass the stop line and wait
//   at its hold point inside the box, before its first conflict zone;
// - on yellow and red the oncoming vehicles that will stop at their stop line (front bumper
//   before it and v^2 <= 2 b d, b = oncoming_stop_decel_mps2, the drivers' own yellow rule) are
//   left out of the snapshot the wrapped planner sees: an ego waiting in the box clears once
//   no oncoming vehicle will still enter the conflict zones, and waits while one will;
// - an ego whose front bumper is before its stop line stops there on yellow when it
//   comfortably can (v^2 <= 2 a_comf d, decided once at its first yellow cycle and kept), and
//   always on red: it never passes the stop line on red.
//
// The wrapped planner is called every cycle (its state stays current); while the ego must stop
// its plan is replaced by the stop at the line. Stations are those of the nominal path of the
// ego's reference point; the stop line's station is Intersection::ego_stop_line_s().
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "common/fields.h"
#include "planner/planner.h"
#include "planner/station_tracker.h"
#include "world/intersection.h"
#include "world/signal.h"

namespace turnlab::planner {

struct SignalGateOptions {
  double comfort_decel_mps2 = 2.0;        // [m/s^2] the ego stops on yellow if this suffices
  double oncoming_stop_decel_mps2 = 1.5;  // [m/s^2] b: an oncoming vehicle that can stop with it
  double stop_line_margin_m = 1.0;        // [m] the ego's front stops this short of its line
  double approach_speed_mps = 10.0;       // [m/s] speed limit of the stop plan
  double accel_mps2 = 1.5;                // [m/s^2] acceleration of the stop plan
  double horizon_s = 10.0;                // [s] length of the stop plan

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"comfort_decel_mps2", "m/s^2",
                "the ego stops at its line on yellow when this deceleration suffices",
                Range{0.0, 10.0, true, false}},
      comfort_decel_mps2);
    v(FieldInfo{"oncoming_stop_decel_mps2", "m/s^2",
                "an oncoming vehicle able to stop at its line with this will stop on yellow/red",
                Range{0.0, 10.0, true, false}},
      oncoming_stop_decel_mps2);
    v(FieldInfo{"stop_line_margin_m", "m", "the ego's front bumper stops this short of its line",
                Range::Closed(0.0, 5.0)},
      stop_line_margin_m);
    v(FieldInfo{"approach_speed_mps", "m/s", "speed limit of the stop plan",
                Range{0.0, 30.0, true, false}},
      approach_speed_mps);
    v(FieldInfo{"accel_mps2", "m/s^2", "acceleration of the stop plan",
                Range{0.0, 10.0, true, false}},
      accel_mps2);
    v(FieldInfo{"horizon_s", "s", "length of the stop plan", Range::Closed(1.0, 60.0)}, horizon_s);
  }
};

/// True when oncoming vehicle `v` will stop at its stop line at signal state `state`: not
/// green, its front bumper before the line, and v^2 <= 2 b d (d to the line, b as given).
bool WillStopAtSignal(const OncomingObservation& v, const world::OncomingLane& lane,
                      const world::SignalState& state, double b);

class SignalGate : public Planner {
 public:
  /// Wraps `inner`; `intersection` must outlive the gate. `plan` must be enabled.
  SignalGate(std::unique_ptr<Planner> inner, const world::Intersection& intersection,
             const world::SignalPlan& plan, const SignalGateOptions& options);

  std::string_view name() const override { return inner_->name(); }
  PlanResult Plan(const PlanningSnapshot& snapshot) override;

 private:
  std::unique_ptr<Planner> inner_;
  const world::Intersection& intersection_;
  world::SignalPlan plan_;
  SignalGateOptions options_;
  StationTracker station_;
  bool yellow_decided_ = false;  // the yellow decision of this yellow is taken
  bool stop_ = false;            // the ego stops at its stop line
};

}  // namespace turnlab::planner
