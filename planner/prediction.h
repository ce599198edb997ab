// The prediction the ICMP checks use (docs/design.md, ICMP step 7): the cooperating
// vehicle decelerates at the constant threshold H from its current state until the ego has
// cleared its lane (the weakest yield consistent with claim 1), then drives on by the IDM; the
// others follow the IDM behind their leaders. The planner's own assumption, never the
// simulator's driver model.
#pragma once

#include <vector>

#include "common/vehicle_state.h"
#include "planner/planner.h"
#include "world/idm.h"
#include "world/intersection.h"

namespace turnlab::planner {

struct PredictedVehicle {
  int id = 0;
  int lane = 0;
  VehicleBox box;
  std::vector<double> s;  // [m] front-bumper station along the lane, every dt
  std::vector<double> v;  // [m/s]
};

struct TrafficPrediction {
  double t0 = 0.0;                         // [s] absolute time of sample 0
  double dt = 0.1;                         // [s]
  std::vector<PredictedVehicle> vehicles;  // in the order of the snapshot

  int steps() const { return vehicles.empty() ? 0 : static_cast<int>(vehicles[0].s.size()); }
  /// World state (footprint centre) of vehicle i at absolute time t (held past the horizon).
  VehicleState StateAt(const world::Intersection& x, int i, double t) const;
  /// First time [s, absolute] the front bumper of vehicle i reaches station `s`; +inf if never
  /// within the horizon; t0 if already past.
  double TimeAtStation(int i, double s) const;
};

/// Predicts every vehicle of `snapshot` over `horizon` [s] every dt. `yielding_id` (0 for none)
/// decelerates at `yield_accel` [m/s^2] (H) until `yield_until` [s, absolute], never below
/// standstill.
TrafficPrediction PredictTraffic(const PlanningSnapshot& snapshot, const world::IdmParams& idm,
                                 int yielding_id, double yield_accel, double yield_until,
                                 double horizon, double dt = 0.1);

/// PredictTraffic(snapshot, idm, yielding_id, ...) over `base`'s horizon and dt, from `base`, the
/// prediction of the same snapshot with no yielding vehicle: only the yielding vehicle and those
/// behind it in its lane are predicted again (a vehicle follows only its leader), so a planning
/// cycle predicts its traffic once and each cooperation candidate costs one lane. The numbers are
/// PredictTraffic's, bit for bit.
TrafficPrediction WithYielding(const TrafficPrediction& base, const PlanningSnapshot& snapshot,
                               const world::IdmParams& idm, int yielding_id, double yield_accel,
                               double yield_until);

}  // namespace turnlab::planner
