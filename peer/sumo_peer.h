// SUMO as a peer of the planners (docs/sumo.md): a scenario exported (peer/sumo_export.h),
// built by netconvert, simulated by Debian's sumo with its SSM and FCD devices, and read back
// as a run log (peer/sumo_outputs.h). The two child processes are this module's side effects:
// each is spawned with an argument vector (no shell) and a time limit.
#pragma once

#include <filesystem>
#include <string>

#include "sim/run_log.h"
#include "sim/scenario.h"

namespace turnlab::peer {

struct SumoOptions {
  std::string sumo = "sumo";              // program name (looked up on the PATH) or path
  std::string netconvert = "netconvert";  // likewise
  double time_limit_s = 600.0;            // [s] wall time allowed to each child process
  // SUMO cannot stop when its ego is done: it first runs this long (plus a signal cycle), and
  // twice as long again until the ego has finished or duration_s is reached
  double first_horizon_s = 30.0;  // [s] of simulated time
};

/// The program `tool` (a path when it holds a '/', else looked up on the PATH). Throws
/// InputError (exit 2) naming `flag` and what to install when it is missing or not executable.
std::string FindTool(const std::string& tool, const std::string& flag);

/// Exports `scenario` into `work_dir` (created), builds its network with netconvert and runs
/// sumo on it with a step of simulation.physics_dt_s (up to duration_s, in doubling horizons:
/// the same seed gives the same first seconds, so the log is that of one run to duration_s
/// ended where turnlab's run would end); every input and output
/// stays in `work_dir`. Returns SUMO's run as a log (peer/sumo_outputs.h). Throws InputError for
/// a missing tool or a scenario SUMO cannot represent (exit 2), RunError with the tail of the
/// child's output when netconvert or sumo fails or overruns its time limit (exit 1).
sim::RunLog RunSumoPeer(const sim::Scenario& scenario, const SumoOptions& options,
                        const std::filesystem::path& work_dir);

}  // namespace turnlab::peer
