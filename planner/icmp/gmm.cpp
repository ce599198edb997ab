#include "planner/icmp/gmm.h"

#include <yaml-cpp/yaml.h>

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"
#include "common/numbers.h"

namespace turnlab::planner {
namespace {

constexpr double kLog2Pi = 1.8378770664093454835606594728112353;  // log(2 pi)
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kWeightSumTolerance = 1e-9;
constexpr double kSymmetryTolerance = 1e-10;  // relative to the largest |entry|

std::string Join(const std::vector<std::string>& parts) {
  std::string s;
  for (const auto& p : parts) s += (s.empty() ? "" : "; ") + p;
  return s;
}

// log(sum_k exp(x_k)) without overflow or underflow; -inf for an empty or all -inf input.
double LogSumExp(const double* x, int n) {
  double m = -kInf;
  for (int i = 0; i < n; ++i) m = std::max(m, x[i]);
  if (!std::isfinite(m)) return m;
  double s = 0.0;
  for (int i = 0; i < n; ++i) s += std::exp(x[i] - m);
  return m + std::log(s);
}

// Lower Cholesky factor of a symmetric matrix and log det; false when not positive definite.
bool CholeskyLower(const Eigen::MatrixXd& a, Eigen::MatrixXd* l, double* log_det) {
  Eigen::LLT<Eigen::MatrixXd> llt(a);
  if (llt.info() != Eigen::Success) return false;
  *l = llt.matrixL();
  const auto diag = l->diagonal().array();
  if (!(diag > 0.0).all() || !l->allFinite()) return false;
  *log_det = 2.0 * diag.log().sum();
  return true;
}

// "" when `cov` (n x n) is finite, symmetric and positive definite, else what is wrong.
std::string CovarianceProblem(const Eigen::MatrixXd& cov, int n) {
  if (cov.rows() != n || cov.cols() != n) {
    return "is " + std::to_string(cov.rows()) + " x " + std::to_string(cov.cols()) + ", expected " +
           std::to_string(n) + " x " + std::to_string(n);
  }
  if (!cov.allFinite()) return "has a non-finite entry";
  const double scale = cov.cwiseAbs().maxCoeff();
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      if (std::abs(cov(i, j) - cov(j, i)) > kSymmetryTolerance * scale) {
        return "not symmetric: entry (" + std::to_string(i) + ", " + std::to_string(j) +
               ") = " + FormatG(cov(i, j), 17) + " but (" + std::to_string(j) + ", " +
               std::to_string(i) + ") = " + FormatG(cov(j, i), 17);
      }
    }
  }
  Eigen::MatrixXd l;
  double log_det;
  if (!CholeskyLower(cov, &l, &log_det)) return "not positive definite";
  return "";
}

std::string WeightProblem(double w) {
  if (!(std::isfinite(w) && w >= 0.0 && w <= 1.0))
    return FormatG(w, 17) + ", expected a number in [0, 1]";
  return "";
}

std::string WeightSumProblem(const std::vector<double>& weights) {
  const double sum = std::accumulate(weights.begin(), weights.end(), 0.0);
  if (!(std::abs(sum - 1.0) <= kWeightSumTolerance)) {
    return "weights sum to " + FormatG(sum, 17) + ", expected 1";
  }
  return "";
}

void RequireValid(const GaussianMixture& model, const char* function) {
  const auto errors = CheckGmm(model);
  if (!errors.empty()) throw std::invalid_argument(std::string(function) + ": " + Join(errors));
}

void RequireOneDimensional(const GaussianMixture& model, const char* function) {
  const int k = model.components();
  bool ok = k > 0 && static_cast<int>(model.means.size()) == k &&
            static_cast<int>(model.covariances.size()) == k;
  for (int i = 0; ok && i < k; ++i) {
    ok = model.means[i].size() == 1 && model.covariances[i].rows() == 1 &&
         model.covariances[i].cols() == 1 && model.covariances[i](0, 0) > 0.0 &&
         std::isfinite(model.covariances[i](0, 0)) && std::isfinite(model.means[i](0)) &&
         model.weights[i] >= 0.0;
  }
  if (!ok) {
    throw std::invalid_argument(std::string(function) +
                                ": expected a one-dimensional mixture with positive variances");
  }
}

// ---------------------------------------------------------------------------------------------
// EM on standardised data y (N x D)

struct EmParams {
  std::vector<double> weights;
  std::vector<Eigen::VectorXd> means;
  std::vector<Eigen::MatrixXd> covariances;
};

