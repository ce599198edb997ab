#include "planner/icmp/bezier_path.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <exception>
#include <limits>
#include <nlopt.hpp>
#include <sstream>

namespace turnlab::planner {

std::vector<std::string> BezierPathOptions::Validate() const {
  auto errors = ValidateFields(*this);
  if (w_velocity == 0.0 && w_acceleration == 0.0 && w_jerk == 0.0) {
    errors.push_back("w_velocity, w_acceleration, w_jerk = 0: expected at least one positive");
  }
  return errors;
}

const char* ToString(PathStatus s) {
  switch (s) {
    case PathStatus::kOk:
      return "ok";
    case PathStatus::kCurvatureBound:
      return "curvature_bound";
    case PathStatus::kInfeasible:
      return "infeasible";
    case PathStatus::kInvalidInput:
      return "invalid_input";
  }
  return "?";
}

const char* ToString(PathMethod m) {
  switch (m) {
    case PathMethod::kClosedForm:
      return "closed_form";
    case PathMethod::kNlopt:
      return "nlopt";
  }
  return "?";
}

namespace {

// BezierEnergyMatrix without the cache.
std::vector<double> ComputeBezierEnergyMatrix(int n, double w1, double w2, double w3) {
  const int np = n + 1;
  std::vector<double> q(np * np, 0.0);
  const std::array<double, 3> w{w1, w2, w3};
  for (int r = 1; r <= 3 && r <= n; ++r) {
    if (w[r - 1] == 0.0) continue;
    const int m = n - r;
    // D_r: (m+1) x (n+1), row i = n!/(n-r)! * sum_j (-1)^(r-j) C(r,j) P_(i+j)
    double scale = 1.0;
    for (int i = 0; i < r; ++i) scale *= n - i;
    Eigen::MatrixXd d = Eigen::MatrixXd::Zero(m + 1, np);
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; j <= r; ++j)
        d(i, i + j) = scale * ((r - j) % 2 ? -1.0 : 1.0) * Binomial(r, j);
    }
    // Gram matrix of the degree-m Bernstein basis on [0, 1]
    Eigen::MatrixXd g(m + 1, m + 1);
    for (int i = 0; i <= m; ++i) {
      for (int j = 0; j <= m; ++j) {
        g(i, j) = Binomial(m, i) * Binomial(m, j) / ((2.0 * m + 1.0) * Binomial(2 * m, i + j));
      }
    }
    const Eigen::MatrixXd qr = w[r - 1] * d.transpose() * g * d;
    for (int k = 0; k < np; ++k) {
      for (int l = 0; l < np; ++l) q[k * np + l] += qr(k, l);
    }
  }
  return q;
}

}  // namespace

std::vector<double> BezierEnergyMatrix(int n, double w1, double w2, double w3) {
  // the planner asks for the same two matrices every call: keep the last few per thread
  struct Entry {
    int n;
    double w1, w2, w3;
    std::vector<double> q;
  };
  thread_local std::vector<Entry> cache;
  for (const Entry& e : cache) {
    if (e.n == n && e.w1 == w1 && e.w2 == w2 && e.w3 == w3) return e.q;
  }
  std::vector<double> q = ComputeBezierEnergyMatrix(n, w1, w2, w3);
  if (cache.size() >= 8) cache.erase(cache.begin());
  cache.push_back({n, w1, w2, w3, q});
  return q;
}

