// Angle helpers. All angles in radians, counter-clockwise positive.
#pragma once

#include <cmath>
#include <numbers>

namespace turnlab {

constexpr double kPi = std::numbers::pi;

constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

/// The angle equivalent to `a` in (-pi, pi].
inline double WrapAngle(double a) {
  if (a > -kPi && a <= kPi) return a;  // the common case, without a division
  a = std::remainder(a, 2.0 * kPi);    // in [-pi, pi]
  return a <= -kPi ? a + 2.0 * kPi : a;
}

/// Signed smallest rotation from `from` to `to`, in (-pi, pi].
inline double AngleDiff(double to, double from) { return WrapAngle(to - from); }

}  // namespace turnlab