struct EmRun {
  EmParams params;
  double mean_log_likelihood = -kInf;
  int iterations = 0;
  bool converged = false;
};

// E step: log_p(n, k) = log w_k + log N(y_n | mu_k, Sigma_k), lse(n) = log p(y_n); returns the
// mean log-likelihood, or NaN when a covariance is not positive definite.
double EStep(const Eigen::MatrixXd& y, const EmParams& p, Eigen::MatrixXd& log_p,
             Eigen::VectorXd& lse) {
  const int n = static_cast<int>(y.rows()), d = static_cast<int>(y.cols());
  const int k_count = static_cast<int>(p.weights.size());
  log_p.resize(n, k_count);
  Eigen::MatrixXd l, diff;
  for (int k = 0; k < k_count; ++k) {
    double log_det;
    if (!CholeskyLower(p.covariances[k], &l, &log_det)) return std::nan("");
    diff = (y.rowwise() - p.means[k].transpose()).transpose();  // D x N
    l.triangularView<Eigen::Lower>().solveInPlace(diff);
    const double c = std::log(p.weights[k]) - 0.5 * (d * kLog2Pi + log_det);
    log_p.col(k) = (c - 0.5 * diff.colwise().squaredNorm().array()).transpose().matrix();
  }
  lse.resize(n);
  Eigen::VectorXd row(k_count);
  for (int i = 0; i < n; ++i) {
    row = log_p.row(i).transpose();
    lse(i) = LogSumExp(row.data(), k_count);
  }
  return lse.mean();
}

// M step from responsibilities r (N x K, rows summing to 1). A component left with (almost) no
// responsibility is re-seeded at a random sample with unit (standardised) covariance.
void MStep(const Eigen::MatrixXd& y, const Eigen::MatrixXd& r, double reg, RandomStream& rng,
           EmParams& p) {
  const int n = static_cast<int>(y.rows()), d = static_cast<int>(y.cols());
  const int k_count = static_cast<int>(r.cols());
  p.weights.resize(k_count);
  p.means.resize(k_count);
  p.covariances.resize(k_count);
  const Eigen::MatrixXd reg_i = reg * Eigen::MatrixXd::Identity(d, d);
  Eigen::MatrixXd diff;
  double total = 0.0;
  for (int k = 0; k < k_count; ++k) {
    const double nk = r.col(k).sum();
    if (!(nk > 1e-8)) {
      p.means[k] = y.row(static_cast<Eigen::Index>(rng.Index(n))).transpose();
      p.covariances[k] = Eigen::MatrixXd::Identity(d, d) + reg_i;
      p.weights[k] = 1.0 / n;
      total += p.weights[k];
      continue;
    }
    p.means[k] = y.transpose() * r.col(k) / nk;
    diff = y.rowwise() - p.means[k].transpose();
    Eigen::MatrixXd cov =
        diff.transpose() * (diff.array().colwise() * r.col(k).array()).matrix() / nk;
    cov = 0.5 * (cov + cov.transpose()) + reg_i;  // exactly symmetric
    p.covariances[k] = std::move(cov);
    p.weights[k] = nk;
    total += nk;
  }
  for (double& w : p.weights) w /= total;
}

double SquaredDistance(const Eigen::MatrixXd& y, int i, const Eigen::MatrixXd& centres, int c) {
  return (y.row(i) - centres.row(c)).squaredNorm();
}