namespace {

// Small matrices with a fixed maximum size (no heap allocation in the inner loops).
using SmallMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>;
using SmallVec = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1>;

template <class Points>
double Energy(const std::vector<double>& q, const Points& p) {
  const int np = static_cast<int>(p.size());
  double j = 0.0;
  for (int k = 0; k < np; ++k) {
    for (int l = 0; l < np; ++l) j += q[k * np + l] * Dot(p[k], p[l]);
  }
  return j;
}

// Control points affine in z: P_k = base_k + sum_i z_i dirs[i]_k. With
// A_ij = sum_kl Q_kl E_ik . E_jl and b_i = sum_kl Q_kl E_ik . base_l,
// J(z) = J(base) + 2 b.z + z^T A z, minimised where A z = -b.
struct AffineCurve {
  std::vector<Vec2> base;
  std::vector<std::vector<Vec2>> dirs;
};

void QuadraticTerms(const std::vector<double>& q, const AffineCurve& c, SmallMat* a, SmallVec* b) {
  const int np = static_cast<int>(c.base.size());
  const int nv = static_cast<int>(c.dirs.size());
  a->resize(nv, nv);
  b->resize(nv);
  for (int i = 0; i < nv; ++i) {
    double bi = 0.0;
    for (int k = 0; k < np; ++k) {
      for (int l = 0; l < np; ++l) bi += q[k * np + l] * Dot(c.dirs[i][k], c.base[l]);
    }
    (*b)(i) = bi;
    for (int j = 0; j < nv; ++j) {
      double aij = 0.0;
      for (int k = 0; k < np; ++k) {
        for (int l = 0; l < np; ++l) aij += q[k * np + l] * Dot(c.dirs[i][k], c.dirs[j][l]);
      }
      (*a)(i, j) = aij;
    }
  }
}

// Minimiser of the affine-curve energy with some variables held at given values (mask true =
// fixed at `fixed_value`). Returns false when the reduced system is singular.
bool SolveReduced(const SmallMat& a, const SmallVec& b, const std::array<bool, 4>& fixed,
                  const SmallVec& fixed_value, SmallVec* z) {
  const int nv = static_cast<int>(b.size());
  std::array<int, 4> free_idx{};
  int nf = 0;
  for (int i = 0; i < nv; ++i) {
    if (!fixed[i]) free_idx[nf++] = i;
  }
  *z = fixed_value;
  if (nf == 0) return true;
  SmallMat af(nf, nf);
  SmallVec rhs(nf);
  for (int r = 0; r < nf; ++r) {
    rhs(r) = -b(free_idx[r]);
    for (int i = 0; i < nv; ++i) {
      if (fixed[i]) rhs(r) -= a(free_idx[r], i) * fixed_value(i);
    }
    for (int c = 0; c < nf; ++c) af(r, c) = a(free_idx[r], free_idx[c]);
  }
  const Eigen::LDLT<SmallMat> ldlt(af);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  const SmallVec zf = ldlt.solve(rhs);
  if (!zf.allFinite()) return false;
  for (int r = 0; r < nf; ++r) (*z)(free_idx[r]) = zf(r);
  return true;
}

double QuadraticValue(double j0, const SmallMat& a, const SmallVec& b, const SmallVec& z) {
  return j0 + 2.0 * b.dot(z) + z.dot(a * z);
}

// The unconstrained minimiser over z of J(base + sum_i z_i E_i) for fixed directions E and a
// varying base: A = E^T Q E is factorised once, then z = -A^-1 b and J = J(base) + b.z.
template <int NP, int NV>
class AffineQp {
 public:
  AffineQp(const std::vector<double>& q, const std::array<std::array<Vec2, NP>, NV>& dirs) : q_(q) {
    for (int i = 0; i < NV; ++i) {
      for (int l = 0; l < NP; ++l) {
        Vec2 acc;
        for (int k = 0; k < NP; ++k) acc += dirs[i][k] * q_[k * NP + l];
        qe_[i][l] = acc;
      }
    }
    Eigen::Matrix<double, NV, NV> a;
    for (int i = 0; i < NV; ++i) {
      for (int j = 0; j < NV; ++j) {
        double aij = 0.0;
        for (int l = 0; l < NP; ++l) aij += Dot(qe_[i][l], dirs[j][l]);
        a(i, j) = aij;
      }
    }
    const Eigen::LDLT<Eigen::Matrix<double, NV, NV>> ldlt(a);
    ok_ = ldlt.info() == Eigen::Success && ldlt.isPositive() && a.determinant() > 0.0;
    if (ok_) a_inv_ = a.inverse();
  }
  bool ok() const { return ok_; }
  /// J at the minimiser for `base`; writes the minimiser to z.
  double Solve(const std::array<Vec2, NP>& base, Eigen::Matrix<double, NV, 1>* z) const {
    Eigen::Matrix<double, NV, 1> b;
    for (int i = 0; i < NV; ++i) {
      double bi = 0.0;
      for (int l = 0; l < NP; ++l) bi += Dot(qe_[i][l], base[l]);
      b(i) = bi;
    }
    *z = -(a_inv_ * b);
    double j0 = 0.0;
    for (int k = 0; k < NP; ++k) {
      for (int l = 0; l < NP; ++l) j0 += q_[k * NP + l] * Dot(base[k], base[l]);
    }
    return j0 + b.dot(*z);
  }

