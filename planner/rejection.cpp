#include "planner/rejection.h"

#include "common/format.h"

namespace turnlab::planner {

std::string_view ToString(PlanStep s) {
  switch (s) {
    case PlanStep::kNone:
      return "none";
    case PlanStep::kConflictPoints:
      return "conflict_points";
    case PlanStep::kTimeBounds:
      return "time_bounds";
    case PlanStep::kPath:
      return "path";
    case PlanStep::kSpeed:
      return "speed";
    case PlanStep::kExitSpeed:
      return "exit_speed";
    case PlanStep::kOrder:
      return "order";
    case PlanStep::kDrivability:
      return "drivability";
    case PlanStep::kTtc:
      return "ttc";
  }
  return "none";
}

std::string Rejection::Message() const {
  const auto g3 = [](double x) { return FormatG(x, 3); };
  switch (reason) {
    case RejectReason::kNone:
      return "";
    case RejectReason::kNoConflictPoint:
      return "no conflict point";
    case RejectReason::kTfNotBelowTp:
      return "T_f " + g3(a) + " s >= T_p " + g3(b) + " s";
    case RejectReason::kWindowEmpty:
      return "T_lo " + g3(a) + " s >= T_hi " + g3(b) + " s";
    case RejectReason::kPathFailed:
      return "path: " + detail;
    case RejectReason::kSpeedFailed:
      return "speed: " + detail;
    case RejectReason::kExitSpeedFailed:
      return "exit speed: " + detail;
    case RejectReason::kPetToObstacle:
      return "PET to obstacle " + std::to_string(vehicle) + ": ego enters lane " +
             std::to_string(lane) + " at " + g3(a) + " s, it clears at " + g3(b) + " s";
    case RejectReason::kPetToLaterVehicle:
      return "PET to later vehicle " + std::to_string(vehicle) + ": ego leaves lane " +
             std::to_string(lane) + " at " + g3(a) + " s, it arrives at " + g3(b) + " s";
    case RejectReason::kNotDrivable:
      return "drivability: " + detail;
    case RejectReason::kTtcBelowMin:
      return "TTC " + g3(a) + " s to vehicle " + std::to_string(vehicle) + " at " + g3(b) + " s";
    case RejectReason::kNoFeasibleProfile:
      return "no feasible speed profile";
  }
  return "";
}

}  // namespace turnlab::planner