// k-means++ seeding and Lloyd iterations; returns one-hot responsibilities (N x K).
Eigen::MatrixXd KMeansPlusPlus(const Eigen::MatrixXd& y, int k_count, int lloyd_iterations,
                               RandomStream& rng) {
  const int n = static_cast<int>(y.rows()), d = static_cast<int>(y.cols());
  Eigen::MatrixXd centres(k_count, d);
  centres.row(0) = y.row(static_cast<Eigen::Index>(rng.Index(n)));
  Eigen::VectorXd d2(n);
  for (int i = 0; i < n; ++i) d2(i) = SquaredDistance(y, i, centres, 0);
  for (int c = 1; c < k_count; ++c) {
    // next centre drawn with probability proportional to the squared distance
    const double total = d2.sum();
    int pick = n - 1;
    if (total > 0.0) {
      const double u = rng.Uniform() * total;
      double cum = 0.0;
      for (int i = 0; i < n; ++i) {
        cum += d2(i);
        if (u < cum) {
          pick = i;
          break;
        }
      }
    } else {
      pick = static_cast<int>(rng.Index(n));
    }
    centres.row(c) = y.row(pick);
    for (int i = 0; i < n; ++i) d2(i) = std::min(d2(i), SquaredDistance(y, i, centres, c));
  }
  std::vector<int> label(n, -1);
  for (int it = 0; it <= lloyd_iterations; ++it) {
    bool changed = false;
    for (int i = 0; i < n; ++i) {
      int best = 0;
      double best_d = SquaredDistance(y, i, centres, 0);
      for (int c = 1; c < k_count; ++c) {
        const double dc = SquaredDistance(y, i, centres, c);
        if (dc < best_d) {
          best_d = dc;
          best = c;
        }
      }
      changed |= label[i] != best;
      label[i] = best;
    }
    if (!changed || it == lloyd_iterations) break;
    Eigen::MatrixXd sums = Eigen::MatrixXd::Zero(k_count, d);
    std::vector<int> counts(k_count, 0);
    for (int i = 0; i < n; ++i) {
      sums.row(label[i]) += y.row(i);
      ++counts[label[i]];
    }
    for (int c = 0; c < k_count; ++c) {
      if (counts[c] > 0) centres.row(c) = sums.row(c) / counts[c];  // empty: keep the centre
    }
  }
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n, k_count);
  for (int i = 0; i < n; ++i) r(i, label[i]) = 1.0;
  return r;
}

// One EM run from a k-means++ start; mean_log_likelihood stays -inf when it failed.
EmRun RunEm(const Eigen::MatrixXd& y, int k_count, const GmmFitOptions& o, RandomStream& rng) {
  EmRun run;
  Eigen::MatrixXd r = KMeansPlusPlus(y, k_count, o.kmeans_iterations, rng);
  Eigen::MatrixXd log_p;
  Eigen::VectorXd lse;
  MStep(y, r, o.regularization, rng, run.params);
  double ll = EStep(y, run.params, log_p, lse);
  if (std::isnan(ll)) return run;
  for (int it = 1; it <= o.max_iterations; ++it) {
    r = (log_p.colwise() - lse).array().exp().matrix();
    MStep(y, r, o.regularization, rng, run.params);
    const double ll_new = EStep(y, run.params, log_p, lse);
    if (std::isnan(ll_new)) return EmRun{};
    run.iterations = it;
    const bool done = ll_new - ll < o.tolerance;
    ll = ll_new;
    if (done) {
      run.converged = true;
      break;
    }
  }
  run.mean_log_likelihood = ll;
  return run;
}

int FreeParameters(int k, int d) { return (k - 1) + k * d + k * d * (d + 1) / 2; }

}  // namespace

// ---------------------------------------------------------------------------------------------

std::vector<std::string> CheckGmm(const GaussianMixture& model) {
  std::vector<std::string> errors;
  const int k_count = model.components();
  if (k_count == 0) return {"weights: no components"};
  if (static_cast<int>(model.means.size()) != k_count) {
    errors.push_back("means has " + std::to_string(model.means.size()) + " entries, expected " +
                     std::to_string(k_count) + " (one per weight)");
  }
  if (static_cast<int>(model.covariances.size()) != k_count) {
    errors.push_back("covariances has " + std::to_string(model.covariances.size()) +
                     " entries, expected " + std::to_string(k_count) + " (one per weight)");
  }
  if (!errors.empty()) return errors;
  const int d = model.dimension();
  if (d == 0) return {"means[0] is empty"};
  if (!model.dims.empty() && static_cast<int>(model.dims.size()) != d) {
    errors.push_back("dims has " + std::to_string(model.dims.size()) + " names, expected " +
                     std::to_string(d));
  }
  for (int k = 0; k < k_count; ++k) {
    const std::string idx = "[" + std::to_string(k) + "]";
    if (const auto e = WeightProblem(model.weights[k]); !e.empty()) {
      errors.push_back("weights" + idx + " = " + e);
    }
    if (model.means[k].size() != d) {
      errors.push_back("means" + idx + " has " + std::to_string(model.means[k].size()) +
                       " entries, expected " + std::to_string(d));
    } else if (!model.means[k].allFinite()) {
      errors.push_back("means" + idx + " has a non-finite entry");
    }
    if (const auto e = CovarianceProblem(model.covariances[k], d); !e.empty()) {
      errors.push_back("covariances" + idx + ": " + e);
    }
  }
  if (const auto e = WeightSumProblem(model.weights); !e.empty()) errors.push_back(e);
  return errors;
}