 private:
  const std::vector<double>& q_;
  std::array<std::array<Vec2, NP>, NV> qe_;
  Eigen::Matrix<double, NV, NV> a_inv_ = Eigen::Matrix<double, NV, NV>::Zero();
  bool ok_ = false;
};

// Golden-section minimisation of f on [lo, hi] after a coarse grid of `grid` points.
template <class F>
double MinimiseScalar(F&& f, double lo, double hi, int grid = 16, int iterations = 40) {
  double best_x = lo, best_f = std::numeric_limits<double>::infinity();
  const double step = (hi - lo) / (grid - 1);
  for (int i = 0; i < grid; ++i) {
    const double x = lo + i * step;
    const double v = f(x);
    if (v < best_f) {
      best_f = v;
      best_x = x;
    }
  }
  double a = std::max(lo, best_x - step), b = std::min(hi, best_x + step);
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - r * (b - a), d = a + r * (b - a);
  double fc = f(c), fd = f(d);
  for (int it = 0; it < iterations; ++it) {
    if (fc < fd) {
      b = d;
      d = c;
      fd = fc;
      c = b - r * (b - a);
      fc = f(c);
    } else {
      a = c;
      c = d;
      fc = fd;
      d = a + r * (b - a);
      fd = f(d);
    }
  }
  const double x = fc < fd ? c : d;
  return std::min(fc, fd) <= best_f ? x : best_x;
}

struct CurvatureScan {
  double max_abs = 0.0;
  double at_end = 0.0;
};

CurvatureScan ScanCurvature(const BezierCurve& c, int samples) {
  const std::vector<Vec2> d1 = c.Derivative(1).PowerCoefficients();
  const std::vector<Vec2> d2 = c.Derivative(2).PowerCoefficients();
  CurvatureScan s;
  for (int i = 0; i <= samples; ++i) {
    const double tau = static_cast<double>(i) / samples;
    const Vec2 a = EvaluatePower(d1, tau), b = EvaluatePower(d2, tau);
    const double n = Norm(a);
    const double k = n > 0.0 ? Cross(a, b) / (n * n * n) : std::numeric_limits<double>::infinity();
    s.max_abs = std::max(s.max_abs, std::abs(k));
    if (i == samples) s.at_end = k;
  }
  return s;
}

// Derivative weights of a quartic at tau: B' = sum_k d1[k] P_k, B'' = sum_k d2[k] P_k.
void QuarticDerivativeWeights(double tau, double* d1, double* d2) {
  double b3[4], b2[3];
  BernsteinBasis(3, tau, b3);
  BernsteinBasis(2, tau, b2);
  for (int k = 0; k <= 4; ++k) {
    const double b3km1 = k >= 1 ? b3[k - 1] : 0.0, b3k = k <= 3 ? b3[k] : 0.0;
    d1[k] = 4.0 * (b3km1 - b3k);
    const double b2km2 = k >= 2 ? b2[k - 2] : 0.0, b2km1 = k >= 1 && k <= 3 ? b2[k - 1] : 0.0;
    const double b2k = k <= 2 ? b2[k] : 0.0;
    d2[k] = 12.0 * (b2km2 - 2.0 * b2km1 + b2k);
  }
}

// dP_k/dz_i of the approach parameterisation (5 points x num_vars).
void ApproachJacobian(const internal::ApproachProblem& p, const double* z,
                      std::array<std::array<Vec2, 5>, 4>* e) {
  for (auto& row : *e) row.fill(Vec2{});
  const Vec2 n0 = Perp(p.h0);
  (*e)[0][1] = p.h0;
  if (p.pinned_curvature) {
    (*e)[0][2] = n0 * (2.0 * (4.0 / 3.0) * *p.pinned_curvature * z[0]);
    (*e)[1][2] = p.h0;
    (*e)[2][3] = -p.u;
  } else {
    (*e)[1][2] = Vec2{1.0, 0.0};
    (*e)[2][2] = Vec2{0.0, 1.0};
    (*e)[3][3] = -p.u;
  }
}

}  // namespace

double BezierEnergy(const BezierCurve& curve, double w1, double w2, double w3) {
  return Energy(BezierEnergyMatrix(curve.degree(), w1, w2, w3), curve.control);
}

