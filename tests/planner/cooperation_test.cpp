#include "planner/cooperation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "common/random.h"

namespace turnlab::planner {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kM = 1e6;  // the paper's "large number" M

// The larger and smaller roots of v T + h T^2 / 2 = d by the textbook formula (h != 0), as the
// paper writes them: x_1 the smaller, x_2 the larger.
double SmallerRoot(double d, double v, double h) {
  const double r1 = (-v + std::sqrt(v * v + 2 * h * d)) / h;
  const double r2 = (-v - std::sqrt(v * v + 2 * h * d)) / h;
  return std::min(r1, r2);
}
double LargerRoot(double d, double v, double h) {
  const double r1 = (-v + std::sqrt(v * v + 2 * h * d)) / h;
  const double r2 = (-v - std::sqrt(v * v + 2 * h * d)) / h;
  return std::max(r1, r2);
}

// The message of the std::invalid_argument that f throws ("" if it throws none).
template <class F>
std::string InvalidArgumentMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Cooperation, CooperativeAccelerationMatchesEq3ByHand) {
  // 2 (50 - 10*4) / 4^2 = 20 / 16
  EXPECT_DOUBLE_EQ(CooperativeAcceleration(50.0, 10.0, 4.0), 1.25);
  // 2 (30 - 10*5) / 5^2 = -40 / 25
  EXPECT_DOUBLE_EQ(CooperativeAcceleration(30.0, 10.0, 5.0), -1.6);
  // standing vehicle: 2 * 20 / 2^2
  EXPECT_DOUBLE_EQ(CooperativeAcceleration(20.0, 0.0, 2.0), 10.0);
  // arriving at constant speed needs no acceleration: d = v T
  EXPECT_DOUBLE_EQ(CooperativeAcceleration(36.0, 12.0, 3.0), 0.0);
  // raw eq. 3 past v T = 2d: 2 (10 - 10*4) / 16 = -3.75 (the physical branch gives -100/20 = -5)
  EXPECT_DOUBLE_EQ(CooperativeAcceleration(10.0, 10.0, 4.0), -3.75);
}

TEST(Cooperation, TpIsLargerRootForAcceleration) {
  // H > 0: T^2 + 10 T - 30 = 0, T = -5 + sqrt(55) (the other root -5 - sqrt(55) < 0)
  const double tp = CooperationTimeRange(30.0, 10.0, 2.0, kM);
  EXPECT_NEAR(tp, -5.0 + std::sqrt(55.0), 1e-14);
  EXPECT_NEAR(tp, LargerRoot(30.0, 10.0, 2.0), 1e-12);
  EXPECT_LT(SmallerRoot(30.0, 10.0, 2.0), 0.0);
}

TEST(Cooperation, TpIsSmallerRootForMildDeceleration) {
  // -v^2/(2d) = -5/3 < H = -1 < 0: T^2 - 20 T + 60 = 0, T = 10 -+ 2 sqrt(10), both positive
  const double tp = CooperationTimeRange(30.0, 10.0, -1.0, kM);
  EXPECT_NEAR(tp, 10.0 - 2.0 * std::sqrt(10.0), 1e-14);
  EXPECT_NEAR(tp, SmallerRoot(30.0, 10.0, -1.0), 1e-12);
  EXPECT_GT(SmallerRoot(30.0, 10.0, -1.0), 0.0);
  // the paper's threshold H = -0.15: 0.075 T^2 - 10 T + 30 = 0
  EXPECT_NEAR(CooperationTimeRange(30.0, 10.0, -0.15, kM), SmallerRoot(30.0, 10.0, -0.15), 1e-12);
}

TEST(Cooperation, TpIsMWhenTheVehicleStopsBeforeTheConflictPoint) {
  // H = -2 < -v^2/(2d) = -5/3: no real root
  EXPECT_EQ(CooperationTimeRange(30.0, 10.0, -2.0, kM), kM);
  EXPECT_EQ(CooperationTimeRange(30.0, 10.0, -2.0, kInf), kInf);
  EXPECT_EQ(CooperationTimeRange(30.0, 10.0, -1.7, 42.0), 42.0);
}

TEST(Cooperation, TpAtZeroThresholdIsDistanceOverSpeed) {
  EXPECT_DOUBLE_EQ(CooperationTimeRange(30.0, 10.0, 0.0, kM), 3.0);
  EXPECT_DOUBLE_EQ(CooperationTimeRange(7.0, 2.0, 0.0, kM), 3.5);
}

