// A scenario as SUMO input (docs/sumo.md): the plain-XML network that netconvert builds into
// net.xml (nodes, edges, connections, the signal's tlLogic), and the routes that insert the
// oncoming population of turnlab's run (world/traffic.h) and SUMO's own left-turner at the ego's
// start.
//
// Frame: SUMO's x, y are turnlab's world frame (netconvert runs with its offset normalisation
// off). Edge ids name the leg and direction: S_in (the ego's approach, northbound), N_in (the
// oncoming approach), W_out (the ego's exit, westbound), and S_out, N_out, E_in, E_out, W_in.
// SUMO counts lanes from the outside (index 0 is the rightmost); turnlab from the median, so
// turnlab lane k of an edge with n lanes is SUMO lane n - 1 - k.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "sim/scenario.h"

namespace turnlab::peer {

/// One vehicle of the routes file: where and when SUMO inserts it.
struct SumoDeparture {
  std::string id;            // "ego", or the turnlab track id of an oncoming vehicle
  std::string edge;          // the route's first edge: N_in (or S_out for one past the box)
  int lane = 0;              // turnlab lane (0 = next to the median)
  double depart_s = 0.0;     // [s] insertion time
  double pos_m = 0.0;        // [m] front bumper along the first edge
  double speed_mps = 0.0;    // [m/s] insertion speed
  double max_speed_mps = 0;  // [m/s] desired speed (the IDM v0 of its vType)
  double length_m = 0.0;     // [m]
  double width_m = 0.0;      // [m]
  bool on_road = false;      // on the road at t = 0: inserted without SUMO's insertion checks
};

/// The SUMO input files of a scenario, as text, and what they insert.
struct SumoExport {
  std::string nodes;        // net.nod.xml
  std::string edges;        // net.edg.xml
  std::string connections;  // net.con.xml
  std::string tls;          // net.tll.xml (empty when the signal is off)
  std::string routes;       // routes.rou.xml
  std::string additional;   // signal.add.xml: records the signal's switches (empty when off)
  std::vector<SumoDeparture> departures;  // the ego first, then the oncoming vehicles by id
};

/// Writes `scenario` (validated) as SUMO input. Throws sim::ScenarioError naming the scenario
/// file and the field when SUMO cannot represent it (e.g. a listed vehicle inside the box at
/// t = 0, fewer exit lanes than oncoming lanes).
SumoExport ExportScenario(const sim::Scenario& scenario);

/// The vehicles of a routes file (as ExportScenario writes it for `intersection`), in file
/// order, with their vType's sizes and speeds and turnlab's lane indices. Throws InputError
/// naming `source` for text that is not such a file.
std::vector<SumoDeparture> ParseRoutes(std::string_view xml, const std::string& source,
                                       const world::IntersectionParams& intersection);

/// SUMO's lane index of turnlab lane `lane` on an edge of `lanes` lanes.
inline int SumoLane(int lane, int lanes) { return lanes - 1 - lane; }

}  // namespace turnlab::peer