namespace internal {

BezierCurve ApproachProblem::Curve(const double* z) const {
  const std::array<Vec2, 5> c = Controls(z);
  return BezierCurve{{c.begin(), c.end()}};
}

std::array<Vec2, 5> ApproachProblem::Controls(const double* z) const {
  const double mu = z[0];
  Vec2 p2;
  double lambda;
  if (pinned_curvature) {
    p2 = p0 + h0 * z[1] + Perp(h0) * ((4.0 / 3.0) * *pinned_curvature * mu * mu);
    lambda = z[2];
  } else {
    p2 = Vec2{z[1], z[2]};
    lambda = z[3];
  }
  return {p0, p0 + h0 * mu, p2, pc - u * lambda, pc};
}

double ApproachObjective(const ApproachProblem& p, const double* z, double* grad) {
  const std::array<Vec2, 5> control = p.Controls(z);
  const double j = Energy(p.q, control);
  if (grad) {
    // dJ/dz_i = 2 sum_kl Q_kl E_ik . P_l
    std::array<std::array<Vec2, 5>, 4> e;
    ApproachJacobian(p, z, &e);
    for (int i = 0; i < p.num_vars(); ++i) {
      double g = 0.0;
      for (int k = 0; k < 5; ++k) {
        for (int l = 0; l < 5; ++l) g += p.q[k * 5 + l] * Dot(e[i][k], control[l]);
      }
      grad[i] = 2.0 * g;
    }
  }
  return j;
}

void ApproachCurvatureConstraints(const ApproachProblem& p, const double* z,
                                  const std::vector<double>& taus, double kappa_max, double* g,
                                  double* jac) {
  ApproachCurvatureConstraints(p, z, QuarticDerivativeTable(taus), kappa_max, g, jac);
}

std::vector<QuarticDerivativeWeightsAt> QuarticDerivativeTable(const std::vector<double>& taus) {
  std::vector<QuarticDerivativeWeightsAt> w(taus.size());
  for (std::size_t t = 0; t < taus.size(); ++t) QuarticDerivativeWeights(taus[t], w[t].d1, w[t].d2);
  return w;
}

void ApproachCurvatureConstraints(const ApproachProblem& p, const double* z,
                                  const std::vector<QuarticDerivativeWeightsAt>& weights,
                                  double kappa_max, double* g, double* jac) {
  const std::array<Vec2, 5> control = p.Controls(z);
  std::array<std::array<Vec2, 5>, 4> e;
  ApproachJacobian(p, z, &e);
  const int nv = p.num_vars();
  for (std::size_t t = 0; t < weights.size(); ++t) {
    const double* d1 = weights[t].d1;
    const double* d2 = weights[t].d2;
    Vec2 b1, b2;
    for (int k = 0; k < 5; ++k) {
      b1 += control[k] * d1[k];
      b2 += control[k] * d2[k];
    }
    const double cr = Cross(b1, b2);
    const double n2 = SquaredNorm(b1);
    const double n3 = n2 * std::sqrt(n2);
    const double kappa = cr / n3;
    g[t] = kappa * kappa / (kappa_max * kappa_max) - 1.0;
    if (!jac) continue;
    for (int i = 0; i < nv; ++i) {
      Vec2 db1, db2;
      for (int k = 0; k < 5; ++k) {
        db1 += e[i][k] * d1[k];
        db2 += e[i][k] * d2[k];
      }
      const double dcr = Cross(db1, b2) + Cross(b1, db2);
      const double dn2 = 2.0 * Dot(b1, db1);
      const double dkappa = dcr / n3 - 1.5 * cr * dn2 / (n3 * n2);
      jac[t * nv + i] = 2.0 * kappa * dkappa / (kappa_max * kappa_max);
    }
  }
}

}  // namespace internal