TEST(Cooperation, TpAtTheDoubleRootIsSpeedOverDeceleration) {
  // d = 8, v = 4, H = -1 = -v^2/(2d) exactly: 4 T - T^2/2 = 8 has the double root T = 4 =
  // v/|H| = 2d/v
  EXPECT_DOUBLE_EQ(CooperationTimeRange(8.0, 4.0, -1.0, kM), 4.0);
  // d = 25, v = 10, H = -2: T = 10/2 = 5
  EXPECT_DOUBLE_EQ(CooperationTimeRange(25.0, 10.0, -2.0, kM), 5.0);
}

TEST(Cooperation, TpFromStandstill) {
  // v = 0, H = 4: 2 T^2 = 18, T = sqrt(2d/H) = 3
  EXPECT_DOUBLE_EQ(CooperationTimeRange(18.0, 0.0, 4.0, kM), 3.0);
  EXPECT_NEAR(CooperationTimeRange(10.0, 0.0, 0.3, kM), std::sqrt(2.0 * 10.0 / 0.3), 1e-13);
  // v = 0 and H <= 0: it never gets there
  EXPECT_EQ(CooperationTimeRange(18.0, 0.0, 0.0, kM), kM);
  EXPECT_EQ(CooperationTimeRange(18.0, 0.0, -0.15, kM), kM);
}

TEST(Cooperation, PhysicalBranchStopsAtTheConflictPoint) {
  // v T = 40 <= 2d = 100: raw eq. 3
  EXPECT_DOUBLE_EQ(PhysicalCooperativeAcceleration(50.0, 10.0, 4.0), 1.25);
  // v T = 40 = 2d: both branches meet at -v^2/(2d) = -100/40
  EXPECT_DOUBLE_EQ(PhysicalCooperativeAcceleration(20.0, 10.0, 4.0), -2.5);
  EXPECT_DOUBLE_EQ(CooperativeAcceleration(20.0, 10.0, 4.0), -2.5);
  // v T = 40 > 2d = 20: stop at P_c, -100/20
  EXPECT_DOUBLE_EQ(PhysicalCooperativeAcceleration(10.0, 10.0, 4.0), -5.0);
  EXPECT_DOUBLE_EQ(PhysicalCooperativeAcceleration(10.0, 10.0, kInf), -5.0);
  EXPECT_EQ(PhysicalCooperativeAcceleration(10.0, 0.0, kInf), 0.0);
  // standing vehicle, finite T: raw eq. 3 (v T = 0 <= 2d)
  EXPECT_DOUBLE_EQ(PhysicalCooperativeAcceleration(20.0, 0.0, 2.0), 10.0);
}

// ã_c(T_l) > H exactly when T_l < T_p (docs/design.md, ICMP step 4), for random (d, v_s, H, T_l);
// also the raw form on v_s T_l <= 2d, and a_c(T_p) = H.
TEST(Cooperation, PhysicalAccelerationAboveThresholdExactlyWhenBeforeTp) {
  RandomStream rng(20261214);
  int checked = 0, skipped = 0, finite_tp = 0, yes = 0;
  for (int i = 0; i < 50000; ++i) {
    const double d = std::exp(rng.Uniform(std::log(0.5), std::log(300.0)));
    const double v = rng.Bernoulli(0.1) ? 0.0 : rng.Uniform(0.0, 25.0);
    const double h = rng.Bernoulli(0.05) ? 0.0 : rng.Uniform(-4.0, 3.0);
    const double t_l = std::exp(rng.Uniform(std::log(0.01), std::log(100.0)));
    const double tp = CooperationTimeRange(d, v, h, kInf);
    // skip draws at a boundary: T_l = T_p, or H = -v^2/(2d) (where T_p jumps to M)
    const double h_stop = -v * v / (2.0 * d);
    if ((std::isfinite(tp) && std::abs(t_l - tp) <= 1e-9 * tp) ||
        (h_stop < 0.0 && std::abs(h - h_stop) <= 1e-9 * -h_stop)) {
      ++skipped;
      continue;
    }
    ++checked;
    const bool before_tp = t_l < tp;
    yes += before_tp;
    ASSERT_EQ(PhysicalCooperativeAcceleration(d, v, t_l) > h, before_tp)
        << "d=" << d << " v_s=" << v << " H=" << h << " T_l=" << t_l << " T_p=" << tp;
    if (v * t_l <= 2.0 * d) {
      ASSERT_EQ(CooperativeAcceleration(d, v, t_l) > h, before_tp)
          << "d=" << d << " v_s=" << v << " H=" << h << " T_l=" << t_l << " T_p=" << tp;
    }
    if (std::isfinite(tp)) {
      ++finite_tp;
      // a_c(T_p) = H up to the rounding of d - v T_p (~1e-16 d) scaled by 2 / T_p^2
      const double tol = 1e-12 * (1.0 + std::abs(h) + 2.0 * d / (tp * tp));
      ASSERT_NEAR(CooperativeAcceleration(d, v, tp), h, tol)
          << "d=" << d << " v_s=" << v << " H=" << h << " T_p=" << tp;
    }
  }
  EXPECT_LT(skipped, 10);
  // both outcomes and both kinds of T_p occur often enough for the test to mean something
  EXPECT_GT(yes, checked / 5);
  EXPECT_LT(yes, checked * 4 / 5);
  EXPECT_GT(finite_tp, checked / 4);
  EXPECT_LT(finite_tp, checked * 9 / 10);
}

