// Gaussian mixture models for conflict-point prediction (paper §3.4, eqs. 6-11; docs/design.md,
// "ICMP planner" step 3).
//
// A mixture over D dimensions G ~ sum_k w_k N(mu_k, Sigma_k) (eq. 6) is fitted by EM to the rows
// of a data matrix; conditioning on the input dimensions I gives the mixture of the output
// dimensions O (eqs. 7-11), whose mean and quantiles are the planner's conflict points. Dimensions
// are addressed by index (0-based column of the data); `dims` carries their names. All densities
// are computed in log space with log-sum-exp, all inverses through Cholesky factors.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "common/fields.h"
#include "common/random.h"

namespace turnlab::planner {

/// A Gaussian mixture (eq. 6). Valid when it has K >= 1 components of one dimension D >= 1,
/// weights in [0, 1] summing to 1 (within 1e-9; a conditional weight can underflow to 0),
/// covariances symmetric positive definite, all numbers finite, and `dims` empty or of size D (see
/// CheckGmm).
struct GaussianMixture {
  std::vector<std::string> dims;             // name of each dimension (column), or empty
  std::vector<double> weights;               // w_k
  std::vector<Eigen::VectorXd> means;        // mu_k, D entries each
  std::vector<Eigen::MatrixXd> covariances;  // Sigma_k, D x D

  int components() const { return static_cast<int>(weights.size()); }
  int dimension() const { return means.empty() ? 0 : static_cast<int>(means.front().size()); }
};

/// Every problem of `model`, one message each, naming the field ("weights sum to 0.9, expected
/// 1", "covariances[2]: not positive definite"); empty when the model is valid.
std::vector<std::string> CheckGmm(const GaussianMixture& model);

/// Options of FitGmm.
struct GmmFitOptions {
  int components = 0;        // K; 0 chooses K by BIC over [min_components, max_components]
  int min_components = 1;    // smallest K tried by BIC
  int max_components = 6;    // largest K tried by BIC
  int restarts = 5;          // EM runs per K from independent k-means++ starts; the best is kept
  int max_iterations = 500;  // EM iterations per run
  double tolerance = 1e-6;   // [nats/sample] stop when the mean log-likelihood gains less
  double regularization = 1e-6;  // added to each covariance diagonal, as a fraction of the
                                 // column's variance (reg * I in standardised units)
  int kmeans_iterations = 10;    // Lloyd iterations after the k-means++ seeding

  template <class V>
  void VisitFields(V&& v) {
    v(FieldInfo{"components", "", "number of mixture components (0: choose by BIC)",
                Range::NonNegative()},
      components);
    v(FieldInfo{"min_components", "", "smallest number of components tried by BIC",
                Range::AtLeast(1)},
      min_components);
    v(FieldInfo{"max_components", "", "largest number of components tried by BIC",
                Range::AtLeast(1)},
      max_components);
    v(FieldInfo{"restarts", "", "EM runs from independent k-means++ starts", Range::AtLeast(1)},
      restarts);
    v(FieldInfo{"max_iterations", "", "EM iterations per run", Range::AtLeast(1)}, max_iterations);
    v(FieldInfo{"tolerance", "nats", "stop when the mean log-likelihood per sample gains less",
                Range::Positive()},
      tolerance);
    v(FieldInfo{"regularization", "", "added to covariance diagonals, fraction of the variance",
                Range::NonNegative()},
      regularization);
    v(FieldInfo{"kmeans_iterations", "", "Lloyd iterations after k-means++ seeding",
                Range::NonNegative()},
      kmeans_iterations);
  }
};

/// Score of one number of components tried.
struct GmmCandidateScore {
  int components = 0;
  double mean_log_likelihood = 0.0;  // [nats/sample] of the best restart
  double bic = 0.0;                  // -2 N mean_log_likelihood + parameters * ln N
};

/// Result of FitGmm: the kept model and how it was found.
struct GmmFit {
  GaussianMixture model;
  double mean_log_likelihood = -std::numeric_limits<double>::infinity();  // [nats/sample]
  double bic = std::numeric_limits<double>::infinity();
  int iterations = 0;                     // EM iterations of the kept run
  bool converged = false;                 // the kept run met the tolerance within max_iterations
  std::vector<GmmCandidateScore> scores;  // one per number of components tried, ascending
};

/// Fits a Gaussian mixture to the rows of `data` (N samples x D columns) by EM: data standardised
/// per column, k-means++ seeding plus Lloyd iterations, `restarts` runs per K keeping the highest
/// likelihood, options.regularization added to the covariance diagonals at every M step, until
/// the mean log-likelihood gains less than the tolerance. K is options.components or, when that
/// is 0, the BIC minimiser over [min_components, max_components]. All draws come from `rng`, so
/// the same seed gives a bit-identical fit. `dims` (empty or D names) is copied into the model.
/// Throws std::invalid_argument on invalid options, non-finite data, fewer rows than components
/// or than 2, or a dims size other than D; std::runtime_error when every EM run hit a singular
/// covariance (raise the regularization).
GmmFit FitGmm(const Eigen::MatrixXd& data, const GmmFitOptions& options, RandomStream& rng,
              const std::vector<std::string>& dims = {});

/// Precomputed conditioning of a mixture on fixed input dimensions (eqs. 7-11): per component
/// the Cholesky factor of Sigma_k,i, the gain Sigma_k,o,i Sigma_k,i^-1 and the conditional
/// covariance (eq. 9), which do not depend on the input value. Condition() then costs a
/// triangular solve and a matrix-vector product per component and does not allocate once `out`
/// has the right shape.
class GmmConditioner {
 public:
  /// Maximum number of input dimensions (scratch space of Condition lives on the stack).
  static constexpr int kMaxInputs = 32;

