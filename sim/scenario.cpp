#include "sim/scenario.h"

#include <algorithm>
#include <cmath>

#include "common/file_name.h"

namespace turnlab::sim {

std::vector<std::string> Scenario::Validate() const {
  // every field once (Scenario::VisitFields), then the sections' cross-field rules, whose
  // messages repeat their own field errors: keep each message once, in order
  std::vector<std::string> errors = ValidateFields(*this);
  auto add = [&errors](std::string e) {
    if (std::find(errors.begin(), errors.end(), e) == errors.end()) errors.push_back(std::move(e));
  };
  if (!IsPlainFileName(name)) {  // the run folder's default name: never outside out/
    add("name = \"" + name + "\": expected " + std::string(kPlainFileNameRule));
  }
  for (const auto& e : intersection.Validate()) add("intersection." + e);
  for (const auto& e : traffic.Validate(intersection.oncoming_lanes)) add("traffic." + e);
  for (const auto& e : signal.Validate()) add("signal." + e);
  // the rules the ego and the planners check before a run, so that a valid scenario runs
  for (const auto& e : ego.vehicle.Validate()) add("ego.vehicle." + e);
  for (const auto& e : planner.icmp.path.Validate()) add("planner.icmp.path." + e);
  for (const auto& e : planner.icmp.drivability.Validate()) add("planner.icmp.drivability." + e);
  for (const auto& e : planner.icmp.speed.Validate()) add("planner.icmp.speed." + e);
  for (const auto& e : planner.pf.Validate()) add("planner.pf." + e);
  const double ratio = simulation.planning_dt_s / simulation.physics_dt_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9) {
    add("simulation.planning_dt_s: expected a whole multiple of physics_dt_s");
  }
  const double rec = simulation.record_dt_s / simulation.physics_dt_s;
  if (std::abs(rec - std::round(rec)) > 1e-9) {
    add("simulation.record_dt_s: expected a whole multiple of physics_dt_s");
  }
  // the run-out stays on the exit leg: it continues exit_length_m - crosswalk_width_m past D
  constexpr double kRunOutMargin = 5.0;  // [m] of exit leg left beyond the run-out's end
  if (simulation.run_out_m > 0.0 &&
      simulation.run_out_m + kRunOutMargin >
          intersection.exit_length_m - intersection.crosswalk_width_m) {
    add("simulation.run_out_m: expected at most intersection.exit_length_m - "
        "intersection.crosswalk_width_m - 5 m (the exit leg past the exit line D)");
  }
  if (ego.distance_to_stop_line_m > intersection.approach_length_m - ego.vehicle.length_m) {
    errors.push_back(
        "ego.distance_to_stop_line_m: expected at most the approach length less "
        "the car length");
  }
  return errors;
}

}  // namespace turnlab::sim