TEST(Cooperation, RejectsInvalidInputNamingTheArgument) {
  EXPECT_NE(InvalidArgumentMessage([] { CooperativeAcceleration(0.0, 10.0, 2.0); }).find("d = 0"),
            std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { CooperativeAcceleration(-1.0, 10.0, 2.0); }).find("d = -1"),
            std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([] { CooperativeAcceleration(10.0, -0.5, 2.0); }).find("v_s = -0.5"),
      std::string::npos);
  EXPECT_NE(InvalidArgumentMessage([] { CooperativeAcceleration(10.0, 1.0, 0.0); }).find("t_l = 0"),
            std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([] { CooperativeAcceleration(10.0, 1.0, -2.0); }).find("t_l = -2"),
      std::string::npos);
  EXPECT_THROW(CooperativeAcceleration(kNaN, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(CooperativeAcceleration(kInf, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(CooperativeAcceleration(10.0, kNaN, 2.0), std::invalid_argument);
  EXPECT_THROW(CooperativeAcceleration(10.0, kInf, 2.0), std::invalid_argument);
  EXPECT_THROW(CooperativeAcceleration(10.0, 1.0, kNaN), std::invalid_argument);
  EXPECT_THROW(CooperativeAcceleration(10.0, 1.0, kInf), std::invalid_argument);

  EXPECT_NE(
      InvalidArgumentMessage([] { CooperationTimeRange(0.0, 10.0, -0.15, kM); }).find("d = 0"),
      std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([] { CooperationTimeRange(5.0, -1.0, -0.15, kM); }).find("v_s = -1"),
      std::string::npos);
  EXPECT_NE(
      InvalidArgumentMessage([] { CooperationTimeRange(5.0, 1.0, kNaN, kM); }).find("h = nan"),
      std::string::npos);
  EXPECT_THROW(CooperationTimeRange(-5.0, 1.0, -0.15, kM), std::invalid_argument);
  EXPECT_THROW(CooperationTimeRange(kNaN, 1.0, -0.15, kM), std::invalid_argument);
  EXPECT_THROW(CooperationTimeRange(kInf, 1.0, -0.15, kM), std::invalid_argument);
  EXPECT_THROW(CooperationTimeRange(5.0, kNaN, -0.15, kM), std::invalid_argument);
  EXPECT_THROW(CooperationTimeRange(5.0, kInf, -0.15, kM), std::invalid_argument);
  EXPECT_THROW(CooperationTimeRange(5.0, 1.0, kInf, kM), std::invalid_argument);
  EXPECT_THROW(CooperationTimeRange(5.0, 1.0, -kInf, kM), std::invalid_argument);
  EXPECT_THROW(CooperationTimeRange(5.0, 1.0, -0.15, kNaN), std::invalid_argument);
  EXPECT_THROW(CooperationTimeRange(5.0, 1.0, -0.15, 0.0), std::invalid_argument);

  EXPECT_THROW(PhysicalCooperativeAcceleration(0.0, 1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(PhysicalCooperativeAcceleration(5.0, -1.0, 2.0), std::invalid_argument);
  EXPECT_THROW(PhysicalCooperativeAcceleration(5.0, 1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(PhysicalCooperativeAcceleration(5.0, 1.0, kNaN), std::invalid_argument);
  EXPECT_THROW(PhysicalCooperativeAcceleration(5.0, kInf, 2.0), std::invalid_argument);
}

}  // namespace
}  // namespace turnlab::planner
