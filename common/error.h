// The one way turnlab's libraries report a failure: an exception of one of two classes.
//
// - InputError: input a user must fix (a scenario, study, model, CSV or run-folder file, a flag).
//   Its message names where: "FILE:LINE: field: what was expected". The command line exits 2.
// - Any other exception (RunError for turnlab's own): a failure inside a run or a command that
//   the input did not cause (a solver, a write, a child process). The command line exits 1.
//
// Expected outcomes are not failures and are returned as data, with enums for their kinds
// (planner::PlanDecision, sim::RunStatus, planner::SpeedStatus); validation of an option struct
// returns its list of messages (ValidateFields, empty when valid), which a loader turns into an
// InputError at the file's line. Programmer invariants are asserts or std::logic_error.
#pragma once

#include <stdexcept>

namespace turnlab {

/// Bad input; what() names the file, line and field (exit status 2).
class InputError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A failure inside a run or command that is not the input's fault (exit status 1).
class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace turnlab
