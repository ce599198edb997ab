// The interface every left-turn planner implements, and the plan it returns each cycle (10 Hz).
// A planner sees a snapshot of all vehicles (states perfectly known, paper §3.1), never the
// simulator's driver model.
#pragma once

#include <algorithm>
#include <string>
#include <string_view>
#include <vector>

#include "common/trajectory.h"
#include "common/vehicle_state.h"
#include "planner/rejection.h"
#include "vehicles/vehicle_params.h"
#include "world/intersection.h"

namespace turnlab::planner {

/// An oncoming vehicle as observed at the planning instant.
struct OncomingObservation {
  int id = 0;
  int lane = 0;        // oncoming lane index
  double s = 0.0;      // [m] front-bumper station along its lane
  VehicleState state;  // position = footprint centre
  VehicleBox box;
};

struct PlanningSnapshot {
  double t = 0.0;                             // [s] planning instant t_0
  VehicleState ego;                           // rear-axle reference point
  std::vector<OncomingObservation> vehicles;  // active oncoming vehicles
};

enum class PlanDecision { kGo, kYield };
std::string_view ToString(PlanDecision d);

/// One cooperation candidate tried in a cycle (ICMP logs every field; simpler planners fill
/// what applies).
struct CandidateRecord {
  int vehicle_id = 0;
  int lane = 0;
  bool feasible = false;
  double t_p = 0.0;  // [s] cooperation time range, eqs. 4-5
  double t_f = 0.0;  // [s] lower bound on T_e
  double t_e = 0.0;  // [s] chosen arrival at the conflict point
  double a_c = 0.0;  // [m/s^2] cooperative acceleration of the chosen plan, eq. 3
  std::vector<Vec2> conflict_points;
  Rejection rejection;  // why it failed: step, reason, vehicle, numbers (none when feasible)
  std::string reason;   // rejection.Message(), or empty
};

/// Wall time of one step of a planning cycle (the ICMP's steps; simpler planners leave them out).
struct StepTime {
  std::string_view step;  // "observe", "paths", ... (a name with static storage)
  double ms = 0.0;        // [ms]
};

struct PlanResult {
  PlanDecision decision = PlanDecision::kYield;
  Trajectory trajectory;               // from t_0, absolute times
  int cooperating_vehicle = 0;         // id of the vehicle predicted to yield (0: none)
  std::vector<int> also_yielding;      // ids of other vehicles predicted to yield in the same plan
  std::vector<int> predicted_preempt;  // ids predicted to go first
  std::vector<CandidateRecord> candidates;
  bool rolling_mismatch = false;     // a cooperating vehicle did not react as predicted
  double solve_time_ms = 0.0;        // [ms] wall time of this cycle (filled by the caller)
  std::vector<StepTime> step_times;  // [ms] per step of the cycle, in the order they ran
  std::string message;

  /// The plan counts on vehicle `id` to yield: the cooperating vehicle or one also yielding.
  bool PredictsYield(int id) const {
    return id != 0 &&
           (id == cooperating_vehicle ||
            std::find(also_yielding.begin(), also_yielding.end(), id) != also_yielding.end());
  }
};

class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const = 0;
  /// Plans one cycle from `snapshot`. May keep state across cycles (hold rules, last plan).
  virtual PlanResult Plan(const PlanningSnapshot& snapshot) = 0;
};

}  // namespace turnlab::planner