GmmFit FitGmm(const Eigen::MatrixXd& data, const GmmFitOptions& options, RandomStream& rng,
              const std::vector<std::string>& dims) {
  if (const auto errors = ValidateFields(options); !errors.empty()) {
    throw std::invalid_argument("FitGmm: " + Join(errors));
  }
  const int n = static_cast<int>(data.rows()), d = static_cast<int>(data.cols());
  int k_lo = options.min_components, k_hi = options.max_components;
  if (options.components > 0) k_lo = k_hi = options.components;
  if (k_lo > k_hi) {
    throw std::invalid_argument("FitGmm: min_components = " + std::to_string(k_lo) +
                                " exceeds max_components = " + std::to_string(k_hi));
  }
  if (d < 1 || n < std::max(2, k_hi)) {
    throw std::invalid_argument("FitGmm: data is " + std::to_string(n) + " x " + std::to_string(d) +
                                ", expected at least max(2, " + std::to_string(k_hi) +
                                ") rows and one column");
  }
  if (!data.allFinite()) throw std::invalid_argument("FitGmm: data has a non-finite entry");
  if (!dims.empty() && static_cast<int>(dims.size()) != d) {
    throw std::invalid_argument("FitGmm: " + std::to_string(dims.size()) + " dims for " +
                                std::to_string(d) + " columns");
  }

  // standardise each column (a constant column keeps unit scale)
  const Eigen::RowVectorXd centre = data.colwise().mean();
  Eigen::RowVectorXd scale =
      ((data.rowwise() - centre).colwise().squaredNorm() / n).array().sqrt().matrix();
  for (int j = 0; j < d; ++j) {
    if (!(scale(j) > 0.0) || !std::isfinite(scale(j))) scale(j) = 1.0;
  }
  const Eigen::MatrixXd y = (data.rowwise() - centre).array().rowwise() / scale.array();
  const double log_jacobian = scale.array().log().sum();  // log p(x) = log p(y) - this

  GmmFit fit;
  EmRun best_overall;
  for (int k = k_lo; k <= k_hi; ++k) {
    EmRun best;
    for (int r = 0; r < options.restarts; ++r) {
      EmRun run = RunEm(y, k, options, rng);
      if (run.mean_log_likelihood > best.mean_log_likelihood) best = std::move(run);
    }
    if (!std::isfinite(best.mean_log_likelihood)) {
      throw std::runtime_error("FitGmm: every EM run with " + std::to_string(k) +
                               " components hit a singular covariance; raise regularization");
    }
    GmmCandidateScore score;
    score.components = k;
    score.mean_log_likelihood = best.mean_log_likelihood - log_jacobian;
    score.bic = -2.0 * n * score.mean_log_likelihood + FreeParameters(k, d) * std::log(n);
    fit.scores.push_back(score);
    if (score.bic < fit.bic) {
      fit.bic = score.bic;
      fit.mean_log_likelihood = score.mean_log_likelihood;
      fit.iterations = best.iterations;
      fit.converged = best.converged;
      best_overall = std::move(best);
    }
  }

  // back to data units: x = centre + scale .* y
  GaussianMixture& m = fit.model;
  m.dims = dims;
  m.weights = best_overall.params.weights;
  const Eigen::VectorXd s = scale.transpose();
  for (std::size_t k = 0; k < m.weights.size(); ++k) {
    m.means.push_back(centre.transpose() + s.cwiseProduct(best_overall.params.means[k]));
    Eigen::MatrixXd cov = s.asDiagonal() * best_overall.params.covariances[k] * s.asDiagonal();
    m.covariances.push_back(0.5 * (cov + cov.transpose()));
  }
  return fit;
}

// ---------------------------------------------------------------------------------------------
// conditioning, eqs. 7-11

