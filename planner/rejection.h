// Why a planning attempt was rejected, as data: the step that rejected it, the reason, the
// vehicle and lane concerned and the numbers compared. Message() is the one text of it (the
// "reason" of plans.jsonl).
#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <string_view>

namespace turnlab::planner {

/// The step of a planning cycle (the ICMP's steps, docs/design.md "ICMP planner").
enum class PlanStep {
  kNone,
  kConflictPoints,  // step 3: conflict points ahead of the ego
  kTimeBounds,      // steps 2 and 4: T_f against T_p before any path
  kPath,            // step 5: the Bezier path through P_c
  kSpeed,           // step 6: the speed profile to P_c
  kExitSpeed,       // step 6: the profile from P_c to D
  kOrder,           // step 2: obstacles first, later vehicles after, by t_PET
  kDrivability,     // step 8
  kTtc,             // step 9
};
std::string_view ToString(PlanStep s);

enum class RejectReason {
  kNone,
  kNoConflictPoint,    // no conflict point ahead of the ego
  kTfNotBelowTp,       // a = T_f, b = T_p [s]
  kWindowEmpty,        // a = T_lo, b = T_hi [s]
  kPathFailed,         // detail: the path planner's status and message
  kSpeedFailed,        // detail: the violated constraint and message
  kExitSpeedFailed,    // detail: message
  kPetToObstacle,      // a = ego enters the lane, b = the obstacle clears it [s from t_0]
  kPetToLaterVehicle,  // a = ego leaves the lane, b = the vehicle arrives [s from t_0]
  kNotDrivable,        // detail: the checker's message
  kTtcBelowMin,        // a = TTC [s], b = when [s from t_0]
  kNoFeasibleProfile,  // every profile failed without a reason of its own
};

struct Rejection {
  PlanStep step = PlanStep::kNone;
  RejectReason reason = RejectReason::kNone;
  int vehicle = 0;                                      // id of the vehicle concerned (0: none)
  int lane = -1;                                        // its lane (-1: none)
  double a = std::numeric_limits<double>::quiet_NaN();  // the numbers of the reason
  double b = std::numeric_limits<double>::quiet_NaN();
  std::string detail;  // the message of a sub-solver, where one rejected

  bool rejected() const { return reason != RejectReason::kNone; }
  /// "T_f 4.2 s >= T_p 3.9 s", "PET to obstacle 7: ego enters lane 1 at 2.3 s, it clears at
  /// 2.8 s", ...; "" when nothing was rejected.
  std::string Message() const;
};

}  // namespace turnlab::planner
