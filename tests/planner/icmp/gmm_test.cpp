#include "planner/icmp/gmm.h"

#include "common/error.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "common/random.h"

#include "tests/malloc_counter.h"

using turnlab::testing::g_count_mallocs;
using turnlab::testing::g_mallocs;
using turnlab::testing::kCountsMallocs;

namespace turnlab::planner {
namespace {

Eigen::VectorXd V(std::initializer_list<double> x) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(x.size()));
  int i = 0;
  for (const double xi : x) v(i++) = xi;
  return v;
}

Eigen::MatrixXd M2(double a, double b, double c, double d) {
  Eigen::MatrixXd m(2, 2);
  m << a, b, c, d;
  return m;
}

Eigen::MatrixXd M1(double a) { return Eigen::MatrixXd::Constant(1, 1, a); }

// The three-component 2-D mixture the EM tests recover: well separated, differently shaped.
GaussianMixture ThreeComponentTruth() {
  GaussianMixture m;
  m.dims = {"x", "y"};
  m.weights = {0.5, 0.3, 0.2};
  m.means = {V({0.0, 0.0}), V({6.0, 1.0}), V({2.0, 7.0})};
  m.covariances = {M2(1.0, 0.3, 0.3, 0.5), M2(0.6, -0.2, -0.2, 1.2), M2(0.8, 0.0, 0.0, 0.4)};
  return m;
}

