// turnlab data synth / gmm fit / gmm condition: the synthetic naturalistic data set and the
// conflict-point Gaussian mixtures fitted on it (paper §3.4; docs/naturalistic-data.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "app/cli.h"
#include "common/atomic_file.h"
#include "common/random.h"
#include "datasets/naturalistic_data.h"
#include "planner/icmp/gmm.h"

namespace turnlab::app {
namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto b = item.find_first_not_of(" \t");
    const auto e = item.find_last_not_of(" \t");
    out.push_back(b == std::string::npos ? std::string() : item.substr(b, e - b + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

std::vector<std::string> Names(const std::string& flag, const std::string& text) {
  std::vector<std::string> names = SplitList(text);
  for (const auto& n : names) {
    if (n.empty()) throw BadInput(flag + " \"" + text + "\": expected comma-separated names");
  }
  return names;
}

std::string Join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ",") + x;
  return s;
}

int FlowGroup(double flow) { return flow <= 800.0 ? 0 : flow <= 1200.0 ? 1 : 2; }

// ---- data synth -----------------------------------------------------------------------------

struct SynthFlags {
  int count = 3000;
  long long seed = 1;
  int max_runs = 100000;
  std::string out;
};

int RunSynth(const SynthFlags& f) {
  datasets::SynthOptions options;
  options.count = f.count;
  options.seed = static_cast<std::uint64_t>(f.seed);
  options.max_runs = f.max_runs;
  datasets::SynthStats stats;
  const auto rows = datasets::Synthesize(options, &stats, [](const datasets::SynthStats& s) {
    if (s.runs % 20 == 0) {
      std::fprintf(stderr, "synth: %d runs, %d interactions\n", s.runs, s.rows);
    }
  });
  WriteFileAtomic(f.out, datasets::InteractionsCsv(rows));
  int per_group[3][2] = {{0, 0}, {0, 0}, {0, 0}};
  for (const auto& r : rows) ++per_group[FlowGroup(r.flow_rate_vph)][r.following ? 1 : 0];
  std::printf(
      "%d interactions from %d runs (%d completed, %d collisions, %d timeouts, %d errors)\n",
      stats.rows, stats.runs, stats.completed, stats.collisions, stats.timeouts, stats.errors);
  const char* names[3] = {"low (0-800 veh/h)", "medium (801-1200 veh/h)", "high (>1200 veh/h)"};
  for (int g = 0; g < 3; ++g) {
    std::printf("  %-24s %5d leading, %5d following\n", names[g], per_group[g][0], per_group[g][1]);
  }
  std::printf("written to %s\n", f.out.c_str());
  if (stats.rows < f.count) {
    std::fprintf(stderr, "error: only %d interactions within --max-runs %d\n", stats.rows,
                 f.max_runs);
    return kExitRunError;
  }
  return kExitOk;
}

// ---- gmm fit --------------------------------------------------------------------------------

struct FitFlags {
  std::string data;
  std::string inputs;
  std::string outputs;
  int components = 0;
  int max_components = 6;
  int restarts = 5;
  long long seed = 1;
  std::string out;
  std::vector<std::string> filters;
  int holdout_every = 0;
};

std::vector<std::pair<std::string, std::string>> Filters(const std::vector<std::string>& texts) {
  std::vector<std::pair<std::string, std::string>> filters;
  for (const auto& text : texts) {
    const auto eq = text.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw BadInput("--filter \"" + text + "\": expected COLUMN=VALUE");
    }
    filters.push_back({text.substr(0, eq), text.substr(eq + 1)});
  }
  return filters;
}

// Rows i with i % every == 0 (held) or the others, in order; every 0 keeps all rows as the rest.
Eigen::MatrixXd EveryNth(const Eigen::MatrixXd& data, int every, bool held) {
  std::vector<Eigen::Index> keep;
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    if ((every > 0 && i % every == 0) == held) keep.push_back(i);
  }
  Eigen::MatrixXd out(static_cast<Eigen::Index>(keep.size()), data.cols());
  for (std::size_t k = 0; k < keep.size(); ++k)
    out.row(static_cast<Eigen::Index>(k)) = data.row(keep[k]);
  return out;
}

