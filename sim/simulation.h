// The simulation loop (docs/architecture.md, "One run"): fixed 100 Hz physics, 10 Hz planning
// through the Planner interface, the recorder. It reads as a table of contents; the side
// effects live in the physics step (Bullet), the controls, and the recorder.
#pragma once

#include <functional>
#include <memory>
#include <string>

#include "planner/planner.h"
#include "sim/planner_registry.h"
#include "sim/run_log.h"
#include "sim/scenario.h"
#include "world/intersection.h"
#include "world/traffic.h"

namespace turnlab::sim {

/// The intersection of a scenario, swept with its ego's footprint.
world::Intersection MakeIntersection(const Scenario& scenario);

/// The oncoming traffic of a run at t = 0 on `intersection` (which must outlive it), drawn from
/// the scenario's seed: the same vehicles for every planner and for the SUMO peer
/// (peer/sumo_export.h).
world::Traffic MakeTraffic(const Scenario& scenario, const world::Intersection& intersection);

/// Makes the planner of a run, given the run's intersection.
using PlannerFactory = std::function<std::unique_ptr<planner::Planner>(const world::Intersection&)>;

/// Runs `scenario` (validated) with its planner (scenario.planner.name, or the one `factory`
/// makes) to completion, collision, timeout or error. Never throws for a failure inside the run:
/// the log then has status kError, the message, and everything recorded up to the failure.
RunLog RunScenario(const Scenario& scenario, const PlannerFactory& factory = nullptr);

}  // namespace turnlab::sim