GmmConditioner::GmmConditioner(const GaussianMixture& model, std::vector<int> input_dims,
                               std::vector<int> output_dims)
    : input_dims_(std::move(input_dims)), output_dims_(std::move(output_dims)) {
  RequireValid(model, "GmmConditioner");
  const int d = model.dimension();
  const int ni = static_cast<int>(input_dims_.size()), no = static_cast<int>(output_dims_.size());
  if (ni == 0 || no == 0) {
    throw std::invalid_argument("GmmConditioner: input_dims and output_dims must be non-empty");
  }
  if (ni > kMaxInputs) {
    throw std::invalid_argument("GmmConditioner: " + std::to_string(ni) +
                                " input dimensions, at most " + std::to_string(kMaxInputs));
  }
  std::vector<int> seen(d, 0);
  for (const int i : input_dims_) {
    if (i < 0 || i >= d || seen[i]++) {
      throw std::invalid_argument("GmmConditioner: input dimension " + std::to_string(i) +
                                  " is out of range [0, " + std::to_string(d) + ") or repeated");
    }
  }
  for (const int o : output_dims_) {
    if (o < 0 || o >= d || seen[o]++) {
      throw std::invalid_argument("GmmConditioner: output dimension " + std::to_string(o) +
                                  " is out of range [0, " + std::to_string(d) +
                                  ") or repeated or also an input");
    }
  }
  if (!model.dims.empty()) {
    for (const int o : output_dims_) output_names_.push_back(model.dims[o]);
  }

  for (int k = 0; k < model.components(); ++k) {
    const Eigen::VectorXd& mu = model.means[k];
    const Eigen::MatrixXd& cov = model.covariances[k];
    Component c;
    // eqs. 7-8: split mean and covariance into input and output blocks
    c.mean_in = mu(input_dims_);
    c.mean_out = mu(output_dims_);
    const Eigen::MatrixXd s_ii = cov(input_dims_, input_dims_);
    const Eigen::MatrixXd s_io = cov(input_dims_, output_dims_);
    const Eigen::MatrixXd s_oo = cov(output_dims_, output_dims_);
    double log_det;
    if (!CholeskyLower(s_ii, &c.chol_in, &log_det)) {
      throw std::invalid_argument("GmmConditioner: input block of covariances[" +
                                  std::to_string(k) + "] is not positive definite");
    }
    // Sigma_oi Sigma_ii^-1 = (Sigma_ii^-1 Sigma_io)^T
    Eigen::MatrixXd solved = s_io;
    c.chol_in.triangularView<Eigen::Lower>().solveInPlace(solved);
    c.chol_in.transpose().triangularView<Eigen::Upper>().solveInPlace(solved);
    c.gain = solved.transpose();
    // eq. 9: Sigma_o|i = Sigma_oo - Sigma_oi Sigma_ii^-1 Sigma_io
    Eigen::MatrixXd cond = s_oo - c.gain * s_io;
    c.cov_out = 0.5 * (cond + cond.transpose());
    c.log_weight = std::log(model.weights[k]) - 0.5 * (ni * kLog2Pi + log_det);
    components_.push_back(std::move(c));
  }
}

void GmmConditioner::Condition(const Eigen::VectorXd& input, GaussianMixture* out) const {
  const int ni = static_cast<int>(input_dims_.size());
  if (input.size() != ni) {
    throw std::invalid_argument("GmmConditioner::Condition: input has " +
                                std::to_string(input.size()) + " entries, expected " +
                                std::to_string(ni));
  }
  if (!input.allFinite()) {
    throw std::invalid_argument("GmmConditioner::Condition: input has a non-finite entry");
  }
  const int k_count = static_cast<int>(components_.size());
  out->dims = output_names_;
  out->weights.resize(k_count);
  out->means.resize(k_count);
  out->covariances.resize(k_count);
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, kMaxInputs, 1> diff(ni);  // on the stack
  for (int k = 0; k < k_count; ++k) {
    const Component& c = components_[k];
    diff = input - c.mean_in;
    // eq. 10: mu_o|i = mu_o + Sigma_oi Sigma_ii^-1 (I - mu_i)
    out->means[k] = c.mean_out;
    out->means[k].noalias() += c.gain * diff;
    out->covariances[k] = c.cov_out;  // eq. 9
    // eq. 11 numerator in log space: log w_k + log N(I | mu_k,i, Sigma_k,i)
    c.chol_in.triangularView<Eigen::Lower>().solveInPlace(diff);
    out->weights[k] = c.log_weight - 0.5 * diff.squaredNorm();
  }
  const double lse = LogSumExp(out->weights.data(), k_count);
  for (double& w : out->weights) w = std::exp(w - lse);
}

GaussianMixture GmmConditioner::Condition(const Eigen::VectorXd& input) const {
  GaussianMixture out;
  Condition(input, &out);
  return out;
}

GaussianMixture ConditionGmm(const GaussianMixture& model, const std::vector<int>& input_dims,
                             const std::vector<int>& output_dims, const Eigen::VectorXd& input) {
  return GmmConditioner(model, input_dims, output_dims).Condition(input);
}

// ---------------------------------------------------------------------------------------------
// moments, densities, quantiles, samples

Eigen::VectorXd GmmMean(const GaussianMixture& model) {
  if (model.components() == 0 || model.means.size() != model.weights.size()) {
    throw std::invalid_argument("GmmMean: empty or inconsistent mixture");
  }
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(model.dimension());
  for (int k = 0; k < model.components(); ++k) mean += model.weights[k] * model.means[k];
  return mean;
}

