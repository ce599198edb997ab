#include "sim/scenario.h"

#include <cmath>

namespace turnlab::sim {

std::vector<std::string> Scenario::Validate() const {
  std::vector<std::string> errors;
  // fields of every section except the traffic, whose own Validate knows its vectors
  Scenario copy = *this;
  FieldValidator v;
  v(FieldInfo{"name", ""}, copy.name);
  v(FieldInfo{"seed", "", "", Range::Closed(0, 2147483647)}, copy.seed);
  v(FieldInfo{"duration_s", "s", "", Range::Closed(1.0, 3600.0)}, copy.duration_s);
  v.Section("ego", "", copy.ego);
  v.Section("planner", "", copy.planner);
  v.Section("simulation", "", copy.simulation);
  errors = v.errors();
  for (const auto& e : intersection.Validate()) errors.push_back("intersection." + e);
  for (const auto& e : traffic.Validate(intersection.oncoming_lanes)) {
    errors.push_back("traffic." + e);
  }
  const double ratio = simulation.planning_dt_s / simulation.physics_dt_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9) {
    errors.push_back("simulation.planning_dt_s: expected a whole multiple of physics_dt_s");
  }
  const double rec = simulation.record_dt_s / simulation.physics_dt_s;
  if (std::abs(rec - std::round(rec)) > 1e-9) {
    errors.push_back("simulation.record_dt_s: expected a whole multiple of physics_dt_s");
  }
  if (ego.distance_to_stop_line_m > intersection.approach_length_m - ego.vehicle.length_m) {
    errors.push_back(
        "ego.distance_to_stop_line_m: expected at most the approach length less "
        "the car length");
  }
  return errors;
}

}  // namespace turnlab::sim
