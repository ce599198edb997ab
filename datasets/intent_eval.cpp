#include "datasets/intent_eval.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "common/random.h"
#include "datasets/naturalistic_data.h"

namespace turnlab::datasets {
namespace {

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
