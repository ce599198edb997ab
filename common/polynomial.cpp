#include "common/polynomial.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace turnlab {

Polynomial::Polynomial(std::vector<double> coefficients) : coeffs_(std::move(coefficients)) {}
Polynomial::Polynomial(std::initializer_list<double> coefficients) : coeffs_(coefficients) {}

double Polynomial::operator()(double t) const {
  double v = 0.0;
  for (auto it = coeffs_.rbegin(); it != coeffs_.rend(); ++it) v = v * t + *it;
  return v;
}

Polynomial Polynomial::Derivative(int k) const {
  std::vector<double> c = coeffs_;
  for (int r = 0; r < k; ++r) {
    if (c.size() <= 1) return Polynomial(std::vector<double>{0.0});
    std::vector<double> d(c.size() - 1);
    for (std::size_t i = 1; i < c.size(); ++i) d[i - 1] = c[i] * static_cast<double>(i);
    c = std::move(d);
  }
  return Polynomial(std::move(c));
}

Polynomial Polynomial::Antiderivative() const {
  std::vector<double> c(coeffs_.size() + 1, 0.0);
  for (std::size_t i = 0; i < coeffs_.size(); ++i) c[i + 1] = coeffs_[i] / (i + 1.0);
  return Polynomial(std::move(c));
}

Polynomial Polynomial::Squared() const { return *this * *this; }

Polynomial Polynomial::Trimmed() const {
  std::vector<double> c = coeffs_;
  while (!c.empty() && c.back() == 0.0) c.pop_back();
  return Polynomial(std::move(c));
}

Polynomial Polynomial::operator+(const Polynomial& o) const {
  std::vector<double> c(std::max(coeffs_.size(), o.coeffs_.size()), 0.0);
  for (std::size_t i = 0; i < c.size(); ++i) c[i] = coefficient(i) + o.coefficient(i);
  return Polynomial(std::move(c));
}

Polynomial Polynomial::operator-(const Polynomial& o) const { return *this + o * -1.0; }

Polynomial Polynomial::operator*(const Polynomial& o) const {
  if (coeffs_.empty() || o.coeffs_.empty()) return Polynomial();
  std::vector<double> c(coeffs_.size() + o.coeffs_.size() - 1, 0.0);
  for (std::size_t i = 0; i < coeffs_.size(); ++i) {
    for (std::size_t j = 0; j < o.coeffs_.size(); ++j) c[i + j] += coeffs_[i] * o.coeffs_[j];
  }
  return Polynomial(std::move(c));
}

Polynomial Polynomial::operator*(double k) const {
  std::vector<double> c = coeffs_;
  for (double& x : c) x *= k;
  return Polynomial(std::move(c));
}

double IntegralOfSquare(const Polynomial& p, double T) {
  // int_0^T sum_ij c_i c_j t^(i+j) dt = sum_ij c_i c_j T^(i+j+1) / (i+j+1)
  const auto& c = p.coefficients();
  const int n = static_cast<int>(c.size());
  double total = 0.0;
  for (int k = 0; k <= 2 * (n - 1); ++k) {
    double ck = 0.0;
    for (int i = std::max(0, k - n + 1); i <= std::min(k, n - 1); ++i) ck += c[i] * c[k - i];
    total += ck * std::pow(T, k + 1) / (k + 1);
  }
  return total;
}

namespace {

// Root of p in [a, b] given a sign change p(a) * p(b) < 0: safeguarded Newton (a Newton step
// that leaves the bracket is replaced by bisection), to a bracket of a few ulps.
double Bisect(const Polynomial& p, const Polynomial& dp, double a, double b, double fa) {
  double x = 0.5 * (a + b);
  for (int it = 0; it < 200; ++it) {
    const double fx = p(x);
    if (fx == 0.0) return x;
    if ((fx < 0.0) == (fa < 0.0)) {
      a = x;
      fa = fx;
    } else {
      b = x;
    }
    if (b - a <= 4.0 * std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x))) break;
    const double d = dp(x);
    const double xn = d != 0.0 ? x - fx / d : a - 1.0;
    if (xn > a && xn < b) {
      const double step = std::abs(xn - x);
      x = xn;
      if (step <= std::numeric_limits<double>::epsilon() * std::max(1.0, std::abs(x))) break;
    } else {
      x = 0.5 * (a + b);
    }
  }
  return x;
}

}  // namespace

std::vector<double> RealRootsInInterval(const Polynomial& p_in, double lo, double hi,
                                        double touch_tol) {
  const Polynomial p = p_in.Trimmed();
  std::vector<double> roots;
  const auto& c = p.coefficients();
  if (c.size() <= 1) return roots;  // zero or nonzero constant: no isolated roots
  if (c.size() == 2) {
    const double r = -c[0] / c[1];
    if (r >= lo && r <= hi) roots.push_back(r);
    return roots;
  }
  // split [lo, hi] at the critical points; p is monotone on each piece
  const Polynomial dp = p.Derivative();
  std::vector<double> knots{lo};
  for (double r : RealRootsInInterval(dp, lo, hi, touch_tol)) {
    if (r > knots.back()) knots.push_back(r);
  }
  if (hi > knots.back() || knots.size() == 1) knots.push_back(hi);
  double fa = p(knots[0]);
  if (fa == 0.0) roots.push_back(knots[0]);
  for (std::size_t i = 1; i < knots.size(); ++i) {
    const double a = knots[i - 1], b = knots[i];
    const double fb = p(b);
    if (fb == 0.0) {
      roots.push_back(b);
    } else if (fa != 0.0 && (fa < 0.0) != (fb < 0.0)) {
      roots.push_back(Bisect(p, dp, a, b, fa));
    } else if (i + 1 < knots.size() && std::abs(fb) <= touch_tol) {
      roots.push_back(b);  // touching double root at a critical point
    }
    fa = fb;
  }
  std::sort(roots.begin(), roots.end());
  roots.erase(std::unique(roots.begin(), roots.end()), roots.end());
  return roots;
}

PolynomialExtrema ExtremaInInterval(const Polynomial& p, double lo, double hi) {
  PolynomialExtrema e{p(lo), lo, p(lo), lo};
  auto consider = [&](double t) {
    const double v = p(t);
    if (v < e.min_value) e = {v, t, e.max_value, e.argmax};
    if (v > e.max_value) {
      e.max_value = v;
      e.argmax = t;
    }
  };
  consider(hi);
  for (double r : RealRootsInInterval(p.Derivative(), lo, hi)) consider(r);
  return e;
}

}  // namespace turnlab
