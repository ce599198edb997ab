#include "vehicles/bullet_rollout.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "vehicles/bullet_world.h"
#include "vehicles/kinematic_bicycle.h"
#include "vehicles/tracking_controller.h"

namespace turnlab::vehicles {
namespace {

constexpr double kControlDt =
    0.01;  // [s] physics and control period (docs/design.md, "Conventions": 100 Hz)

struct RolloutSteps {
  long long total = 0;       // control steps
  long long per_record = 1;  // control steps between records
};

RolloutSteps CountSteps(double duration, double record_dt) {
  if (!(duration >= 0.0) || !std::isfinite(duration) || !(record_dt > 0.0)) {
    throw std::invalid_argument("Rollout: duration must be >= 0 and record_dt > 0");
  }
  RolloutSteps n;
  n.total = std::llround(duration / kControlDt);
  n.per_record = std::max(1LL, std::llround(record_dt / kControlDt));
  return n;
}

void CheckController(const ControllerParams& cp) {
  const auto errors = ValidateFields(cp, "controller.");
  if (!errors.empty()) throw std::invalid_argument("Rollout: invalid " + errors.front());
}

}  // namespace

std::vector<VehicleState> RolloutBullet(const VehicleParams& vp, const ControllerParams& cp,
                                        const VehicleState& start, const Trajectory& ref,
                                        double duration, double record_dt) {
  const RolloutSteps n = CountSteps(duration, record_dt);
  CheckController(cp);
  BulletWorld world(kControlDt, 2, start.t);
  RaycastVehicle& ego = world.AddEgo(vp, start);
  TrackingController controller(cp, vp);
  std::vector<VehicleState> out;
  out.reserve(static_cast<std::size_t>(n.total / n.per_record + 1));
  VehicleState s = ego.state();
  out.push_back(s);
  for (long long i = 1; i <= n.total; ++i) {
    ego.SetControls(controller.Compute(ref, s, kControlDt));
    world.Step();
    if (!ego.IsHealthy()) break;
    s = ego.state();
    if (i % n.per_record == 0) out.push_back(s);
  }
  return out;
}

std::vector<VehicleState> RolloutKinematic(const VehicleParams& vp, const ControllerParams& cp,
                                           const VehicleState& start, const Trajectory& ref,
                                           double duration, double record_dt) {
  const RolloutSteps n = CountSteps(duration, record_dt);
  CheckController(cp);
  TrackingController controller(cp, vp);
  std::vector<VehicleState> out;
  out.reserve(static_cast<std::size_t>(n.total / n.per_record + 1));
  VehicleState s = start;
  s.speed = std::max(0.0, s.speed);
  out.push_back(s);
  for (long long i = 1; i <= n.total; ++i) {
    s = StepKinematicBicycle(s, controller.Compute(ref, s, kControlDt), vp, kControlDt);
    s.t = start.t + i * kControlDt;  // no drift of the clock
    if (!IsFinite(s)) break;
    if (i % n.per_record == 0) out.push_back(s);
  }
  return out;
}

}  // namespace turnlab::vehicles