  /// `input_dims` and `output_dims`: distinct dimension indices of `model` (each list non-empty,
  /// no index in both). Throws std::invalid_argument on an invalid model or index lists, or more
  /// than kMaxInputs inputs.
  GmmConditioner(const GaussianMixture& model, std::vector<int> input_dims,
                 std::vector<int> output_dims);

  /// The mixture of the output dimensions given the inputs `input` (ordered as input_dims),
  /// written into `out`: weights of eq. 11 computed in log space (no underflow far from every
  /// component), means of eq. 10, covariances of eq. 9, dims named after the model's.
  /// Throws std::invalid_argument on a wrong input size or a non-finite input.
  void Condition(const Eigen::VectorXd& input, GaussianMixture* out) const;
  GaussianMixture Condition(const Eigen::VectorXd& input) const;

  const std::vector<int>& input_dims() const { return input_dims_; }
  const std::vector<int>& output_dims() const { return output_dims_; }

 private:
  struct Component {
    double log_weight = 0.0;   // log w_k - (n_i log(2 pi) + log det Sigma_k,i) / 2
    Eigen::VectorXd mean_in;   // mu_k,i
    Eigen::VectorXd mean_out;  // mu_k,o
    Eigen::MatrixXd chol_in;   // lower Cholesky factor of Sigma_k,i
    Eigen::MatrixXd gain;      // Sigma_k,o,i Sigma_k,i^-1
    Eigen::MatrixXd cov_out;   // eq. 9
  };
  std::vector<int> input_dims_, output_dims_;
  std::vector<std::string> output_names_;
  std::vector<Component> components_;
};

/// The conditional mixture of `output_dims` given `input` at `input_dims` (eqs. 9-11); see
/// GmmConditioner, which to prefer when conditioning the same model repeatedly.
GaussianMixture ConditionGmm(const GaussianMixture& model, const std::vector<int>& input_dims,
                             const std::vector<int>& output_dims, const Eigen::VectorXd& input);

/// Mixture mean sum_k w_k mu_k. Throws std::invalid_argument on an empty model.
Eigen::VectorXd GmmMean(const GaussianMixture& model);

/// log p(x) of the mixture, by log-sum-exp over components. Throws std::invalid_argument on a
/// size mismatch or a covariance that is not positive definite.
double GmmLogDensity(const GaussianMixture& model, const Eigen::VectorXd& x);

/// Cumulative distribution P(X <= x) of a one-dimensional mixture. Throws std::invalid_argument
/// unless the model is one-dimensional with positive variances.
double GmmCdf(const GaussianMixture& model, double x);

/// The p-quantile of a one-dimensional mixture, p in (0, 1): the x with GmmCdf(x) = p, found by
/// safeguarded Newton-bisection on the CDF (or on the upper tail for p > 1/2, for accuracy),
/// to about 1e-13 relative. Throws std::invalid_argument unless the model is one-dimensional with
/// positive variances and 0 < p < 1.
double GmmQuantile(const GaussianMixture& model, double p);

/// `count` draws from the mixture (rows of the result, count x D), each choosing a component by
/// weight and then mu_k + L_k z with z standard normal, all from `rng`. Throws
/// std::invalid_argument on an invalid model or negative count.
Eigen::MatrixXd SampleGmm(const GaussianMixture& model, int count, RandomStream& rng);

/// Writes `model` as YAML (keys type, version, dims, components[i].weight/mean/covariance, every
/// number with 17 significant digits so loading gives the same doubles) atomically to `path`.
/// Throws std::invalid_argument on an invalid model, std::runtime_error when writing fails.
void SaveGmmYaml(const std::filesystem::path& path, const GaussianMixture& model);

/// Reads a model written by SaveGmmYaml, validating shapes, numbers, symmetric positive-definite
/// covariances and weights summing to 1. Throws InputError (common/error.h) naming the file,
/// the line and the field ("m.yaml:7: components[1].covariance: not positive definite").
GaussianMixture LoadGmmYaml(const std::filesystem::path& path);

/// LoadGmmYaml on the YAML `text`, whose messages name `source` as the file.
GaussianMixture ParseGmmYaml(const std::string& text, const std::string& source);

}  // namespace turnlab::planner
