#include "world/signal.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace turnlab::world {

std::string_view PhaseName(SignalPhase phase) {
  switch (phase) {
    case SignalPhase::kGreen:
      return "green";
    case SignalPhase::kYellow:
      return "yellow";
    case SignalPhase::kRed:
      return "red";
  }
  return "green";
}

std::vector<std::string> SignalPlan::Validate() const {
  std::vector<std::string> errors;
  if (green_s + yellow_s + all_red_s > cycle_s) {
    errors.push_back("cycle_s: expected at least green_s + yellow_s + all_red_s");
  }
  if (offset_s >= cycle_s) errors.push_back("offset_s: expected less than cycle_s");
  return errors;
}

double SignalPlan::CycleTime(double t) const {
  const double tau = std::fmod(t - offset_s, cycle_s);
  return tau < 0.0 ? tau + cycle_s : tau;
}

SignalState SignalPlan::StateAt(double t) const {
  SignalState s;
  if (!enabled) return s;
  const double tau = CycleTime(t);
  const double yellow_start = green_s, red_start = green_s + yellow_s;
  if (tau < yellow_start) {
    s.phase = SignalPhase::kGreen;
    s.time_in_phase_s = tau;
    s.time_to_change_s = yellow_start - tau;
    s.time_to_green_s = 0.0;
  } else if (tau < red_start) {
    s.phase = SignalPhase::kYellow;
    s.time_in_phase_s = tau - yellow_start;
    s.time_to_change_s = red_start - tau;
    s.time_to_green_s = cycle_s - tau;
  } else {  // all red, then phase B: red for the north-south road until the cycle ends
    s.phase = SignalPhase::kRed;
    s.time_in_phase_s = tau - red_start;
    s.time_to_change_s = cycle_s - tau;
    s.time_to_green_s = cycle_s - tau;
    s.all_red = tau < red_start + all_red_s || tau >= cycle_s - all_red_s;
  }
  return s;
}

SignalState SignalPlan::CrossStateAt(double t) const {
  SignalState s;
  s.phase = SignalPhase::kRed;
  if (!enabled) {
    s.time_to_green_s = std::numeric_limits<double>::infinity();
    return s;
  }
  const double tau = CycleTime(t);
  const double green_start = green_s + yellow_s + all_red_s;
  const double yellow_start = std::max(green_start, cycle_s - yellow_s - all_red_s);
  const double red_start = std::max(green_start, cycle_s - all_red_s);
  const double to_green = tau < green_start ? green_start - tau : cycle_s - tau + green_start;
  if (tau >= green_start && tau < yellow_start) {
    s.phase = SignalPhase::kGreen;
    s.time_in_phase_s = tau - green_start;
    s.time_to_change_s = yellow_start - tau;
    s.time_to_green_s = 0.0;
  } else if (tau >= yellow_start && tau < red_start) {
    s.phase = SignalPhase::kYellow;
    s.time_in_phase_s = tau - yellow_start;
    s.time_to_change_s = red_start - tau;
    s.time_to_green_s = to_green;
  } else {  // B's all red, then A's green, yellow and all red
    s.time_in_phase_s = tau >= red_start ? tau - red_start : tau + cycle_s - red_start;
    s.time_to_change_s = to_green;
    s.time_to_green_s = to_green;
    s.all_red = tau >= red_start || (tau >= green_s + yellow_s && tau < green_start);
  }
  return s;
}

}  // namespace turnlab::world