double MeanLogLikelihood(const planner::GaussianMixture& model, const Eigen::MatrixXd& data) {
  double sum = 0.0;
  for (Eigen::Index i = 0; i < data.rows(); ++i) {
    sum += planner::GmmLogDensity(model, data.row(i).transpose());
  }
  return sum / static_cast<double>(data.rows());
}

int RunFit(const FitFlags& f) {
  const std::vector<std::string> inputs = Names("--inputs", f.inputs);
  const std::vector<std::string> outputs = Names("--outputs", f.outputs);
  std::vector<std::string> dims = inputs;
  dims.insert(dims.end(), outputs.begin(), outputs.end());
  for (std::size_t i = 0; i < dims.size(); ++i) {
    if (std::find(dims.begin(), dims.begin() + i, dims[i]) != dims.begin() + i) {
      throw BadInput("column \"" + dims[i] + "\" given twice in --inputs/--outputs");
    }
  }
  const datasets::CsvColumns table = datasets::LoadCsvColumns(f.data, dims, Filters(f.filters));
  const Eigen::MatrixXd train = EveryNth(table.data, f.holdout_every, false);
  const Eigen::MatrixXd held = EveryNth(table.data, f.holdout_every, true);

  planner::GmmFitOptions options;
  options.components = f.components;
  options.max_components = std::max(f.max_components, options.min_components);
  options.restarts = f.restarts;
  if (const auto errors = ValidateFields(options); !errors.empty()) throw BadInput(errors.front());
  RandomStream rng(static_cast<std::uint64_t>(f.seed));
  const planner::GmmFit fit = planner::FitGmm(train, options, rng, dims);

  std::printf("data: %s, %lld of %d rows", f.data.c_str(),
              static_cast<long long>(table.data.rows()), table.lines_read);
  for (const auto& text : f.filters) std::printf(" (filter %s)", text.c_str());
  std::printf("\ninputs: %s\noutputs: %s\n", Join(inputs).c_str(), Join(outputs).c_str());
  for (const auto& s : fit.scores) {
    std::printf("  K = %d: mean log-likelihood %.6f, BIC %.3f\n", s.components,
                s.mean_log_likelihood, s.bic);
  }
  std::printf("components: %d%s\n", fit.model.components(),
              f.components == 0 ? " (chosen by BIC)" : "");
  std::printf("mean log-likelihood per sample: %.6f nats\n", fit.mean_log_likelihood);
  std::printf("BIC: %.3f\n", fit.bic);
  if (held.rows() > 0) {
    std::printf(
        "held out every %d-th row: %lld rows (fit on %lld), mean log-likelihood %.6f nats\n",
        f.holdout_every, static_cast<long long>(held.rows()), static_cast<long long>(train.rows()),
        MeanLogLikelihood(fit.model, held));
  }
  std::printf("EM iterations: %d (%s)\n", fit.iterations,
              fit.converged ? "converged" : "not converged");
  if (!f.out.empty()) {
    planner::SaveGmmYaml(f.out, fit.model);
    std::printf("model written to %s\n", f.out.c_str());
  }
  return kExitOk;
}

// A model file of the command line: its problems are the user's (exit 2).
planner::GaussianMixture LoadModel(const std::string& path) {
  try {
    return planner::LoadGmmYaml(path);
  } catch (const std::exception& e) {
    throw BadInput(e.what());
  }
}

// ---- gmm score ------------------------------------------------------------------------------

struct ScoreFlags {
  std::string model;
  std::string data;
  std::vector<std::string> filters;
  int every = 0;
};