// Component j of `fit` matched to component i of `truth` by the permutation with the smallest
// total distance between means.
std::vector<int> MatchComponents(const GaussianMixture& truth, const GaussianMixture& fit) {
  std::vector<int> perm(fit.components()), best;
  for (int i = 0; i < fit.components(); ++i) perm[i] = i;
  double best_cost = 1e300;
  do {
    double cost = 0.0;
    for (int i = 0; i < truth.components(); ++i) {
      cost += (truth.means[i] - fit.means[perm[i]]).norm();
    }
    if (cost < best_cost) {
      best_cost = cost;
      best = perm;
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
  return best;
}

std::filesystem::path TempPath(const std::string& name) {
  // one folder per process: CTest runs these tests in parallel processes
  const auto dir =
      std::filesystem::temp_directory_path() / ("turnlab_gmm_test_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return dir / name;
}

std::string WriteText(const std::string& name, const std::string& text) {
  const auto path = TempPath(name);
  std::ofstream(path) << text;
  return path.string();
}

// The message of the InputError that loading `path` throws ("" if none).
std::string LoadError(const std::string& path) {
  try {
    LoadGmmYaml(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

TEST(Gmm, EmRecoversAKnownThreeComponentMixture) {
  const GaussianMixture truth = ThreeComponentTruth();
  RandomStream data_rng(11);
  const Eigen::MatrixXd data = SampleGmm(truth, 3000, data_rng);
  GmmFitOptions options;
  options.components = 3;
  RandomStream fit_rng(5);
  const GmmFit fit = FitGmm(data, options, fit_rng, {"x", "y"});
  ASSERT_EQ(fit.model.components(), 3);
  EXPECT_TRUE(fit.converged);
  EXPECT_TRUE(CheckGmm(fit.model).empty());
  EXPECT_EQ(fit.model.dims, truth.dims);
  const std::vector<int> match = MatchComponents(truth, fit.model);
  // Tolerances, about 4 standard errors at 3000 samples (n_k = 600..1500): weights
  // sqrt(w(1-w)/N) <= 0.009, means sigma/sqrt(n_k) <= 0.045, covariance entries
  // about sigma^2 sqrt(2/n_k) <= 0.07.
  for (int i = 0; i < 3; ++i) {
    const int j = match[i];
    SCOPED_TRACE("component " + std::to_string(i));
    EXPECT_NEAR(fit.model.weights[j], truth.weights[i], 0.035);
    EXPECT_LT((fit.model.means[j] - truth.means[i]).cwiseAbs().maxCoeff(), 0.15);
    EXPECT_LT((fit.model.covariances[j] - truth.covariances[i]).cwiseAbs().maxCoeff(), 0.25);
  }
  // the fitted likelihood is at least that of the true parameters (EM maximises it)
  double truth_ll = 0.0;
  for (int i = 0; i < data.rows(); ++i) truth_ll += GmmLogDensity(truth, data.row(i).transpose());
  truth_ll /= static_cast<double>(data.rows());
  EXPECT_GE(fit.mean_log_likelihood, truth_ll - 1e-6);
  EXPECT_LT(fit.mean_log_likelihood, truth_ll + 0.02);
  // the reported likelihood is that of the returned model
  double model_ll = 0.0;
  for (int i = 0; i < data.rows(); ++i) {
    model_ll += GmmLogDensity(fit.model, data.row(i).transpose());
  }
  EXPECT_NEAR(fit.mean_log_likelihood, model_ll / static_cast<double>(data.rows()), 1e-9);
}

TEST(Gmm, BicChoosesThreeComponentsOnThreeComponentData) {
  RandomStream data_rng(11);
  const Eigen::MatrixXd data = SampleGmm(ThreeComponentTruth(), 3000, data_rng);
  GmmFitOptions options;
  options.min_components = 1;
  options.max_components = 5;
  RandomStream fit_rng(5);
  const GmmFit fit = FitGmm(data, options, fit_rng);
  EXPECT_EQ(fit.model.components(), 3);
  ASSERT_EQ(fit.scores.size(), 5u);
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(fit.scores[k].components, k + 1);
    if (k + 1 != 3) {
      EXPECT_GT(fit.scores[k].bic, fit.bic) << "K = " << k + 1;
    }
  }
  EXPECT_EQ(fit.bic, fit.scores[2].bic);
  // more components never fit worse by much; BIC's penalty is what stops them
  EXPECT_GT(fit.scores[3].mean_log_likelihood, fit.scores[2].mean_log_likelihood - 1e-3);
}

TEST(Gmm, SameSeedGivesABitIdenticalFit) {
  RandomStream data_rng(3);
  const Eigen::MatrixXd data = SampleGmm(ThreeComponentTruth(), 1000, data_rng);
  GmmFitOptions options;
  options.max_components = 4;
  RandomStream a(99), b(99);
  const GmmFit fa = FitGmm(data, options, a), fb = FitGmm(data, options, b);
  ASSERT_EQ(fa.model.components(), fb.model.components());
  EXPECT_EQ(fa.mean_log_likelihood, fb.mean_log_likelihood);
  EXPECT_EQ(fa.iterations, fb.iterations);
  for (int k = 0; k < fa.model.components(); ++k) {
    EXPECT_EQ(fa.model.weights[k], fb.model.weights[k]);
    EXPECT_EQ(fa.model.means[k], fb.model.means[k]);
    EXPECT_EQ(fa.model.covariances[k], fb.model.covariances[k]);
  }
}

TEST(Gmm, ConstantColumnStaysPositiveDefinite) {
  // a column with zero variance: the regularisation keeps every covariance invertible
  RandomStream rng(1);
  Eigen::MatrixXd data(200, 2);
  for (int i = 0; i < 200; ++i) data.row(i) << rng.Normal(), 4.0;
  GmmFitOptions options;
  options.components = 2;
  const GmmFit fit = FitGmm(data, options, rng);
  EXPECT_TRUE(CheckGmm(fit.model).empty());
  EXPECT_NEAR(GmmMean(fit.model)(1), 4.0, 1e-12);
}

TEST(Gmm, FitRejectsBadInput) {
  RandomStream rng(1);
  GmmFitOptions options;
  options.components = 3;
  EXPECT_THROW(FitGmm(Eigen::MatrixXd::Zero(2, 2), options, rng), std::invalid_argument);
  Eigen::MatrixXd data = Eigen::MatrixXd::Random(50, 2);
  data(3, 1) = std::nan("");
  EXPECT_THROW(FitGmm(data, options, rng), std::invalid_argument);
  data(3, 1) = 0.0;
  EXPECT_THROW(FitGmm(data, options, rng, {"only_one_name"}), std::invalid_argument);
  options.restarts = 0;
  EXPECT_THROW(FitGmm(data, options, rng), std::invalid_argument);
}

TEST(Gmm, ConditionalOfABivariateGaussianIsTheAnalyticFormula) {
  // mu = (1, -2), sigma_x = 2, sigma_y = 0.5, rho = 0.6:
  //   y | x ~ N(mu_y + rho sigma_y / sigma_x (x - mu_x), sigma_y^2 (1 - rho^2))
  const double mx = 1.0, my = -2.0, sx = 2.0, sy = 0.5, rho = 0.6;
  GaussianMixture g;
  g.dims = {"x", "y"};
  g.weights = {1.0};
  g.means = {V({mx, my})};
  g.covariances = {M2(sx * sx, rho * sx * sy, rho * sx * sy, sy * sy)};
  for (const double x : {-3.0, 1.0, 2.5, 40.0}) {
    const GaussianMixture c = ConditionGmm(g, {0}, {1}, V({x}));
    ASSERT_EQ(c.components(), 1);
    EXPECT_DOUBLE_EQ(c.weights[0], 1.0);
    EXPECT_NEAR(c.means[0](0), my + rho * sy / sx * (x - mx), 1e-14);
    EXPECT_NEAR(c.covariances[0](0, 0), sy * sy * (1.0 - rho * rho), 1e-15);
    EXPECT_EQ(c.dims, std::vector<std::string>{"y"});
  }
  // x = 2.5 by hand: -2 + 0.6 * 0.25 * 1.5 = -1.775, variance 0.25 * 0.64 = 0.16
  const GaussianMixture c = ConditionGmm(g, {0}, {1}, V({2.5}));
  EXPECT_NEAR(c.means[0](0), -1.775, 1e-14);
  EXPECT_NEAR(c.covariances[0](0, 0), 0.16, 1e-15);
  // the other way round: x | y = -1 ~ N(1 + 0.6 * 2 / 0.5 * 1, 4 * 0.64) = N(3.4, 2.56)
  const GaussianMixture cx = ConditionGmm(g, {1}, {0}, V({-1.0}));
  EXPECT_NEAR(cx.means[0](0), 3.4, 1e-14);
  EXPECT_NEAR(cx.covariances[0](0, 0), 2.56, 1e-14);
}

TEST(Gmm, ConditionalOnTwoInputsMatchesEqs9And10) {
  // 3-D Gaussian, condition dim 2 on dims (0, 1); compare with the explicit inverse
  GaussianMixture g;
  g.weights = {1.0};
  g.means = {V({0.5, -1.0, 2.0})};
  Eigen::MatrixXd s(3, 3);
  s << 2.0, 0.4, 0.6, 0.4, 1.0, -0.3, 0.6, -0.3, 1.5;
  g.covariances = {s};
  const Eigen::VectorXd in = V({1.5, 0.0});
  const GaussianMixture c = ConditionGmm(g, {0, 1}, {2}, in);
  const Eigen::Matrix2d s_ii = s.topLeftCorner(2, 2);
  const Eigen::Vector2d s_io = s.topRightCorner(2, 1);
  const Eigen::Vector2d diff = in - g.means[0].head(2);
  EXPECT_NEAR(c.means[0](0), 2.0 + s_io.dot(s_ii.inverse() * diff), 1e-14);
  EXPECT_NEAR(c.covariances[0](0, 0), 1.5 - s_io.dot(s_ii.inverse() * s_io), 1e-14);
  EXPECT_TRUE(c.dims.empty());
}

TEST(Gmm, ConditionalWeightsMatchHandComputation) {
  // components (x, y): w = 0.3, x ~ N(0, 1); w = 0.7, x ~ N(3, 4). At x = 1:
  //   N(1 | 0, 1) = e^-0.5 / sqrt(2 pi),  N(1 | 3, 4) = e^-0.5 / (2 sqrt(2 pi))
  //   weights proportional to 0.3 : 0.35, i.e. 6/13 and 7/13 (eq. 11)
  GaussianMixture g;
  g.weights = {0.3, 0.7};
  g.means = {V({0.0, 10.0}), V({3.0, 20.0})};
  g.covariances = {M2(1.0, 0.5, 0.5, 1.0), M2(4.0, -1.0, -1.0, 2.0)};
  const GaussianMixture c = ConditionGmm(g, {0}, {1}, V({1.0}));
  ASSERT_EQ(c.components(), 2);
  EXPECT_NEAR(c.weights[0], 6.0 / 13.0, 1e-15);
  EXPECT_NEAR(c.weights[1], 7.0 / 13.0, 1e-15);
  // eq. 10 per component: 10 + 0.5 (1 - 0) = 10.5 and 20 - 1/4 (1 - 3) = 20.5
  EXPECT_NEAR(c.means[0](0), 10.5, 1e-14);
  EXPECT_NEAR(c.means[1](0), 20.5, 1e-14);
  // eq. 9: 1 - 0.25 = 0.75 and 2 - 1/4 = 1.75
  EXPECT_NEAR(c.covariances[0](0, 0), 0.75, 1e-15);
  EXPECT_NEAR(c.covariances[1](0, 0), 1.75, 1e-15);
  // mixture mean of the conditional
  EXPECT_NEAR(GmmMean(c)(0), (6.0 * 10.5 + 7.0 * 20.5) / 13.0, 1e-13);
}

TEST(Gmm, ConditionalWeightsSurviveUnderflowFarFromEveryComponent) {
  // at x = -200 both densities underflow (exp(-20000) and exp(-5151)); in log space the
  // weights are exp(-20000 + 5151 + log(0.3/0.35)) = 0 and 1
  GaussianMixture g;
  g.weights = {0.3, 0.7};
  g.means = {V({0.0, 10.0}), V({3.0, 20.0})};
  g.covariances = {M2(1.0, 0.5, 0.5, 1.0), M2(4.0, -1.0, -1.0, 2.0)};
  const GaussianMixture c = ConditionGmm(g, {0}, {1}, V({-200.0}));
  EXPECT_EQ(c.weights[0], 0.0);
  EXPECT_EQ(c.weights[1], 1.0);
  EXPECT_NEAR(c.means[1](0), 20.0 - 0.25 * (-203.0), 1e-12);
}

TEST(Gmm, ConditionerReusesItsOutputAndMatchesTheFreeFunction) {
  const GaussianMixture truth = ThreeComponentTruth();
  const GmmConditioner cond(truth, {1}, {0});
  GaussianMixture out;
  for (const double y : {-1.0, 0.5, 3.0, 8.0}) {
    cond.Condition(V({y}), &out);
    const GaussianMixture ref = ConditionGmm(truth, {1}, {0}, V({y}));
    ASSERT_EQ(out.components(), 3);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(out.weights[k], ref.weights[k]);
      EXPECT_EQ(out.means[k], ref.means[k]);
      EXPECT_EQ(out.covariances[k], ref.covariances[k]);
    }
    EXPECT_TRUE(CheckGmm(out).empty());
  }
  EXPECT_THROW(cond.Condition(V({1.0, 2.0}), &out), std::invalid_argument);
  EXPECT_THROW(GmmConditioner(truth, {0}, {0}), std::invalid_argument);
  EXPECT_THROW(GmmConditioner(truth, {2}, {0}), std::invalid_argument);
  EXPECT_THROW(GmmConditioner(truth, {}, {0}), std::invalid_argument);
}

TEST(Gmm, ConditionDoesNotAllocateOnceTheOutputIsShaped) {
  GaussianMixture truth = ThreeComponentTruth();
  const GmmConditioner cond(truth, {1}, {0});
  GaussianMixture out;
  Eigen::VectorXd in = V({0.5});
  cond.Condition(in, &out);  // shapes `out`
  if (!kCountsMallocs) GTEST_SKIP() << "AddressSanitizer owns malloc: no allocation count";
  g_mallocs = 0;
  g_count_mallocs = true;
  for (int i = 0; i < 100; ++i) {
    in(0) = 0.1 * i;
    cond.Condition(in, &out);
  }
  g_count_mallocs = false;
  EXPECT_EQ(g_mallocs, 0);
  // the counter does count: a fresh output allocates
  g_mallocs = 0;
  g_count_mallocs = true;
  const GaussianMixture fresh = cond.Condition(in);
  g_count_mallocs = false;
  EXPECT_GT(g_mallocs, 0);
  EXPECT_EQ(fresh.means[2], out.means[2]);
}

TEST(Gmm, QuantileOfAGaussianMatchesKnownZValues) {
  // N(3, 2^2): Phi(1) = 0.8413447460685429 -> 3 + 2; Phi(1.959963984540054) = 0.975
  GaussianMixture g;
  g.weights = {1.0};
  g.means = {V({3.0})};
  g.covariances = {M1(4.0)};
  EXPECT_NEAR(GmmQuantile(g, 0.8413447460685429), 5.0, 1e-12);
  EXPECT_NEAR(GmmQuantile(g, 1.0 - 0.8413447460685429), 1.0, 1e-12);
  EXPECT_NEAR(GmmQuantile(g, 0.5), 3.0, 1e-13);
  EXPECT_NEAR(GmmQuantile(g, 0.975), 3.0 + 2.0 * 1.959963984540054, 1e-12);
  EXPECT_NEAR(GmmQuantile(g, 0.025), 3.0 - 2.0 * 1.959963984540054, 1e-12);
  // deep tails: Phi(-8) = 6.22096057427178e-16
  EXPECT_NEAR(GmmQuantile(g, 6.22096057427178e-16), 3.0 - 16.0, 1e-9);
  EXPECT_NEAR(GmmCdf(g, 5.0), 0.8413447460685429, 1e-15);
  EXPECT_THROW(GmmQuantile(g, 0.0), std::invalid_argument);
  EXPECT_THROW(GmmQuantile(g, 1.0), std::invalid_argument);
  EXPECT_THROW(GmmQuantile(ThreeComponentTruth(), 0.5), std::invalid_argument);
}

TEST(Gmm, QuantileInvertsTheMixtureCdf) {
  // a skewed two-component mixture; CDF(quantile(p)) = p, also far in both tails
  GaussianMixture g;
  g.weights = {0.8, 0.2};
  g.means = {V({20.0}), V({35.0})};
  g.covariances = {M1(4.0), M1(25.0)};
  for (const double p : {1e-12, 1e-6, 0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
    const double x = GmmQuantile(g, p);
    EXPECT_NEAR(GmmCdf(g, x), p, 1e-11 * p + 1e-16) << p;
  }
  // upper tail, checked on the complement where it has its precision
  const double x = GmmQuantile(g, 1.0 - 1e-10);
  EXPECT_NEAR(1.0 - GmmCdf(g, x), 1e-10, 1e-15);
  // monotone in p
  EXPECT_LT(GmmQuantile(g, 0.4), GmmQuantile(g, 0.41));
}

TEST(Gmm, MeanAndLogDensityMatchHandValues) {
  // 0.5 N(0, 1) + 0.5 N(2, 1) at x = 1: both terms equal e^-0.5 / sqrt(2 pi)
  GaussianMixture g;
  g.weights = {0.5, 0.5};
  g.means = {V({0.0}), V({2.0})};
  g.covariances = {M1(1.0), M1(1.0)};
  EXPECT_NEAR(GmmLogDensity(g, V({1.0})), -0.5 - 0.5 * std::log(2.0 * std::numbers::pi), 1e-15);
  EXPECT_NEAR(GmmMean(g)(0), 1.0, 1e-15);
  // far away the log density stays finite: log(0.5 (e^-5000 + e^-4901)) / ...
  const double far = GmmLogDensity(g, V({-100.0}));
  EXPECT_NEAR(far,
              std::log(0.5) - 0.5 * std::log(2.0 * std::numbers::pi) - 5000.0 +
                  std::log1p(std::exp(-200.0)),
              1e-9);
  // 2-D: log N(0 | 0, diag(1, 4)) = -log(2 pi) - 0.5 log 4
  GaussianMixture h;
  h.weights = {1.0};
  h.means = {V({0.0, 0.0})};
  h.covariances = {M2(1.0, 0.0, 0.0, 4.0)};
  EXPECT_NEAR(GmmLogDensity(h, V({0.0, 0.0})),
              -std::log(2.0 * std::numbers::pi) - 0.5 * std::log(4.0), 1e-15);
}

TEST(Gmm, SamplesHaveTheMixtureMoments) {
  const GaussianMixture truth = ThreeComponentTruth();
  RandomStream rng(42);
  const int n = 40000;
  const Eigen::MatrixXd s = SampleGmm(truth, n, rng);
  ASSERT_EQ(s.rows(), n);
  ASSERT_EQ(s.cols(), 2);
  const Eigen::VectorXd mean = s.colwise().mean().transpose();
  // mixture mean (0.3*6 + 0.2*2, 0.3*1 + 0.2*7) = (2.2, 1.7); sample SE <= sqrt(10/40000)
  EXPECT_NEAR(mean(0), 2.2, 0.03);
  EXPECT_NEAR(mean(1), 1.7, 0.03);
  EXPECT_NEAR(GmmMean(truth)(0), 2.2, 1e-15);
  // same seed, same draws
  RandomStream again(42);
  EXPECT_EQ(SampleGmm(truth, 100, again), s.topRows(100));
}

TEST(Gmm, SaveLoadRoundTripsExactly) {
  RandomStream data_rng(8);
  const Eigen::MatrixXd data = SampleGmm(ThreeComponentTruth(), 500, data_rng);
  GmmFitOptions options;
  options.components = 3;
  RandomStream fit_rng(8);
  GaussianMixture m = FitGmm(data, options, fit_rng, {"v_l", "d"}).model;
  m.means[0](0) = 0.1;  // not exactly representable: needs all 17 digits
  m.means[1](1) = 1.0 / 3.0;
  const auto path = TempPath("round_trip.yaml");
  SaveGmmYaml(path, m);
  const GaussianMixture back = LoadGmmYaml(path);
  EXPECT_EQ(back.dims, m.dims);
  ASSERT_EQ(back.components(), m.components());
  for (int k = 0; k < m.components(); ++k) {
    EXPECT_EQ(back.weights[k], m.weights[k]);
    EXPECT_EQ(back.means[k], m.means[k]);
    EXPECT_EQ(back.covariances[k], m.covariances[k]);
  }
  // an unnamed model round-trips too
  GaussianMixture unnamed = m;
  unnamed.dims.clear();
  SaveGmmYaml(path, unnamed);
  EXPECT_TRUE(LoadGmmYaml(path).dims.empty());
  // an invalid model is not written
  GaussianMixture bad = m;
  bad.weights[0] += 0.1;
  EXPECT_THROW(SaveGmmYaml(TempPath("bad.yaml"), bad), std::invalid_argument);
}

TEST(Gmm, MalformedYamlNamesTheFileAndField) {
  const std::string head = "type: gaussian_mixture\nversion: 1\ndims: [a, b]\ncomponents:\n";
  const std::string good0 = "  - weight: 0.5\n    mean: [0, 0]\n    covariance: [[1, 0], [0, 1]]\n";
  // a valid file loads
  EXPECT_EQ(LoadError(WriteText("ok.yaml",
                                head + good0 +
                                    "  - weight: 0.5\n    mean: [1, 1]\n    covariance: [[2, 0.5], "
                                    "[0.5, 1]]\n")),
            "");
  struct Case {
    const char* name;
    std::string body;
    std::string field;  // expected in the message
    std::string words;  // expected in the message
  };
  const std::vector<Case> cases = {
      {"missing_weight", good0 + "  - mean: [1, 1]\n    covariance: [[1, 0], [0, 1]]\n",
       "components[1].weight", "missing"},
      {"text_weight",
       good0 + "  - weight: half\n    mean: [1, 1]\n    covariance: [[1, 0], [0, 1]]\n",
       "components[1].weight", "expected a number, got 'half'"},
      {"short_mean", good0 + "  - weight: 0.5\n    mean: [1]\n    covariance: [[1, 0], [0, 1]]\n",
       "components[1].mean", "has 1 entries, expected 2"},
      {"asymmetric",
       good0 + "  - weight: 0.5\n    mean: [1, 1]\n    covariance: [[1, 0.2], [0.3, 1]]\n",
       "components[1].covariance", "not symmetric"},
      {"not_pd", good0 + "  - weight: 0.5\n    mean: [1, 1]\n    covariance: [[1, 2], [2, 1]]\n",
       "components[1].covariance", "not positive definite"},
      {"short_row", good0 + "  - weight: 0.5\n    mean: [1, 1]\n    covariance: [[1, 0], [0]]\n",
       "components[1].covariance[1]", "has 1 entries, expected 2"},
      {"weight_sum",
       good0 + "  - weight: 0.4\n    mean: [1, 1]\n    covariance: [[1, 0], [0, 1]]\n",
       "components[].weight", "weights sum to 0.9"},
      {"nan_mean",
       good0 + "  - weight: 0.5\n    mean: [.nan, 1]\n    covariance: [[1, 0], [0, 1]]\n",
       "components[1].mean[0]", "finite"},
  };
  for (const Case& c : cases) {
    const std::string path = WriteText(std::string(c.name) + ".yaml", head + c.body);
    const std::string msg = LoadError(path);
    SCOPED_TRACE(c.name);
    EXPECT_TRUE(Contains(msg, path)) << msg;
    EXPECT_TRUE(Contains(msg, c.field)) << msg;
    EXPECT_TRUE(Contains(msg, c.words)) << msg;
  }
  // the line of the offending node: the asymmetric covariance is on line 10
  EXPECT_TRUE(Contains(LoadError(TempPath("asymmetric.yaml").string()), ".yaml:10:"))
      << LoadError(TempPath("asymmetric.yaml").string());
  // wrong dims count, wrong type, syntax error, missing file
  const std::string three_dims =
      "type: gaussian_mixture\nversion: 1\ndims: [a, b, c]\n"
      "components:\n  - weight: 1\n    mean: [0, 0]\n    covariance: [[1, 0], [0, 1]]\n";
  EXPECT_TRUE(Contains(LoadError(WriteText("dims.yaml", three_dims)), "dims: has 3 names"));
  EXPECT_TRUE(Contains(LoadError(WriteText("type.yaml", "type: scenario\nversion: 1\n")),
                       "type: expected gaussian_mixture"));
  EXPECT_TRUE(Contains(LoadError(WriteText("syntax.yaml", "type: [gaussian_mixture\n")),
                       "YAML syntax error"));
  EXPECT_TRUE(Contains(LoadError(TempPath("does_not_exist.yaml").string()), "cannot open"));
}

}  // namespace
}  // namespace turnlab::planner
