// Rejections as data (planner/rejection.h): every reason reads as the text plans.jsonl carries.
#include "planner/rejection.h"

#include <gtest/gtest.h>

namespace turnlab::planner {
namespace {

TEST(Rejection, EveryReasonHasItsMessage) {
  EXPECT_EQ(Rejection{}.Message(), "");
  EXPECT_FALSE(Rejection{}.rejected());
  EXPECT_EQ((Rejection{PlanStep::kConflictPoints, RejectReason::kNoConflictPoint}).Message(),
            "no conflict point");
  EXPECT_EQ(
      (Rejection{PlanStep::kTimeBounds, RejectReason::kTfNotBelowTp, 7, 1, 4.2, 3.91}).Message(),
      "T_f 4.2 s >= T_p 3.91 s");
  EXPECT_EQ(
      (Rejection{PlanStep::kTimeBounds, RejectReason::kWindowEmpty, 0, -1, 5.0, 4.75}).Message(),
      "T_lo 5 s >= T_hi 4.75 s");
  EXPECT_EQ(
      (Rejection{PlanStep::kPath, RejectReason::kPathFailed, 0, -1, 0, 0, "curvature_bound x"})
          .Message(),
      "path: curvature_bound x");
  EXPECT_EQ((Rejection{PlanStep::kOrder, RejectReason::kPetToObstacle, 7, 1, 2.345, 2.8}).Message(),
            "PET to obstacle 7: ego enters lane 1 at 2.35 s, it clears at 2.8 s");
  EXPECT_EQ(
      (Rejection{PlanStep::kOrder, RejectReason::kPetToLaterVehicle, 9, 2, 6.0, 6.5}).Message(),
      "PET to later vehicle 9: ego leaves lane 2 at 6 s, it arrives at 6.5 s");
  EXPECT_EQ((Rejection{PlanStep::kTtc, RejectReason::kTtcBelowMin, 4, -1, 1.23, 3.5}).Message(),
            "TTC 1.23 s to vehicle 4 at 3.5 s");
  EXPECT_EQ((Rejection{PlanStep::kSpeed, RejectReason::kNoFeasibleProfile}).Message(),
            "no feasible speed profile");
  EXPECT_EQ(ToString(PlanStep::kDrivability), "drivability");
}

}  // namespace
}  // namespace turnlab::planner
