#include "common/bezier.h"

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>

namespace turnlab {

double Bernstein(int n, int k, double tau) {
  if (k < 0 || k > n) return 0.0;
  return Binomial(n, k) * std::pow(1.0 - tau, n - k) * std::pow(tau, k);
}

void BernsteinBasis(int n, double tau, double* out) {
  // de Casteljau triangle on the unit vectors: b_k^(m) = (1 - tau) b_k^(m-1) + tau b_(k-1)^(m-1)
  out[0] = 1.0;
  const double u = 1.0 - tau;
  for (int m = 1; m <= n; ++m) {
    out[m] = tau * out[m - 1];
    for (int k = m - 1; k >= 1; --k) out[k] = u * out[k] + tau * out[k - 1];
    out[0] = u * out[0];
  }
}

Vec2 BezierCurve::Evaluate(double tau) const {
  assert(!control.empty());
  const auto casteljau = [&](Vec2* p) {
    for (int m = degree(); m > 0; --m) {
      for (int k = 0; k < m; ++k) p[k] = p[k] * (1.0 - tau) + p[k + 1] * tau;
    }
    return p[0];
  };
  if (control.size() <= 16) {  // no allocation for the usual low degrees
    std::array<Vec2, 16> buf;
    std::copy(control.begin(), control.end(), buf.begin());
    return casteljau(buf.data());
  }
  std::vector<Vec2> p = control;
  return casteljau(p.data());
}

BezierCurve BezierCurve::Derivative(int order) const {
  BezierCurve c = *this;
  for (int r = 0; r < order; ++r) {
    const int n = c.degree();
    if (n <= 0) return BezierCurve{{Vec2{}}};
    std::vector<Vec2> d(n);
    for (int k = 0; k < n; ++k) d[k] = (c.control[k + 1] - c.control[k]) * static_cast<double>(n);
    c.control = std::move(d);
  }
  return c;
}

std::vector<Vec2> BezierCurve::PowerCoefficients() const {
  const int n = degree();
  std::vector<Vec2> c(n + 1);
  for (int j = 0; j <= n; ++j) {
    Vec2 acc;
    for (int i = 0; i <= j; ++i) acc += control[i] * (((j - i) % 2 ? -1.0 : 1.0) * Binomial(j, i));
    c[j] = acc * Binomial(n, j);
  }
  return c;
}

Vec2 EvaluatePower(const std::vector<Vec2>& c, double tau) {
  Vec2 v;
  for (auto it = c.rbegin(); it != c.rend(); ++it) v = v * tau + *it;
  return v;
}

double BezierCurve::Curvature(double tau) const {
  const BezierCurve d1 = Derivative(1);
  const BezierCurve d2 = d1.Derivative(1);
  const Vec2 a = d1.Evaluate(tau), b = d2.Evaluate(tau);
  const double n = Norm(a);
  return n > 0.0 ? Cross(a, b) / (n * n * n) : 0.0;
}

Path BezierCurve::ToPath(int samples) const {
  // power basis: exact to rounding on [0, 1] for the low degrees used here, and cheap
  const std::vector<Vec2> c0 = PowerCoefficients();
  const std::vector<Vec2> c1 = Derivative(1).PowerCoefficients();
  const std::vector<Vec2> c2 = Derivative(2).PowerCoefficients();
  return Path::FromCurve([&c0](double u) { return EvaluatePower(c0, u); }, samples,
                         [&c1, &c2](double u) {
                           return std::pair{EvaluatePower(c1, u), EvaluatePower(c2, u)};
                         });
}

}  // namespace turnlab
