// Bezier curves of any degree n over planar control points P_0..P_n:
//   B(tau) = sum_k C(n,k) (1 - tau)^(n-k) tau^k P_k,  tau in [0, 1]   (paper eq. 12 for n = 4).
// Positions in the world frame [m]; derivatives are with respect to tau (units m per unit tau);
// signed curvature [1/m] is positive turning left (counter-clockwise), as in common/path.h.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "common/path.h"
#include "common/vec2.h"

namespace turnlab {

struct BezierCurve {
  std::vector<Vec2> control;  // P_0..P_n, at least one point

  int degree() const { return static_cast<int>(control.size()) - 1; }

  /// B(tau) by de Casteljau's algorithm (stable for tau in [0, 1]; extrapolates outside).
  Vec2 Evaluate(double tau) const;
  /// The `order`-th derivative (order >= 0) as a Bezier curve of degree n - order, with control
  /// points n!/(n-order)! times the order-th forward differences. Beyond the degree it is the
  /// zero curve {(0, 0)}.
  BezierCurve Derivative(int order = 1) const;
  /// Power-basis coefficients c_0..c_n with B(tau) = sum_j c_j tau^j,
  /// c_j = C(n,j) sum_(i<=j) (-1)^(j-i) C(j,i) P_i (fast Horner evaluation on dense grids).
  std::vector<Vec2> PowerCoefficients() const;
  /// Signed curvature Cross(B', B'') / |B'|^3 at tau [1/m]; 0 where B' vanishes.
  double Curvature(double tau) const;
  /// Samples the curve at `samples` + 1 equally spaced tau into a Path whose headings and
  /// curvatures come from the exact derivatives (Path::FromCurve). Precondition: samples >= 1.
  Path ToPath(int samples) const;
};

/// sum_j c[j] tau^j by Horner's rule (c from BezierCurve::PowerCoefficients).
Vec2 EvaluatePower(const std::vector<Vec2>& c, double tau);

/// Binomial coefficient C(n, k) as a double (0 outside 0 <= k <= n). Inline: the inner loops of
/// the power-basis conversions call it.
inline double Binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

/// Fixed-size forms for the inner loops (no allocation; the same arithmetic, in the same order, as
/// BezierCurve::Derivative, BezierCurve::PowerCoefficients and EvaluatePower above, so the
/// results are identical to the last bit).
/// Control points of the first derivative of a degree-(N-1) Bezier: (N-1) (P_(k+1) - P_k).
template <std::size_t N>
std::array<Vec2, N - 1> DerivativeControl(const std::array<Vec2, N>& p) {
  std::array<Vec2, N - 1> d;
  for (std::size_t k = 0; k + 1 < N; ++k) d[k] = (p[k + 1] - p[k]) * static_cast<double>(N - 1);
  return d;
}
/// Power-basis coefficients of a degree-(N-1) Bezier (see BezierCurve::PowerCoefficients).
template <std::size_t N>
std::array<Vec2, N> PowerCoefficients(const std::array<Vec2, N>& p) {
  constexpr int n = static_cast<int>(N) - 1;
  std::array<Vec2, N> c;
  for (int j = 0; j <= n; ++j) {
    Vec2 acc;
    for (int i = 0; i <= j; ++i) acc += p[i] * (((j - i) % 2 ? -1.0 : 1.0) * Binomial(j, i));
    c[j] = acc * Binomial(n, j);
  }
  return c;
}
/// sum_j c[j] tau^j by Horner's rule.
template <std::size_t N>
Vec2 EvaluatePower(const std::array<Vec2, N>& c, double tau) {
  Vec2 v;
  for (std::size_t i = N; i-- > 0;) v = v * tau + c[i];
  return v;
}

/// Bernstein basis value C(n,k) (1 - tau)^(n-k) tau^k.
double Bernstein(int n, int k, double tau);
/// All n + 1 Bernstein basis values of degree n at tau, written to out[0..n].
void BernsteinBasis(int n, double tau, double* out);

}  // namespace turnlab