double GmmLogDensity(const GaussianMixture& model, const Eigen::VectorXd& x) {
  const int k_count = model.components(), d = model.dimension();
  if (k_count == 0 || static_cast<int>(model.covariances.size()) != k_count || x.size() != d) {
    throw std::invalid_argument("GmmLogDensity: x has " + std::to_string(x.size()) +
                                " entries for a mixture of dimension " + std::to_string(d));
  }
  std::vector<double> terms(k_count);
  Eigen::MatrixXd l;
  Eigen::VectorXd z;
  for (int k = 0; k < k_count; ++k) {
    double log_det;
    if (!CholeskyLower(model.covariances[k], &l, &log_det)) {
      throw std::invalid_argument("GmmLogDensity: covariances[" + std::to_string(k) +
                                  "] is not positive definite");
    }
    z = x - model.means[k];
    l.triangularView<Eigen::Lower>().solveInPlace(z);
    terms[k] = std::log(model.weights[k]) - 0.5 * (d * kLog2Pi + log_det + z.squaredNorm());
  }
  return LogSumExp(terms.data(), k_count);
}

namespace {

// P(X <= x) (upper = false) or P(X > x) (upper = true) of a 1-D mixture, via erfc in each tail.
double TailProbability(const GaussianMixture& m, double x, bool upper) {
  double p = 0.0;
  for (int k = 0; k < m.components(); ++k) {
    const double z = (x - m.means[k](0)) / std::sqrt(2.0 * m.covariances[k](0, 0));
    p += m.weights[k] * 0.5 * std::erfc(upper ? z : -z);
  }
  return p;
}

double Density1D(const GaussianMixture& m, double x) {
  double f = 0.0;
  for (int k = 0; k < m.components(); ++k) {
    const double var = m.covariances[k](0, 0);
    const double z = x - m.means[k](0);
    f += m.weights[k] * std::exp(-0.5 * z * z / var) / std::sqrt(2.0 * std::numbers::pi * var);
  }
  return f;
}

// Standard normal quantile by Acklam's rational approximation (relative error < 1.2e-9), the
// starting point of GmmQuantile's Newton iteration; p in (0, 1).
double ApproxNormalQuantile(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                 -2.759285104469687e+02, 1.383577518672690e+02,
                                 -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                 -1.556989798598866e+02, 6.680131188771972e+01,
                                 -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                 -2.400758277161838e+00, -2.549732539343734e+00,
                                 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01,
                                 2.445134137142996e+00, 3.754408661907416e+00};
  constexpr double kLow = 0.02425;
  auto tail = [&](double q) {
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  };
  if (p < kLow) return tail(std::sqrt(-2.0 * std::log(p)));
  if (p > 1.0 - kLow) return -tail(std::sqrt(-2.0 * std::log1p(-p)));
  const double q = p - 0.5, r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

}  // namespace

double GmmCdf(const GaussianMixture& model, double x) {
  RequireOneDimensional(model, "GmmCdf");
  return TailProbability(model, x, false);
}

double GmmQuantile(const GaussianMixture& model, double p) {
  RequireOneDimensional(model, "GmmQuantile");
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument("GmmQuantile: p = " + FormatG(p, 17) +
                                ", expected a number in (0, 1)");
  }
  // g(x) increasing with its root at the quantile; the upper tail keeps precision for p > 1/2
  const bool upper = p > 0.5;
  const double target = upper ? 1.0 - p : p;  // exact for p > 1/2
  auto g = [&](double x) {
    return upper ? target - TailProbability(model, x, true)
                 : TailProbability(model, x, false) - target;
  };
  // the quantile lies between the components' own p-quantiles mu_k + sigma_k z_p
  const double z = upper ? -ApproxNormalQuantile(target) : ApproxNormalQuantile(target);
  double lo = kInf, hi = -kInf, x = 0.0, sd_max = 0.0, sd_min = kInf;
  for (int k = 0; k < model.components(); ++k) {
    const double sd = std::sqrt(model.covariances[k](0, 0));
    const double q = model.means[k](0) + sd * z;
    lo = std::min(lo, q);
    hi = std::max(hi, q);
    x += model.weights[k] * q;
    sd_max = std::max(sd_max, sd);
    sd_min = std::min(sd_min, sd);
  }
  // widen to a sure bracket g(lo) <= 0 <= g(hi) (z_p is approximate)
  lo -= 1e-6 * sd_max;
  hi += 1e-6 * sd_max;
  for (double step = sd_max; g(lo) > 0.0; step *= 2.0) lo -= step;
  for (double step = sd_max; g(hi) < 0.0; step *= 2.0) hi += step;
  x = std::clamp(x, lo, hi);
  // safeguarded Newton: bisect whenever the Newton step leaves the bracket
  for (int it = 0; it < 300; ++it) {
    const double gx = g(x);
    if (gx == 0.0) return x;
    (gx < 0.0 ? lo : hi) = x;
    const double f = Density1D(model, x);
    double next = f > 0.0 ? x - gx / f : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double tol = 1e-14 * (std::abs(next) + sd_min);
    if (std::abs(next - x) <= tol || hi - lo <= tol) return next;
    x = next;
  }
  return x;
}

