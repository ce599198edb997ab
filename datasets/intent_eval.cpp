#include "datasets/intent_eval.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

#include "common/angles.h"
#include "common/error.h"
#include "common/random.h"
#include "datasets/naturalistic_data.h"

namespace turnlab::datasets {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

double Value(const IntentSample& s, bool physical) { return physical ? s.a_c_physical : s.a_c; }

void Finish(IntentScore* s) {
  s->records = s->tp + s->fp + s->tn + s->fn;
  s->accuracy_pct = s->records > 0 ? 100.0 * (s->tp + s->tn) / s->records : 0.0;
  s->recall_pct = s->tp + s->fn > 0 ? 100.0 * s->tp / (s->tp + s->fn) : 0.0;
}

// Best threshold of one sample set (see FitThreshold) and its accuracy.
std::pair<double, double> BestThreshold(std::vector<std::pair<double, bool>> v) {
  std::sort(v.begin(), v.end());
  const int n = static_cast<int>(v.size());
  int preempts = 0;
  for (const auto& x : v) preempts += x.second ? 1 : 0;
  // threshold below everything: all predicted yield
  int correct = n - preempts, best = correct;
  std::vector<double> best_h = {v.front().first - 0.5};
  for (int i = 0; i < n; ++i) {
    correct += v[i].second ? 1 : -1;  // v[i] moves to "preempt" (value <= h)
    if (i + 1 < n && v[i + 1].first == v[i].first) continue;
    const double h = i + 1 < n ? 0.5 * (v[i].first + v[i + 1].first) : v[i].first + 0.5;
    if (correct > best) {
      best = correct;
      best_h = {h};
    } else if (correct == best) {
      best_h.push_back(h);
    }
  }
  return {best_h[best_h.size() / 2], 100.0 * best / n};
}

// Confusion counts of predicting preempt for the samples where `predict_preempt` says so.
template <class Rule>
IntentScore Score(const std::vector<IntentSample>& samples, Rule predict_preempt) {
  IntentScore s;
  for (const auto& x : samples) {
    if (predict_preempt(x)) {
      ++(x.preempt ? s.tp : s.fp);
    } else {
      ++(x.preempt ? s.fn : s.tn);
    }
  }
  Finish(&s);
  return s;
}

// log Phi(z) and the inverse Mills ratio phi(z) / Phi(z), stable far in the lower tail.
double LogPhi(double z) {
  if (z > -30.0) return std::log(0.5 * std::erfc(-z / std::sqrt(2.0)));
  return -0.5 * z * z - std::log(-z) - 0.5 * std::log(2.0 * kPi) + std::log1p(-1.0 / (z * z));
}
double Mills(double z) {
  if (z > -30.0) {
    const double pdf = std::exp(-0.5 * z * z) / std::sqrt(2.0 * kPi);
    return pdf / (0.5 * std::erfc(-z / std::sqrt(2.0)));
  }
  return -z / (1.0 - 1.0 / (z * z));  // asymptotic series
}

// Why the samples have no probit fit ("" when they have one).
std::string NoProbitFit(const std::vector<std::pair<double, bool>>& v) {
  if (v.size() < 2) return "expected at least 2 interactions, got " + std::to_string(v.size());
  double min_yield = kInf, max_yield = -kInf, min_preempt = kInf, max_preempt = -kInf;
  for (const auto& [x, preempt] : v) {
    if (preempt) {
      min_preempt = std::min(min_preempt, x);
      max_preempt = std::max(max_preempt, x);
    } else {
      min_yield = std::min(min_yield, x);
      max_yield = std::max(max_yield, x);
    }
  }
  if (!std::isfinite(min_yield) || !std::isfinite(min_preempt)) {
    return "expected both yields and preempts, got only " +
           std::string(std::isfinite(min_yield) ? "yields" : "preempts");
  }
  if (max_preempt <= min_yield) {
    return "every yield is at or above every preempt's ã_c: the threshold's spread tends to 0 "
           "and no maximum-likelihood fit exists";
  }
  if (max_yield <= min_preempt) {
    return "every yield is at or below every preempt's ã_c: the yield share falls with ã_c";
  }
  return "";
}

// Maximum-likelihood (mu, sigma, log-likelihood) of samples that have a fit (NoProbitFit empty).
// ã_c is standardised first; the log-likelihood is concave in (a, b) of Phi(a + b x), so Newton's
// method with step halving converges from (0, 0).
std::array<double, 3> ProbitMle(const std::vector<std::pair<double, bool>>& v) {
  const double n = static_cast<double>(v.size());
  double mean = 0.0, var = 0.0;
  for (const auto& s : v) mean += s.first / n;
  for (const auto& s : v) var += (s.first - mean) * (s.first - mean) / n;
  const double scale = var > 0.0 ? std::sqrt(var) : 1.0;
  auto log_likelihood = [&](double a, double b) {
    double ll = 0.0;
    for (const auto& [x, preempt] : v) {
      const double eta = a + b * (x - mean) / scale;  // yield when eta > 0 on average
      ll += preempt ? LogPhi(-eta) : LogPhi(eta);
    }
    return ll;
  };
  double a = 0.0, b = 0.0, ll = log_likelihood(a, b);
  for (int it = 0; it < 200; ++it) {
    double ga = 0.0, gb = 0.0, haa = 0.0, hab = 0.0, hbb = 0.0;
    for (const auto& [x, preempt] : v) {
      const double z = (x - mean) / scale;
      const double eta = a + b * z;
      // d log-likelihood / d eta (lambda) and minus its derivative (w): for a yield
      // d log Phi(eta) = M(eta), d^2 = -M(eta) (eta + M(eta)); a preempt mirrors it at -eta
      const double e = preempt ? -eta : eta;
      const double m = Mills(e);
      const double lambda = preempt ? -m : m;
      const double w = m * (e + m);
      ga += lambda;
      gb += lambda * z;
      haa += w;
      hab += w * z;
      hbb += w * z * z;
    }
    // Newton step: (H) [da db] = g with H the negative Hessian (positive definite)
    const double det = haa * hbb - hab * hab;
    if (!(det > 0.0)) break;
    const double da = (hbb * ga - hab * gb) / det;
    const double db = (haa * gb - hab * ga) / det;
    double step = 1.0, ll_new = log_likelihood(a + da, b + db);
    while (ll_new < ll - 1e-12 && step > 1e-8) {
      step *= 0.5;
      ll_new = log_likelihood(a + step * da, b + step * db);
    }
    a += step * da;
    b += step * db;
    const bool done =
        std::abs(ll_new - ll) < 1e-12 && std::abs(step * da) + std::abs(step * db) < 1e-9;
    ll = ll_new;
    if (done) break;
  }
  // Phi(a + b (x - mean) / scale) = Phi((x - mu) / sigma)
  const double sigma = scale / b;
  return {mean - a * sigma, sigma, ll};
}

}  // namespace

