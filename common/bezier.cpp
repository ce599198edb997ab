#include "common/bezier.h"

#include <cassert>
#include <cmath>

namespace turnlab {

double Binomial(int n, int k) {
  if (k < 0 || k > n) return 0.0;
  double c = 1.0;
  for (int i = 1; i <= k; ++i) c = c * (n - k + i) / i;
  return c;
}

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
  std::vector<Vec2> p = control;
  for (int m = degree(); m > 0; --m) {
    for (int k = 0; k < m; ++k) p[k] = p[k] * (1.0 - tau) + p[k + 1] * tau;
  }
  return p[0];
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

double BezierCurve::Curvature(double tau) const {
  const BezierCurve d1 = Derivative(1);
  const BezierCurve d2 = d1.Derivative(1);
  const Vec2 a = d1.Evaluate(tau), b = d2.Evaluate(tau);
  const double n = Norm(a);
  return n > 0.0 ? Cross(a, b) / (n * n * n) : 0.0;
}

Path BezierCurve::ToPath(int samples) const {
  const BezierCurve d1 = Derivative(1);
  const BezierCurve d2 = d1.Derivative(1);
  return Path::FromCurve([this](double u) { return Evaluate(u); }, samples,
                         [&d1, &d2](double u) {
                           return std::pair{d1.Evaluate(u), d2.Evaluate(u)};
                         });
}

}  // namespace turnlab