Eigen::MatrixXd SampleGmm(const GaussianMixture& model, int count, RandomStream& rng) {
  RequireValid(model, "SampleGmm");
  if (count < 0) throw std::invalid_argument("SampleGmm: negative count");
  const int k_count = model.components(), d = model.dimension();
  std::vector<Eigen::MatrixXd> chol(k_count);
  std::vector<double> cum(k_count);
  double acc = 0.0;
  for (int k = 0; k < k_count; ++k) {
    double log_det;
    CholeskyLower(model.covariances[k], &chol[k], &log_det);
    acc += model.weights[k];
    cum[k] = acc;
  }
  Eigen::MatrixXd out(count, d);
  Eigen::VectorXd z(d);
  for (int i = 0; i < count; ++i) {
    const double u = rng.Uniform() * acc;
    int k = 0;
    while (k < k_count - 1 && u >= cum[k]) ++k;
    for (int j = 0; j < d; ++j) z(j) = rng.Normal();
    out.row(i) = (model.means[k] + chol[k] * z).transpose();
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// YAML

void SaveGmmYaml(const std::filesystem::path& path, const GaussianMixture& model) {
  RequireValid(model, "SaveGmmYaml");
  const int d = model.dimension();
  YAML::Emitter out;
  out.SetDoublePrecision(17);
  out << YAML::BeginMap;
  out << YAML::Key << "type" << YAML::Value << "gaussian_mixture";
  out << YAML::Key << "version" << YAML::Value << 1;
  out << YAML::Key << "dims" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& name : model.dims) out << name;
  out << YAML::EndSeq;
  out << YAML::Key << "components" << YAML::Value << YAML::BeginSeq;
  for (int k = 0; k < model.components(); ++k) {
    out << YAML::BeginMap;
    out << YAML::Key << "weight" << YAML::Value << model.weights[k];
    out << YAML::Key << "mean" << YAML::Value << YAML::Flow << YAML::BeginSeq;
    for (int j = 0; j < d; ++j) out << model.means[k](j);
    out << YAML::EndSeq;
    out << YAML::Key << "covariance" << YAML::Value << YAML::BeginSeq;
    for (int i = 0; i < d; ++i) {
      out << YAML::Flow << YAML::BeginSeq;
      for (int j = 0; j < d; ++j) out << model.covariances[k](i, j);
      out << YAML::EndSeq;
    }
    out << YAML::EndSeq;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::EndMap;
  if (!out.good()) throw std::runtime_error("SaveGmmYaml: " + out.GetLastError());
  WriteFileAtomic(path, std::string(out.c_str()) + "\n");
}

namespace {

// Errors of one file, each "FILE:LINE: field: message".
class YamlReader {
 public:
  explicit YamlReader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const YAML::Node& at, const std::string& field,
                         const std::string& message) const {
    std::string where = file_;
    if (at.IsDefined() && at.Mark().line >= 0) where += ":" + std::to_string(at.Mark().line + 1);
    throw InputError(where + ": " + field + ": " + message);
  }

  // parent[key], which must exist
  YAML::Node Child(const YAML::Node& parent, const char* key, const std::string& field) const {
    const YAML::Node node = parent[key];
    if (!node.IsDefined() || node.IsNull()) Fail(parent, field, "missing");
    return node;
  }

  double Number(const YAML::Node& node, const std::string& field) const {
    if (!node.IsScalar() || !IsPlainScalarTag(node.Tag())) Fail(node, field, "expected a number");
    double x = 0.0;
    switch (ParseNumber(node.Scalar(), x)) {
      case NumberParse::kOk:
        return x;
      case NumberParse::kNonFinite:
        Fail(node, field, "expected a finite number, got " + node.Scalar());
      case NumberParse::kNotANumber:
        break;
    }
    Fail(node, field, "expected a number, got '" + node.Scalar() + "'");
  }

  Eigen::VectorXd Vector(const YAML::Node& node, const std::string& field, int size) const {
    if (!node.IsSequence()) Fail(node, field, "expected a list of numbers");
    if (size >= 0 && static_cast<int>(node.size()) != size) {
      Fail(node, field,
           "has " + std::to_string(node.size()) + " entries, expected " + std::to_string(size));
    }
    Eigen::VectorXd v(node.size());
    for (std::size_t i = 0; i < node.size(); ++i) {
      v(static_cast<Eigen::Index>(i)) = Number(node[i], field + "[" + std::to_string(i) + "]");
    }
    return v;
  }

 private:
  std::string file_;
};

}  // namespace

GaussianMixture LoadGmmYaml(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in || std::filesystem::is_directory(path)) {
    throw InputError(path.string() + ": cannot open the file");
  }
  std::ostringstream text;
  text << in.rdbuf();
  return ParseGmmYaml(text.str(), path.string());
}