namespace {

struct NloptData {
  const internal::ApproachProblem* problem;
  std::vector<double> taus;
  std::vector<internal::QuarticDerivativeWeightsAt> weights;  // at taus, computed once
  double kappa_max;
  double scale;  // objective scale
  int evaluations = 0;
};

double NloptObjective(unsigned n, const double* x, double* grad, void* data) {
  auto* d = static_cast<NloptData*>(data);
  ++d->evaluations;
  const double j = internal::ApproachObjective(*d->problem, x, grad);
  if (grad) {
    for (unsigned i = 0; i < n; ++i) grad[i] *= d->scale;
  }
  return j * d->scale;
}

void NloptConstraints(unsigned /*m*/, double* result, unsigned /*n*/, const double* x, double* grad,
                      void* data) {
  auto* d = static_cast<NloptData*>(data);
  internal::ApproachCurvatureConstraints(*d->problem, x, d->weights, d->kappa_max, result, grad);
}

struct ApproachSolution {
  std::vector<double> z;
  bool ok = false;  // solver produced finite numbers
  std::string note;
};

// SLSQP on the approach problem from `start`, curvature bound `kappa_eff` on the constraint grid.
ApproachSolution SolveWithNlopt(const internal::ApproachProblem& p, const std::vector<double>& lb,
                                const std::vector<double>& ub, std::vector<double> start,
                                double kappa_eff, const BezierPathOptions& o, int* evaluations) {
  const unsigned nv = static_cast<unsigned>(p.num_vars());
  NloptData data{&p, {}, {}, kappa_eff, 1.0};
  const int m = o.constraint_samples;
  for (int i = p.pinned_curvature ? 1 : 0; i <= m; ++i) data.taus.push_back(double(i) / m);
  data.weights = internal::QuarticDerivativeTable(data.taus);
  for (unsigned i = 0; i < nv; ++i) start[i] = std::clamp(start[i], lb[i], ub[i]);
  data.scale = 1.0 / std::max(1e-9, internal::ApproachObjective(p, start.data(), nullptr));
  ApproachSolution sol;
  try {
    nlopt::opt opt(nlopt::LD_SLSQP, nv);
    opt.set_lower_bounds(lb);
    opt.set_upper_bounds(ub);
    opt.set_min_objective(NloptObjective, &data);
    opt.add_inequality_mconstraint(NloptConstraints, &data,
                                   std::vector<double>(data.taus.size(), 1e-9));
    opt.set_xtol_rel(1e-9);
    opt.set_ftol_rel(1e-12);
    opt.set_maxeval(o.max_evaluations);
    double f = 0.0;
    try {
      const nlopt::result r = opt.optimize(start, f);
      sol.note = r > 0 ? "converged" : "nlopt code " + std::to_string(static_cast<int>(r));
    } catch (const nlopt::roundoff_limited&) {
      sol.note = "roundoff limited";  // start holds the best point found
    }
    sol.z = start;
    sol.ok = std::all_of(start.begin(), start.end(), [](double v) { return std::isfinite(v); });
  } catch (const std::exception& ex) {
    sol.note = std::string("nlopt failed: ") + ex.what();
  }
  *evaluations += data.evaluations;
  return sol;
}

// Exit quintic for the handle alpha: the (rho, beta, gamma) minimiser with beta >= beta_min,
// gamma >= 0, found by enumerating the active sets of the two bounds (exact for this convex QP).
// A = (E^T Q E) does not depend on alpha and is computed once; b and J(base) per alpha.
struct ExitCandidate {
  std::array<Vec2, 6> control;  // Q_0..Q_5 (valid when `found`)
  bool found = false;
  double energy = std::numeric_limits<double>::infinity();
  BezierCurve Curve() const { return BezierCurve{{control.begin(), control.end()}}; }
};

class ExitSolver {
 public:
  ExitSolver(const Vec2& pc, const Vec2& u, double kappa_c, const Vec2& d, const Vec2& hd,
             double beta_min, std::vector<double> q5)
      : pc_(pc),
        u_(u),
        m_(Perp(u)),
        d_(d),
        kappa_c_(kappa_c),
        beta_min_(beta_min),
        q_(std::move(q5)) {
    dirs_[0] = {Vec2{}, Vec2{}, u, Vec2{}, Vec2{}, Vec2{}};    // rho
    dirs_[1] = {Vec2{}, Vec2{}, Vec2{}, -hd, -hd, Vec2{}};     // beta
    dirs_[2] = {Vec2{}, Vec2{}, Vec2{}, -hd, Vec2{}, Vec2{}};  // gamma
    for (int i = 0; i < 3; ++i) {
      for (int l = 0; l < 6; ++l) {
        Vec2 acc;
        for (int k = 0; k < 6; ++k) acc += dirs_[i][k] * q_[k * 6 + l];
        qe_[i][l] = acc;  // sum_k Q_kl E_ik
      }
    }
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < 3; ++j) {
        double aij = 0.0;
        for (int l = 0; l < 6; ++l) aij += Dot(qe_[i][l], dirs_[j][l]);
        a_(i, j) = aij;
      }
    }
    const Eigen::Matrix3d a3 = a_;
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(a3);
    a_ok_ = ldlt.info() == Eigen::Success && ldlt.isPositive() && a3.determinant() > 0.0;
    if (a_ok_) a_inv_ = a3.inverse();
  }

  ExitCandidate Solve(double alpha) const {
    const double sigma = 1.25 * kappa_c_ * alpha * alpha;
    const std::array<Vec2, 6> base{pc_, pc_ + u_ * alpha, pc_ + u_ * alpha + m_ * sigma, d_, d_,
                                   d_};
    SmallVec b(3);
    for (int i = 0; i < 3; ++i) {
      double bi = 0.0;
      for (int l = 0; l < 6; ++l) bi += Dot(qe_[i][l], base[l]);
      b(i) = bi;
    }
    const double j0 = Energy(q_, base);
    ExitCandidate best;
    SmallVec best_z;
    if (a_ok_) {  // fast path: the unconstrained minimiser z = -A^-1 b, J = j0 + b.z
      const Eigen::Vector3d z = -(a_inv_ * Eigen::Vector3d(b(0), b(1), b(2)));
      if (z(1) >= beta_min_ && z(2) >= 0.0) {
        best.energy = j0 + b(0) * z(0) + b(1) * z(1) + b(2) * z(2);
        best_z = SmallVec(3);
        best_z << z(0), z(1), z(2);
      }
    }
    for (int mask = best_z.size() == 3 ? 4 : 0; mask < 4; ++mask) {
      const std::array<bool, 4> fixed{false, (mask & 1) != 0, (mask & 2) != 0, false};
      SmallVec fv = SmallVec::Zero(3);
      fv(1) = beta_min_;
      SmallVec z;
      if (!SolveReduced(a_, b, fixed, fv, &z)) continue;
      if (z(1) < beta_min_ - 1e-12 || z(2) < -1e-12) continue;
      const double j = QuadraticValue(j0, a_, b, z);
      if (j < best.energy) {
        best.energy = j;
        best_z = z;
      }
      if (mask == 0) break;  // the unconstrained minimiser is feasible: it is the optimum
    }
    if (best_z.size() == 3) {
      best.found = true;
      best.control = base;
      for (int i = 0; i < 3; ++i) {
        for (int k = 0; k < 6; ++k) best.control[k] += dirs_[i][k] * best_z(i);
      }
    }
    return best;
  }

 private:
  Vec2 pc_, u_, m_, d_;
  double kappa_c_, beta_min_;
  std::vector<double> q_;
  std::array<std::array<Vec2, 6>, 3> dirs_;
  std::array<std::array<Vec2, 6>, 3> qe_;
  SmallMat a_ = SmallMat::Zero(3, 3);
  Eigen::Matrix3d a_inv_ = Eigen::Matrix3d::Zero();
  bool a_ok_ = false;
};

}  // namespace

