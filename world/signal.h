// A fixed-time two-phase signal (docs/design.md, "Signals"). Phase A serves the north-south
// road, on which the ego approaches and the oncoming traffic comes; phase B serves the
// east-west road. One cycle of `cycle_s`, starting at t = offset_s:
//
//   [0, green)                    A green  (permitted left turns against the oncoming stream)
//   [green, green + yellow)       A yellow
//   [.. + all_red)                all red
//   [green + yellow + all_red, cycle)   A red: phase B's green, yellow and all-red
//
// Phase B mirrors A's yellow and all-red: B is green on [green + yellow + all_red,
// cycle - yellow - all_red), yellow for yellow_s, then all red until the cycle ends.
//
// Off by default: a scenario without a `signal:` section has no signal and every approach is
// always green, as before.
#pragma once

#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "common/fields.h"

namespace turnlab::world {

enum class SignalPhase { kGreen, kYellow, kRed };

/// "green", "yellow", "red".
std::string_view PhaseName(SignalPhase phase);

/// The signal of the north-south approaches at one instant, as a V2I message would give it.
struct SignalState {
  SignalPhase phase = SignalPhase::kGreen;
  double time_in_phase_s = 0.0;                                       // [s] since this phase began
  double time_to_change_s = std::numeric_limits<double>::infinity();  // [s] until it ends
  /// Time to the start of the next green [s]; 0 while green.
  double time_to_green_s = 0.0;
  /// Both roads red: A's all-red after its yellow, or B's at the end of the cycle.
  bool all_red = false;
};

struct SignalPlan {
  bool enabled = false;
  double cycle_s = 90.0;   // [s] whole cycle, both phases
  double green_s = 38.0;   // [s] phase A green
  double yellow_s = 5.0;   // [s] phase A yellow
  double all_red_s = 2.0;  // [s] all red after phase A's yellow
  double offset_s = 0.0;   // [s] time at which phase A's green starts (mod cycle)

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"enabled", "", "run a fixed-time two-phase signal (off: always green)"}, enabled);
    v(FieldInfo{"cycle_s", "s", "cycle length, both phases", Range::Closed(10.0, 300.0)}, cycle_s);
    v(FieldInfo{"green_s", "s", "green of the ego's and the oncoming approaches",
                Range::Closed(1.0, 300.0)},
      green_s);
    v(FieldInfo{"yellow_s", "s", "yellow after that green", Range::Closed(0.0, 10.0)}, yellow_s);
    v(FieldInfo{"all_red_s", "s", "all red after that yellow", Range::Closed(0.0, 10.0)},
      all_red_s);
    v(FieldInfo{"offset_s", "s", "time of the first start of that green (modulo the cycle)",
                Range::Closed(0.0, 300.0)},
      offset_s);
  }
  /// Cross-field rules: green + yellow + all_red within the cycle, offset below the cycle.
  std::vector<std::string> Validate() const;

  /// State of the north-south approaches at time t [s] (always green when disabled).
  SignalState StateAt(double t) const;
  /// State of the east-west approaches (phase B) at time t [s]; always red when disabled.
  SignalState CrossStateAt(double t) const;
  /// Time into the cycle at t, in [0, cycle_s).
  double CycleTime(double t) const;
};

}  // namespace turnlab::world
