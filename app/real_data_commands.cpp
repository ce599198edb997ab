// turnlab data import / intent eval: recorded INTERACTION tracks on their Lanelet2 map, and the
// paper's intention prediction scored on them (docs/real-data.md).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "app/cli.h"
#include "common/atomic_file.h"
#include "common/error.h"
#include "common/format.h"
#include "datasets/intent_eval.h"
#include "datasets/interaction_tracks.h"
#include "datasets/lanelet_map.h"
#include "datasets/real_interactions.h"

namespace turnlab::app {
namespace {

// ---- data import ----------------------------------------------------------------------------

struct ImportFlags {
  std::string format = "interaction";
  std::vector<std::string> tracks;
  std::string map;
  std::string out;
  double max_gap_s = 8.0;
};

int RunImport(const ImportFlags& f) {
  const datasets::LaneletMap map = datasets::LoadLaneletMap(f.map);
  std::vector<std::vector<datasets::RecordedTrack>> files;
  for (const auto& path : f.tracks) files.push_back(datasets::LoadInteractionTracks(path));
  datasets::ImportOptions options;
  options.max_gap_s = f.max_gap_s;
  const datasets::ImportResult r = datasets::ImportInteraction(map, files, options);

  const std::filesystem::path out(f.out);
  std::filesystem::create_directories(out);
  WriteFileAtomic(out / "interactions.csv", datasets::InteractionsCsvText(r));
  WriteFileAtomic(out / "naturalistic.csv", datasets::InteractionsCsv(r.naturalistic));
  WriteFileAtomic(out / "left_turns.csv", datasets::LeftTurnsCsvText(r));
  WriteFileAtomic(out / "manoeuvres.csv", datasets::ManoeuvresCsvText(r));
  const std::string counts = datasets::CountsText(r);
  WriteFileAtomic(out / "counts.txt", counts);

  std::printf("map: %s, %zu lanelets, %zu stop lines, %zu regulatory elements\n", f.map.c_str(),
              map.lanelets.size(), map.stop_lines.size(), map.regulatory_elements.size());
  std::printf("%zu track files, %zu vehicles\n%s", files.size(), r.tracks.size(), counts.c_str());
  std::printf("naturalistic rows: %zu\nwritten to %s\n", r.naturalistic.size(), f.out.c_str());
  return kExitOk;
}

// ---- intent eval ----------------------------------------------------------------------------

struct IntentFlags {
  std::string data;
  double h = -0.15;
  bool json = false;
  bool fit = false;
  std::string control = "permissive";
  int resamples = 1000;
  long long seed = 1;
  bool curve = false;
  bool fit_drivers = false;
};

// Bin edges of the printed yield curve [m/s^2].
const std::vector<double> kCurveEdges = {-3.0, -2.0, -1.0, -0.5, -0.15, 0.0,
                                         0.5,  1.0,  2.0,  4.0,  8.0,   16.0};

std::string ScoreJson(const datasets::IntentScore& s) {
  return "{\"records\": " + std::to_string(s.records) +
         ", \"accuracy\": " + FormatG(s.accuracy_pct, 15) +
         ", \"recall\": " + FormatG(s.recall_pct, 15) + ", \"tp\": " + std::to_string(s.tp) +
         ", \"fp\": " + std::to_string(s.fp) + ", \"tn\": " + std::to_string(s.tn) +
         ", \"fn\": " + std::to_string(s.fn) + "}";
}

std::string FitJson(const datasets::ThresholdFit& fit) {
  return "{\"h\": " + FormatG(fit.h, 15) + ", \"accuracy\": " + FormatG(fit.accuracy_pct, 15) +
         ", \"lo\": " + FormatG(fit.lo, 15) + ", \"hi\": " + FormatG(fit.hi, 15) +
         ", \"resamples\": " + std::to_string(fit.resamples) + "}";
}

std::string ProbitJson(const datasets::ProbitFit& p) {
  return "{\"mu\": " + FormatG(p.mu, 15) + ", \"sigma\": " + FormatG(p.sigma, 15) +
         ", \"mu_lo\": " + FormatG(p.mu_lo, 15) + ", \"mu_hi\": " + FormatG(p.mu_hi, 15) +
         ", \"sigma_lo\": " + FormatG(p.sigma_lo, 15) +
         ", \"sigma_hi\": " + FormatG(p.sigma_hi, 15) +
         ", \"log_likelihood\": " + FormatG(p.log_likelihood, 15) +
         ", \"records\": " + std::to_string(p.records) +
         ", \"yields\": " + std::to_string(p.yields) +
         ", \"resamples\": " + std::to_string(p.resamples) +
         ", \"degenerate\": " + std::to_string(p.degenerate) + "}";
}

void PrintScore(const char* name, const datasets::IntentScore& s) {
  std::printf("  %-28s accuracy %6.2f %%  recall %6.2f %%  (TP %d, FP %d, TN %d, FN %d)\n", name,
              s.accuracy_pct, s.recall_pct, s.tp, s.fp, s.tn, s.fn);
}

int RunIntentEval(const IntentFlags& f) {
  const auto samples = datasets::LoadIntentSamples(f.data, f.control);
  const auto paper = datasets::ScoreRule(samples, f.h, false);
  const auto physical = datasets::ScoreRule(samples, f.h, true);
  const auto majority = datasets::MajorityBaseline(samples);
  datasets::ThresholdFit fit_paper, fit_physical;
  if (f.fit) {
    fit_paper = datasets::FitThreshold(samples, false, f.resamples, f.seed);
    fit_physical = datasets::FitThreshold(samples, true, f.resamples, f.seed);
  }
  datasets::ProbitFit drivers;
  if (f.fit_drivers) {
    try {
      drivers = datasets::FitYieldProbit(samples, f.resamples, f.seed);
    } catch (const InputError& e) {
      throw InputError(f.data + ": --fit-drivers on the " + f.control +
                       " interactions: " + e.what());
    }
  }
  if (f.json) {
    std::string s =
        "{\"records\": " + std::to_string(paper.records) +
        ", \"accuracy\": " + FormatG(paper.accuracy_pct, 15) +
        ", \"recall\": " + FormatG(paper.recall_pct, 15) + ", \"h\": " + FormatG(f.h, 15) +
        ", \"control\": \"" + f.control + "\", \"paper\": " + ScoreJson(paper) +
        ", \"physical\": " + ScoreJson(physical) + ", \"majority\": " + ScoreJson(majority);
    if (f.fit) {
      s += ", \"fit\": {\"paper\": " + FitJson(fit_paper) +
           ", \"physical\": " + FitJson(fit_physical) + "}";
    }
    if (f.curve) {
      std::string bins;
      for (const auto& b : datasets::YieldCurve(samples, kCurveEdges)) {
        bins += std::string(bins.empty() ? "" : ", ") +
                "{\"lo\": " + (std::isfinite(b.lo) ? FormatG(b.lo, 15) : "null") +
                ", \"hi\": " + (std::isfinite(b.hi) ? FormatG(b.hi, 15) : "null") +
                ", \"records\": " + std::to_string(b.records) +
                ", \"yields\": " + std::to_string(b.yields) + "}";
      }
      s += ", \"curve\": [" + bins + "]";
    }
    if (f.fit_drivers) s += ", \"drivers\": " + ProbitJson(drivers);
    std::printf("%s}\n", s.c_str());
    return kExitOk;
  }
  int preempts = paper.tp + paper.fn;
  std::printf("data: %s, %d %s interactions (%d preempt, %d yield), H = %g m/s^2\n", f.data.c_str(),
              paper.records, f.control.c_str(), preempts, paper.records - preempts, f.h);
  PrintScore("paper rule (a_c > H yields)", paper);
  PrintScore("physical (ã_c > H yields)", physical);
  PrintScore("majority class", majority);
  if (f.curve) {
    std::printf("yield curve over ã_c [m/s^2]: bin, interactions, yields, share\n");
    for (const auto& b : datasets::YieldCurve(samples, kCurveEdges)) {
      std::printf(
          "  (%s, %s]  %5d  %5d  %s\n", FormatG(b.lo, 3).c_str(), FormatG(b.hi, 3).c_str(),
          b.records, b.yields,
          b.records > 0 ? (FormatFixed(100.0 * b.yields / b.records, 1) + " %").c_str() : "–");
    }
  }
  if (f.fit) {
    std::printf("best H (bootstrap %d resamples, seed %lld, 90 %% interval):\n", f.resamples,
                f.seed);
    std::printf("  paper rule: H* = %.3f m/s^2 [%.3f, %.3f], accuracy %.2f %%\n", fit_paper.h,
                fit_paper.lo, fit_paper.hi, fit_paper.accuracy_pct);
    std::printf("  physical:   H* = %.3f m/s^2 [%.3f, %.3f], accuracy %.2f %%\n", fit_physical.h,
                fit_physical.lo, fit_physical.hi, fit_physical.accuracy_pct);
  }
  if (f.fit_drivers) {
    std::printf(
        "driver thresholds H_i ~ N(mu, sigma), P(yield | ã_c) = Phi((ã_c - mu) / sigma), maximum "
        "likelihood on %d interactions (%d yields); bootstrap %d resamples, seed %lld, 90 %% "
        "interval (%d resamples without a fit left out):\n",
        drivers.records, drivers.yields, drivers.resamples, f.seed, drivers.degenerate);
    std::printf("  mu    = %.3f m/s^2 [%.3f, %.3f]\n", drivers.mu, drivers.mu_lo, drivers.mu_hi);
    std::printf("  sigma = %.3f m/s^2 [%.3f, %.3f]\n", drivers.sigma, drivers.sigma_lo,
                drivers.sigma_hi);
    std::printf("  log-likelihood %.3f nats\n", drivers.log_likelihood);
  }
  return kExitOk;
}

}  // namespace

void AddImportCommand(CLI::App& data, Action& action) {
  auto f = std::make_shared<ImportFlags>();
  CLI::App* cmd = data.add_subcommand(
      "import", "Left turns and oncoming interactions from recorded tracks on a Lanelet2 map");
  cmd->add_option("--format", f->format, "Track format")->check(CLI::IsMember({"interaction"}));
  cmd->add_option("--tracks", f->tracks, "Track CSV files (vehicle_tracks_NNN.csv)")
      ->required()
      ->expected(1, -1);
  cmd->add_option("--map", f->map, "Lanelet2 map (.osm)")->required();
  cmd->add_option("--out", f->out, "Output folder")->required();
  cmd->add_option("--max-gap", f->max_gap_s, "Pairs passing the conflict point within [s]")
      ->check(CLI::Range(0.1, 60.0));
  cmd->callback([&action, f] { action = [f] { return RunImport(*f); }; });
}

void AddIntentCommands(CLI::App& app, Action& action) {
  CLI::App* intent = app.add_subcommand("intent", "Intention prediction on recorded interactions");
  intent->require_subcommand(1);
  auto f = std::make_shared<IntentFlags>();
  CLI::App* eval =
      intent->add_subcommand("eval", "Table 1 on interactions.csv (turnlab data import)");
  eval->add_option("--data", f->data, "interactions.csv")->required();
  eval->add_option("--h", f->h, "Threshold H [m/s^2]")->check(CLI::Range(-20.0, 20.0));
  eval->add_flag("--json", f->json, "Print JSON");
  eval->add_flag("--fit", f->fit, "Fit H with a bootstrap 90 % interval");
  eval->add_flag("--curve", f->curve, "Print the yield share per ã_c bin");
  eval->add_flag("--fit-drivers", f->fit_drivers,
                 "Fit the driver model's threshold distribution N(mu, sigma) to the yields (probit "
                 "in ã_c) with a bootstrap 90 % interval");
  eval->add_option("--control", f->control, "Class of interactions")
      ->check(CLI::IsMember({"permissive", "stop", "all_way_stop", "all"}));
  eval->add_option("--resamples", f->resamples, "Bootstrap resamples")
      ->check(CLI::Range(0, 100000));
  eval->add_option("--seed", f->seed, "Bootstrap seed")
      ->check(CLI::Range(0LL, 9223372036854775807LL));
  eval->callback([&action, f] { action = [f] { return RunIntentEval(*f); }; });
}

}  // namespace turnlab::app