int RunScore(const ScoreFlags& f) {
  planner::GaussianMixture model = LoadModel(f.model);
  if (model.dims.empty())
    throw BadInput(f.model + ": the model names no dims to read from the CSV");
  const datasets::CsvColumns table =
      datasets::LoadCsvColumns(f.data, model.dims, Filters(f.filters));
  const Eigen::MatrixXd rows = f.every > 0 ? EveryNth(table.data, f.every, true) : table.data;
  std::printf("model: %s (%s), data: %s, %lld rows%s\n", f.model.c_str(), Join(model.dims).c_str(),
              f.data.c_str(), static_cast<long long>(rows.rows()),
              f.every > 0 ? (" (every " + std::to_string(f.every) + "-th)").c_str() : "");
  std::printf("mean log-likelihood per sample: %.6f nats\n", MeanLogLikelihood(model, rows));
  return kExitOk;
}

// ---- gmm condition --------------------------------------------------------------------------

struct ConditionFlags {
  std::string model;
  std::string input;
  std::string inputs;   // default: every dimension but the outputs
  std::string outputs;  // default: the last dimension
};

int DimIndex(const planner::GaussianMixture& m, const std::string& name, const std::string& flag) {
  const auto it = std::find(m.dims.begin(), m.dims.end(), name);
  if (it == m.dims.end()) {
    throw BadInput(flag + ": the model has no dimension \"" + name + "\" (dims: " + Join(m.dims) +
                   ")");
  }
  return static_cast<int>(it - m.dims.begin());
}

int RunCondition(const ConditionFlags& f) {
  planner::GaussianMixture model = LoadModel(f.model);
  const int dim = model.dimension();
  if (model.dims.empty()) {
    for (int i = 0; i < dim; ++i) model.dims.push_back("x" + std::to_string(i));
  }
  std::vector<int> out_dims, in_dims;
  if (f.outputs.empty()) {
    out_dims = {dim - 1};
  } else {
    for (const auto& n : Names("--outputs", f.outputs))
      out_dims.push_back(DimIndex(model, n, "--outputs"));
  }
  if (f.inputs.empty()) {
    for (int i = 0; i < dim; ++i) {
      if (std::find(out_dims.begin(), out_dims.end(), i) == out_dims.end()) in_dims.push_back(i);
    }
  } else {
    for (const auto& n : Names("--inputs", f.inputs))
      in_dims.push_back(DimIndex(model, n, "--inputs"));
  }
  std::vector<std::string> in_names;
  for (int i : in_dims) in_names.push_back(model.dims[i]);
  const std::vector<std::string> values = SplitList(f.input);
  if (values.size() != in_dims.size()) {
    throw BadInput("--input: " + std::to_string(values.size()) + " values, expected " +
                   std::to_string(in_dims.size()) + " (" + Join(in_names) + ")");
  }
  Eigen::VectorXd x(static_cast<Eigen::Index>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(values[i], &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (values[i].empty() || used != values[i].size() || !std::isfinite(v)) {
      throw BadInput("--input: \"" + values[i] + "\" for " + in_names[i] + " is not a number");
    }
    x(static_cast<Eigen::Index>(i)) = v;
  }
  const planner::GaussianMixture cond = planner::ConditionGmm(model, in_dims, out_dims, x);
  std::printf("model: %s, %d components; given %s = %s\n", f.model.c_str(), model.components(),
              Join(in_names).c_str(), f.input.c_str());
  for (int k = 0; k < cond.components(); ++k) {
    std::printf("component %d: weight %.6f", k, cond.weights[k]);
    for (int j = 0; j < cond.dimension(); ++j) {
      std::printf(", %s mean %.6f variance %.6f", cond.dims[j].c_str(), cond.means[k](j),
                  cond.covariances[k](j, j));
    }
    std::printf("\n");
  }
  if (cond.dimension() == 1) {
    std::printf("mixture mean %.6f, quantiles 0.1 %.6f 0.5 %.6f 0.9 %.6f\n",
                planner::GmmMean(cond)(0), planner::GmmQuantile(cond, 0.1),
                planner::GmmQuantile(cond, 0.5), planner::GmmQuantile(cond, 0.9));
  }
  return kExitOk;
}

}  // namespace

