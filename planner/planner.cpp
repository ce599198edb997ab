#include "planner/planner.h"

namespace turnlab::planner {

std::string_view ToString(PlanDecision d) { return d == PlanDecision::kGo ? "go" : "yield"; }

}  // namespace turnlab::planner