BezierPathResult PlanBezierPath(const BezierPathRequest& req, const BezierPathOptions& o) {
  BezierPathResult res;
  // validate
  if (const auto errors = o.Validate(); !errors.empty()) {
    res.message = "invalid options: " + errors.front();
    return res;
  }
  if (!IsFinite(req.start) || !IsFinite(req.conflict_point) || !IsFinite(req.destination) ||
      !std::isfinite(req.start_heading) || !std::isfinite(req.exit_heading) ||
      (req.initial_curvature && !std::isfinite(*req.initial_curvature)) ||
      (req.conflict_heading && !std::isfinite(*req.conflict_heading))) {
    res.message = "non-finite input";
    return res;
  }
  const double chord = Distance(req.start, req.conflict_point);
  const double exit_chord = Distance(req.conflict_point, req.destination);
  if (chord < 1e-6 || exit_chord < 1e-6) {
    res.message = "P_0, P_c and D must be distinct";
    return res;
  }

  internal::ApproachProblem p;
  p.p0 = req.start;
  p.h0 = Heading(req.start_heading);
  p.pc = req.conflict_point;
  p.u = req.conflict_heading ? Heading(*req.conflict_heading)
                             : (req.destination - req.conflict_point) / exit_chord;
  p.pinned_curvature = req.initial_curvature;
  p.q = BezierEnergyMatrix(4, o.w_velocity, o.w_acceleration, o.w_jerk);
  const double handle_min = o.min_handle_fraction * chord;
  const double kmax = o.max_curvature;
  if (req.initial_curvature && std::abs(*req.initial_curvature) > kmax) {
    res.status = PathStatus::kInfeasible;
    res.message = "initial curvature exceeds max_curvature";
    return res;
  }

  // closed form
  std::vector<double> z;
  if (!p.pinned_curvature) {
    AffineCurve c;
    c.base = {p.p0, p.p0, Vec2{}, p.pc, p.pc};  // P_2 = (z_1, z_2) absolute
    c.dirs = {{Vec2{}, p.h0, Vec2{}, Vec2{}, Vec2{}},
              {Vec2{}, Vec2{}, Vec2{1.0, 0.0}, Vec2{}, Vec2{}},
              {Vec2{}, Vec2{}, Vec2{0.0, 1.0}, Vec2{}, Vec2{}},
              {Vec2{}, Vec2{}, Vec2{}, -p.u, Vec2{}}};
    SmallMat a;
    SmallVec b, zz;
    QuadraticTerms(p.q, c, &a, &b);
    if (SolveReduced(a, b, {false, false, false, false}, SmallVec::Zero(4), &zz)) {
      z.assign(zz.data(), zz.data() + 4);
    }
  } else {
    // for fixed mu: (a, lambda) from a 2x2 solve (A factorised once); mu by a 1-D search
    const double k = (4.0 / 3.0) * *p.pinned_curvature;
    const Vec2 n0 = Perp(p.h0);
    const AffineQp<5, 2> qp(
        p.q, {{{Vec2{}, Vec2{}, p.h0, Vec2{}, Vec2{}}, {Vec2{}, Vec2{}, Vec2{}, -p.u, Vec2{}}}});
    Eigen::Vector2d zz;
    auto reduced = [&](double mu) {
      return qp.Solve({p.p0, p.p0 + p.h0 * mu, p.p0 + n0 * (k * mu * mu), p.pc, p.pc}, &zz);
    };
    if (qp.ok()) {
      const double mu = MinimiseScalar(reduced, handle_min, 2.0 * chord, 12, 24);
      const double j = reduced(mu);
      if (std::isfinite(j) && zz.allFinite()) z = {mu, zz(0), zz(1)};
    }
  }

  const int nv = p.num_vars();
  auto handles_ok = [&](const std::vector<double>& zv) {
    return zv.size() == static_cast<std::size_t>(nv) && zv[0] >= handle_min &&
           zv[nv - 1] >= handle_min;
  };
  CurvatureScan scan;
  bool accepted = false;
  if (!z.empty()) {
    scan = ScanCurvature(p.Curve(z.data()), o.check_samples);
    accepted = handles_ok(z) && scan.max_abs <= kmax;
  }
  std::string note = "closed form";
  if (!accepted) {
    // NLopt: bounds on the handles and the curvature constraints, then a re-check on the fine
    // grid; the bound is tightened when the answer violates it between constraint samples
    std::vector<double> lb(nv), ub(nv);
    lb[0] = handle_min;
    ub[0] = 2.0 * chord;
    lb[nv - 1] = handle_min;
    ub[nv - 1] = 2.0 * chord;
    if (p.pinned_curvature) {
      lb[1] = -2.0 * chord;
      ub[1] = 3.0 * chord;
    } else {
      lb[1] = std::min(p.p0.x, p.pc.x) - 2.0 * chord;
      ub[1] = std::max(p.p0.x, p.pc.x) + 2.0 * chord;
      lb[2] = std::min(p.p0.y, p.pc.y) - 2.0 * chord;
      ub[2] = std::max(p.p0.y, p.pc.y) + 2.0 * chord;
    }
    std::vector<double> start = z;
    if (start.empty()) {  // closed form singular: start from evenly spread handles
      const Vec2 mid = (p.p0 + p.pc) * 0.5;
      start = p.pinned_curvature ? std::vector<double>{chord / 4, chord / 2, chord / 4}
                                 : std::vector<double>{chord / 4, mid.x, mid.y, chord / 4};
    }
    res.method = PathMethod::kNlopt;
    std::vector<double> best_z;
    CurvatureScan best_scan{std::numeric_limits<double>::infinity(), 0.0};
    for (double margin : {1.0, 0.97, 0.92, 0.85}) {
      const ApproachSolution sol =
          SolveWithNlopt(p, lb, ub, start, kmax * margin, o, &res.evaluations);
      if (!sol.ok) {
        note = sol.note;
        continue;
      }
      const CurvatureScan s = ScanCurvature(p.Curve(sol.z.data()), o.check_samples);
      note = "nlopt " + sol.note;
      if (handles_ok(sol.z) && s.max_abs < best_scan.max_abs) {
        best_z = sol.z;
        best_scan = s;
      }
      if (handles_ok(sol.z) && s.max_abs <= kmax) break;
    }
    if (best_z.empty()) {
      res.status = PathStatus::kInfeasible;
      res.message = "no approach found: " + note;
      return res;
    }
    z = best_z;
    scan = best_scan;
  }

  // approach result
  res.approach = p.Curve(z.data());
  res.objective = Energy(p.q, res.approach.control);
  res.mu = z[0];
  res.lambda = z[nv - 1];
  res.approach_max_curvature = scan.max_abs;
  res.conflict_curvature = scan.at_end;

  // exit segment: G2 at P_c, heading h_D and zero curvature at D
  const std::vector<double> q5 = BezierEnergyMatrix(5, o.w_velocity, o.w_acceleration, o.w_jerk);
  const Vec2 hd = Heading(req.exit_heading);
  const double beta_min = o.min_handle_fraction * exit_chord;
  const ExitSolver exit_solver(p.pc, p.u, scan.at_end, req.destination, hd, beta_min, q5);
  // the handle alpha: the one whose energy-minimising exit asks for the least curvature rate
  // (steering rate per unit speed). The arrival heading points at D, so the exit is an S-bend;
  // minimising the energy alone lets it unwind within a metre of P_c, which no steering can
  // follow at a crossing speed.
  auto curvature_rate = [&](double a) {
    const ExitCandidate c = exit_solver.Solve(a);
    if (!c.found) return std::numeric_limits<double>::infinity();
    // |dkappa/ds| by differences of kappa over the arc length |B'| dtau (fixed-size power basis:
    // the same numbers as BezierCurve::Derivative + PowerCoefficients, without allocation)
    const std::array<Vec2, 5> b1 = DerivativeControl(c.control);
    const std::array<Vec2, 5> d1 = PowerCoefficients(b1);
    const std::array<Vec2, 4> d2 = PowerCoefficients(DerivativeControl(b1));
    constexpr int kN = 20;
    double worst = 0.0, k_prev = 0.0;
    for (int i = 0; i <= kN; ++i) {
      const double tau = static_cast<double>(i) / kN;
      const Vec2 v = EvaluatePower(d1, tau);
      const double speed = Norm(v);
      const double k =
          speed > 1e-12 ? Cross(v, EvaluatePower(d2, tau)) / (speed * speed * speed) : 0.0;
      if (i > 0 && speed > 1e-12) worst = std::max(worst, std::abs(k - k_prev) / (speed / kN));
      k_prev = k;
    }
    return worst;
  };
  const double alpha_lo = std::max(beta_min, 0.1 * exit_chord);
  const double alpha = MinimiseScalar(curvature_rate, alpha_lo, exit_chord, 6, 12);
  ExitCandidate ex = exit_solver.Solve(alpha);
  if (!ex.found) {
    res.status = PathStatus::kInfeasible;
    res.message = "no exit segment found";
    return res;
  }
  res.exit = ex.Curve();
  res.exit_max_curvature = ScanCurvature(res.exit, o.check_samples).max_abs;
  if (res.exit_max_curvature > kmax) {
    // that handle bends the exit past kappa_max (an exit from a P_c early in the turn must
    // unwind the approach's curvature): the handle of a grid that keeps kappa <= kappa_max
    // with the least curvature rate, else the one with the least curvature
    constexpr int kHandles = 16;
    double best_rate = std::numeric_limits<double>::infinity();
    double best_kappa = res.exit_max_curvature;
    for (int i = 0; i <= kHandles; ++i) {
      const double a = alpha_lo + (exit_chord - alpha_lo) * i / kHandles;
      const ExitCandidate c = exit_solver.Solve(a);
      if (!c.found) continue;
      const BezierCurve curve = c.Curve();
      const double k = ScanCurvature(curve, o.check_samples).max_abs;
      const double rate = k <= kmax ? curvature_rate(a) : std::numeric_limits<double>::infinity();
      if (rate < best_rate || (!std::isfinite(best_rate) && k < best_kappa)) {
        best_rate = rate;
        best_kappa = k;
        res.exit = curve;
        res.exit_max_curvature = k;
      }
    }
  }
  res.max_curvature = std::max(res.approach_max_curvature, res.exit_max_curvature);

  // path: approach then exit, stations continuous
  res.path = res.approach.ToPath(o.path_samples);
  res.conflict_station = res.path.length();
  res.path.Append(res.exit.ToPath(o.path_samples));

  std::ostringstream msg;
  msg.precision(4);
  if (res.approach_max_curvature > kmax) {
    res.status = PathStatus::kCurvatureBound;
    msg << "approach max |kappa| " << res.approach_max_curvature << " > " << kmax << " (" << note
        << ")";
  } else if (res.exit_max_curvature > kmax) {
    res.status = PathStatus::kCurvatureBound;
    msg << "exit segment max |kappa| " << res.exit_max_curvature << " > " << kmax;
  } else {
    res.status = PathStatus::kOk;
    msg << note;
  }
  res.message = msg.str();
  return res;
}

}  // namespace turnlab::planner