GaussianMixture ParseGmmYaml(const std::string& text, const std::string& file) {
  YamlReader r(file);
  YAML::Node loaded;
  try {
    loaded = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw InputError(file + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
  const YAML::Node& root = loaded;
  if (!root.IsMap()) r.Fail(root, "(top level)", "expected a mapping with type and components");
  const YAML::Node type = r.Child(root, "type", "type");
  if (!type.IsScalar() || type.Scalar() != "gaussian_mixture") {
    r.Fail(type, "type", "expected gaussian_mixture");
  }
  const YAML::Node version = r.Child(root, "version", "version");
  if (r.Number(version, "version") != 1.0) r.Fail(version, "version", "expected 1");

  GaussianMixture m;
  if (const YAML::Node dims = root["dims"]; dims.IsDefined() && !dims.IsNull()) {
    if (!dims.IsSequence()) r.Fail(dims, "dims", "expected a list of names");
    for (std::size_t i = 0; i < dims.size(); ++i) {
      if (!dims[i].IsScalar()) r.Fail(dims[i], "dims[" + std::to_string(i) + "]", "not a name");
      m.dims.push_back(dims[i].Scalar());
    }
  }
  const YAML::Node comps = r.Child(root, "components", "components");
  if (!comps.IsSequence() || comps.size() == 0) {
    r.Fail(comps, "components", "expected a non-empty list");
  }
  int d = -1;
  for (std::size_t k = 0; k < comps.size(); ++k) {
    const std::string field = "components[" + std::to_string(k) + "]";
    const YAML::Node c = comps[k];
    if (!c.IsMap()) r.Fail(c, field, "expected a mapping with weight, mean and covariance");
    const YAML::Node w = r.Child(c, "weight", field + ".weight");
    const double weight = r.Number(w, field + ".weight");
    if (const auto e = WeightProblem(weight); !e.empty()) r.Fail(w, field + ".weight", e);
    const YAML::Node mean = r.Child(c, "mean", field + ".mean");
    Eigen::VectorXd mu = r.Vector(mean, field + ".mean", d);
    if (mu.size() == 0) r.Fail(mean, field + ".mean", "is empty");
    d = static_cast<int>(mu.size());
    const YAML::Node cov_node = r.Child(c, "covariance", field + ".covariance");
    if (!cov_node.IsSequence() || static_cast<int>(cov_node.size()) != d) {
      r.Fail(cov_node, field + ".covariance",
             "expected " + std::to_string(d) + " rows of " + std::to_string(d) + " numbers");
    }
    Eigen::MatrixXd cov(d, d);
    for (int i = 0; i < d; ++i) {
      cov.row(i) =
          r.Vector(cov_node[i], field + ".covariance[" + std::to_string(i) + "]", d).transpose();
    }
    if (const auto e = CovarianceProblem(cov, d); !e.empty()) {
      r.Fail(cov_node, field + ".covariance", e);
    }
    m.weights.push_back(weight);
    m.means.push_back(std::move(mu));
    m.covariances.push_back(std::move(cov));
  }
  if (const auto e = WeightSumProblem(m.weights); !e.empty()) {
    r.Fail(comps, "components[].weight", e);
  }
  if (!m.dims.empty() && static_cast<int>(m.dims.size()) != d) {
    r.Fail(root["dims"], "dims",
           "has " + std::to_string(m.dims.size()) + " names, expected " + std::to_string(d));
  }
  return m;
}

}  // namespace turnlab::planner