void AddDataCommands(CLI::App& app, Action& action) {
  CLI::App* data = app.add_subcommand("data", "Naturalistic left-turn data: synthetic or recorded");
  data->require_subcommand(1);
  AddImportCommand(*data, action);
  auto synth_flags = std::make_shared<SynthFlags>();
  CLI::App* synth =
      data->add_subcommand("synth", "Run the human left-turn driver and record its interactions");
  synth->add_option("--count", synth_flags->count, "Interactions to record, at least")
      ->check(CLI::Range(1, 10000000));
  synth->add_option("--seed", synth_flags->seed, "Seed of every run")
      ->check(CLI::Range(0LL, 9223372036854775807LL));
  synth->add_option("--max-runs", synth_flags->max_runs, "Give up after this many runs")
      ->check(CLI::Range(1, 100000000));
  synth->add_option("--out", synth_flags->out, "Output CSV file")->required();
  synth->callback(
      [&action, synth_flags] { action = [synth_flags] { return RunSynth(*synth_flags); }; });

  CLI::App* gmm = app.add_subcommand("gmm", "Conflict-point Gaussian mixtures");
  gmm->require_subcommand(1);
  auto fit_flags = std::make_shared<FitFlags>();
  CLI::App* fit = gmm->add_subcommand("fit", "Fit a Gaussian mixture to CSV columns by EM");
  fit->add_option("--data", fit_flags->data, "CSV file with a header")->required();
  fit->add_option("--inputs", fit_flags->inputs, "Input columns, comma-separated")->required();
  fit->add_option("--outputs", fit_flags->outputs, "Output columns, comma-separated")->required();
  fit->add_option("--components", fit_flags->components, "Components K (0 or omitted: BIC)")
      ->check(CLI::Range(0, 100));
  fit->add_option("--max-components", fit_flags->max_components, "Largest K tried by BIC")
      ->check(CLI::Range(1, 100));
  fit->add_option("--restarts", fit_flags->restarts, "EM restarts per K")
      ->check(CLI::Range(1, 1000));
  fit->add_option("--seed", fit_flags->seed, "Seed of the k-means++ starts")
      ->check(CLI::Range(0LL, 9223372036854775807LL));
  fit->add_option("--out", fit_flags->out, "Write the model as YAML");
  fit->add_option("--filter", fit_flags->filters, "Keep rows with COLUMN=VALUE (repeatable)");
  fit->add_option("--holdout-every", fit_flags->holdout_every,
                  "Hold out every N-th kept row (0, 3, 6, ...) and score the model on them")
      ->check(CLI::Range(2, 1000000));
  fit->callback([&action, fit_flags] { action = [fit_flags] { return RunFit(*fit_flags); }; });

  auto score_flags = std::make_shared<ScoreFlags>();
  CLI::App* score = gmm->add_subcommand(
      "score", "Mean log-likelihood of a model on CSV rows (columns: its dims)");
  score->add_option("--model", score_flags->model, "Model YAML (gmm fit --out)")->required();
  score->add_option("--data", score_flags->data, "CSV file with a header")->required();
  score->add_option("--filter", score_flags->filters, "Keep rows with COLUMN=VALUE (repeatable)");
  score
      ->add_option("--every", score_flags->every,
                   "Score only every N-th kept row (the rows gmm fit --holdout-every N holds out)")
      ->check(CLI::Range(2, 1000000));
  score->callback(
      [&action, score_flags] { action = [score_flags] { return RunScore(*score_flags); }; });

  auto cond_flags = std::make_shared<ConditionFlags>();
  CLI::App* cond = gmm->add_subcommand(
      "condition", "Conditional mixture of the outputs given input values (eqs. 9-11)");
  cond->add_option("--model", cond_flags->model, "Model YAML (gmm fit --out)")->required();
  cond->add_option("--input", cond_flags->input, "Values of the input dims, comma-separated")
      ->required()
      ->allow_extra_args(false);
  cond->add_option("--inputs", cond_flags->inputs,
                   "Input dims by name (default: all but the outputs, in model order)");
  cond->add_option("--outputs", cond_flags->outputs, "Output dims by name (default: the last)");
  cond->callback(
      [&action, cond_flags] { action = [cond_flags] { return RunCondition(*cond_flags); }; });
}

}  // namespace turnlab::app
