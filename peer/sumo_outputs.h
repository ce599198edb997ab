// SUMO's outputs of a peer run read back as a turnlab run log (docs/sumo.md), so that turnlab's
// metrics (eval/metrics.h) score SUMO's left-turner and logs/outputs.h writes its run folder.
//
// FCD positions are front-bumper centres with a navigational angle (degrees, 0 north,
// clockwise); the log holds turnlab's conventions: the ego's rear axle and yaw counter-clockwise
// from +x, an oncoming vehicle's footprint centre and its front-bumper station on its lane.
#pragma once

#include <string>
#include <string_view>

#include "sim/run_log.h"
#include "sim/scenario.h"

namespace turnlab::peer {

/// The name a peer run's log carries as its planner.
inline constexpr std::string_view kSumoPeerName = "sumo";

/// The run log of `scenario` from SUMO's FCD output (every step, with accelerations) and its
/// collision output: the ego at every step, the oncoming vehicles at the scenario's recording
/// instants, up to where `turnlab run` would end: when the ego's rear axle crosses the exit line
/// D (status completed, the travel time), or simulation.run_out_m past D along the nominal
/// path, at the ego's first collision (status collision), else at SUMO's end (timeout). The
/// drivers are the oncoming vehicles SUMO inserted by then, with their turnlab traits and no
/// decision (SUMO's drivers keep their priority). Throws RunError naming `fcd_source` when the
/// FCD is not XML or holds no ego.
sim::RunLog ReadSumoRun(const sim::Scenario& scenario, std::string_view fcd_xml,
                        std::string_view collisions_xml, const std::string& fcd_source);

/// The least PET [s] SUMO's SSM device logged for the ego (ssm.xml), NaN when it logged none.
/// Throws RunError naming `source` when the text is not XML.
double SsmMinPet(std::string_view ssm_xml, const std::string& source);

}  // namespace turnlab::peer