IntentScore ScoreRule(const std::vector<IntentSample>& samples, double h, bool physical) {
  return Score(samples, [&](const IntentSample& x) { return !(Value(x, physical) > h); });
}

IntentScore MajorityBaseline(const std::vector<IntentSample>& samples) {
  int preempts = 0;
  for (const auto& x : samples) preempts += x.preempt ? 1 : 0;
  const bool majority_preempt = 2 * preempts >= static_cast<int>(samples.size());
  return Score(samples, [&](const IntentSample&) { return majority_preempt; });
}

std::vector<YieldBin> YieldCurve(const std::vector<IntentSample>& samples,
                                 const std::vector<double>& edges) {
  std::vector<YieldBin> bins;
  double lo = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i <= edges.size(); ++i) {
    const double hi = i < edges.size() ? edges[i] : std::numeric_limits<double>::infinity();
    YieldBin b{lo, hi, 0, 0};
    for (const auto& x : samples) {
      if (x.a_c_physical > lo && x.a_c_physical <= hi) {
        ++b.records;
        b.yields += x.preempt ? 0 : 1;
      }
    }
    bins.push_back(b);
    lo = hi;
  }
  return bins;
}

ThresholdFit FitThreshold(const std::vector<IntentSample>& samples, bool physical, int resamples,
                          std::uint64_t seed) {
  std::vector<std::pair<double, bool>> v;
  for (const auto& x : samples) v.push_back({Value(x, physical), x.preempt});
  ThresholdFit fit;
  std::tie(fit.h, fit.accuracy_pct) = BestThreshold(v);
  RandomStream rng(seed);
  std::vector<double> hs;
  std::vector<std::pair<double, bool>> draw(v.size());
  for (int b = 0; b < resamples; ++b) {
    for (auto& d : draw) {
      d = v[std::min(v.size() - 1, static_cast<std::size_t>(rng.Uniform() * v.size()))];
    }
    hs.push_back(BestThreshold(draw).first);
  }
  fit.resamples = resamples;
  fit.lo = fit.hi = fit.h;
  if (!hs.empty()) {
    std::sort(hs.begin(), hs.end());
    auto q = [&](double p) {
      return hs[std::min(hs.size() - 1, static_cast<std::size_t>(p * (hs.size() - 1) + 0.5))];
    };
    fit.lo = q(0.05);
    fit.hi = q(0.95);
  }
  return fit;
}

