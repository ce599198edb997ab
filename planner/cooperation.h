// Cooperation criteria of the ICMP planner (paper §3.3, eqs. 3-5; docs/design.md, "ICMP planner",
// step 4).
//
// Notation of the paper: d [m] is the distance along the lane from the oncoming vehicle's front
// bumper to the conflict point P_c, v_s [m/s] its current speed, T_l [s] the ego's arrival time at
// P_c counted from now, H [m/s^2] the cooperative-acceleration threshold (-0.15 m/s^2, §4.2).
//
// Equivalences (docs/design.md, ICMP step 4), for d > 0, v_s >= 0 and every T_l > 0, with T_p from
// CooperationTimeRange and M = +infinity:
//   PhysicalCooperativeAcceleration(d, v_s, T_l) > H  <=>  T_l < T_p;
//   on v_s * T_l <= 2d (the vehicle need not stop before P_c): raw a_c > H  <=>  T_l < T_p;
//   CooperativeAcceleration(d, v_s, T_p) = H whenever T_p is finite.
#pragma once

namespace turnlab::planner {

/// Raw cooperative acceleration a_c [m/s^2] of eq. 3: a_c = 2(d - v_s*T_l) / T_l^2, the constant
/// acceleration that brings the oncoming vehicle to P_c exactly at T_l. For v_s*T_l > 2d this
/// constant-acceleration motion would stop and reverse before T_l; the decision code uses
/// PhysicalCooperativeAcceleration there.
/// Throws std::invalid_argument (naming the argument and its value) unless d > 0, v_s >= 0,
/// t_l > 0 and all three are finite.
double CooperativeAcceleration(double d, double v_s, double t_l);

/// Cooperation time range T_p [s] of eqs. 4-5: the first time the oncoming vehicle reaches P_c
/// when it moves with constant acceleration h [m/s^2] from speed v_s, i.e. the smallest positive
/// root of v_s*T + h*T^2/2 = d (eq. 4). Computed in the cancellation-free form
///   T_p = 2d / (v_s + sqrt(v_s^2 + 2hd))   when v_s^2 + 2hd >= 0 and the denominator is > 0,
/// and `no_root_value` (the paper's M) otherwise, i.e. when the vehicle stops before P_c
/// (h < -v_s^2/(2d), or v_s = 0 with h <= 0). This single formula is the paper's larger root for
/// h > 0 and its smaller root for -v_s^2/(2d) < h < 0 (eq. 5; the paper's printed case labels
/// x_1/x_2 are swapped against its text, which defines x_1 as the smaller root), and is also right
/// for h = 0 (d/v_s), the double root h = -v_s^2/(2d) (2d/v_s = v_s/|h|) and v_s = 0 with h > 0
/// (sqrt(2d/h)).
/// Throws std::invalid_argument (naming the argument and its value) unless d > 0 and finite,
/// v_s >= 0 and finite, h finite, and no_root_value > 0 (+infinity is allowed there: it makes
/// the equivalences in the header comment hold for every T_l).
double CooperationTimeRange(double d, double v_s, double h, double no_root_value);

/// Physical branch ã_c [m/s^2] of the cooperative acceleration used by decisions: the raw eq. 3
/// value when v_s*t_l <= 2d (the vehicle still moves forward at T_l), else -v_s^2/(2d), the
/// deceleration that stops it exactly at P_c (it then arrives "at T_l" by standing there).
/// ã_c is continuous and non-increasing in t_l. t_l = +infinity is accepted and gives
/// -v_s^2/(2d) (0 for v_s = 0).
/// Throws std::invalid_argument unless d > 0 and finite, v_s >= 0 and finite, t_l > 0 and not
/// NaN.
double PhysicalCooperativeAcceleration(double d, double v_s, double t_l);

}  // namespace turnlab::planner
