#include "planner/cooperation.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace turnlab::planner {
namespace {

[[noreturn]] void Reject(const char* function, const char* name, double value,
                         const char* expected) {
  std::ostringstream os;
  os.precision(17);
  os << function << ": " << name << " = " << value << ", expected " << expected;
  throw std::invalid_argument(os.str());
}

void CheckDistance(const char* function, double d) {
  if (!(std::isfinite(d) && d > 0.0)) Reject(function, "d", d, "a finite number > 0 [m]");
}

void CheckSpeed(const char* function, double v_s) {
  if (!(std::isfinite(v_s) && v_s >= 0.0)) {
    Reject(function, "v_s", v_s, "a finite number >= 0 [m/s]");
  }
}

}  // namespace

double CooperativeAcceleration(double d, double v_s, double t_l) {
  constexpr const char* kFn = "CooperativeAcceleration";
  CheckDistance(kFn, d);
  CheckSpeed(kFn, v_s);
  if (!(std::isfinite(t_l) && t_l > 0.0)) Reject(kFn, "t_l", t_l, "a finite number > 0 [s]");
  // eq. 3
  return 2.0 * (d - v_s * t_l) / (t_l * t_l);
}

double CooperationTimeRange(double d, double v_s, double h, double no_root_value) {
  constexpr const char* kFn = "CooperationTimeRange";
  CheckDistance(kFn, d);
  CheckSpeed(kFn, v_s);
  if (!std::isfinite(h)) Reject(kFn, "h", h, "a finite number [m/s^2]");
  if (!(no_root_value > 0.0)) {
    Reject(kFn, "no_root_value", no_root_value, "a number > 0 (or +infinity) [s]");
  }
  // eqs. 4-5: first root of v_s T + h T^2 / 2 = d, written without the cancellation of
  // (-v_s + sqrt(disc)) / h
  const double disc = v_s * v_s + 2.0 * h * d;
  if (disc < 0.0) return no_root_value;  // stops before P_c
  const double denom = v_s + std::sqrt(disc);
  if (!(denom > 0.0)) return no_root_value;  // v_s = 0 and h = 0: never moves
  return 2.0 * d / denom;
}

double PhysicalCooperativeAcceleration(double d, double v_s, double t_l) {
  constexpr const char* kFn = "PhysicalCooperativeAcceleration";
  CheckDistance(kFn, d);
  CheckSpeed(kFn, v_s);
  if (!(t_l > 0.0)) Reject(kFn, "t_l", t_l, "a number > 0 (or +infinity) [s]");
  // v_s T_l <= 2d: the eq. 3 motion still moves forward at T_l; else stop exactly at P_c
  if (std::isfinite(t_l) && v_s * t_l <= 2.0 * d) return 2.0 * (d - v_s * t_l) / (t_l * t_l);
  return v_s > 0.0 ? -(v_s * v_s) / (2.0 * d) : 0.0;
}

}  // namespace turnlab::planner