ProbitFit FitYieldProbit(const std::vector<IntentSample>& samples, int resamples,
                         std::uint64_t seed) {
  std::vector<std::pair<double, bool>> v;
  for (const auto& x : samples) v.push_back({x.a_c_physical, x.preempt});
  if (const std::string why = NoProbitFit(v); !why.empty()) throw InputError(why);
  ProbitFit fit;
  const auto [mu, sigma, ll] = ProbitMle(v);
  if (!(sigma > 0.0) || !std::isfinite(mu)) {
    throw InputError("the maximum-likelihood yield share falls with ã_c (sigma = " +
                     std::to_string(sigma) + "): no threshold distribution fits");
  }
  fit.mu = mu;
  fit.sigma = sigma;
  fit.log_likelihood = ll;
  fit.records = static_cast<int>(v.size());
  for (const auto& x : v) fit.yields += x.second ? 0 : 1;
  RandomStream rng(seed);
  std::vector<double> mus, sigmas;
  std::vector<std::pair<double, bool>> draw(v.size());
  for (int r = 0; r < resamples; ++r) {
    for (auto& d : draw) d = v[rng.Index(v.size())];
    if (!NoProbitFit(draw).empty()) {
      ++fit.degenerate;
      continue;
    }
    const auto [m, s, l] = ProbitMle(draw);
    if (!(s > 0.0) || !std::isfinite(m)) {
      ++fit.degenerate;
      continue;
    }
    mus.push_back(m);
    sigmas.push_back(s);
  }
  fit.resamples = resamples;
  fit.mu_lo = fit.mu_hi = fit.mu;
  fit.sigma_lo = fit.sigma_hi = fit.sigma;
  auto quantiles = [](std::vector<double> x, double* lo, double* hi) {
    if (x.empty()) return;
    std::sort(x.begin(), x.end());
    auto q = [&](double p) {
      return x[std::min(x.size() - 1, static_cast<std::size_t>(p * (x.size() - 1) + 0.5))];
    };
    *lo = q(0.05);
    *hi = q(0.95);
  };
  quantiles(mus, &fit.mu_lo, &fit.mu_hi);
  quantiles(sigmas, &fit.sigma_lo, &fit.sigma_hi);
  return fit;
}

std::vector<IntentSample> LoadIntentSamples(const std::filesystem::path& path,
                                            const std::string& control) {
  std::vector<std::pair<std::string, std::string>> filters = {{"scored", "1"}};
  if (control != "all") filters.push_back({"control", control});
  const CsvColumns t = LoadCsvColumns(path, {"preempt", "a_c", "a_c_physical"}, filters);
  std::vector<IntentSample> out;
  for (Eigen::Index r = 0; r < t.data.rows(); ++r) {
    out.push_back({t.data(r, 0) != 0.0, t.data(r, 1), t.data(r, 2)});
  }
  return out;
}

}  // namespace turnlab::datasets
