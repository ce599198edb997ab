// Real polynomials p(t) = c_0 + c_1 t + ... + c_n t^n, coefficients stored low to high. Used by
// the quintic speed profile (paper eq. 15) for closed-form derivatives, jerk integrals and the
// analytic extrema of speed, acceleration and jerk (roots of the next derivative).
#pragma once

#include <initializer_list>
#include <vector>

namespace turnlab {

class Polynomial {
 public:
  Polynomial() = default;
  /// Coefficients low to high: {c_0, c_1, ...}. An empty list is the zero polynomial.
  explicit Polynomial(std::vector<double> coefficients);
  Polynomial(std::initializer_list<double> coefficients);

  /// Highest index with a stored coefficient (0 for constants and the zero polynomial). Stored
  /// leading zeros count: use Trimmed() for the true degree.
  int degree() const { return coeffs_.empty() ? 0 : static_cast<int>(coeffs_.size()) - 1; }
  const std::vector<double>& coefficients() const { return coeffs_; }
  double coefficient(int i) const {
    return i >= 0 && i < static_cast<int>(coeffs_.size()) ? coeffs_[i] : 0.0;
  }

  /// p(t) by Horner's rule.
  double operator()(double t) const;
  /// The k-th derivative (k >= 0) as a polynomial.
  Polynomial Derivative(int k = 1) const;
  /// The antiderivative with zero constant term.
  Polynomial Antiderivative() const;
  /// The square p(t)^2.
  Polynomial Squared() const;
  /// Copy without exactly-zero leading coefficients.
  Polynomial Trimmed() const;

  Polynomial operator+(const Polynomial& o) const;
  Polynomial operator-(const Polynomial& o) const;
  Polynomial operator*(const Polynomial& o) const;
  Polynomial operator*(double k) const;

 private:
  std::vector<double> coeffs_;
};

/// Integral of p(t)^2 over [0, T] in closed form (T may be any real number).
double IntegralOfSquare(const Polynomial& p, double T);

/// The distinct real roots of p in the closed interval [lo, hi], sorted ascending. Works for any
/// degree by isolating roots between the critical points (roots of p', found recursively) and
/// bisecting each monotone piece to full double precision; double roots that only touch zero
/// are reported when |p| at the touching critical point is below `touch_tol`. The zero
/// polynomial has no isolated roots and returns an empty list. Precondition: lo <= hi.
std::vector<double> RealRootsInInterval(const Polynomial& p, double lo, double hi,
                                        double touch_tol = 1e-12);

/// Minimum and maximum of p over [lo, hi] (at the ends or at roots of p') with their arguments.
struct PolynomialExtrema {
  double min_value = 0.0, argmin = 0.0;
  double max_value = 0.0, argmax = 0.0;
};
PolynomialExtrema ExtremaInInterval(const Polynomial& p, double lo, double hi);

}  // namespace turnlab
