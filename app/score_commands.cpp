// turnlab score RUN_DIR: recomputes a run's metrics (eval/metrics.h, docs/metrics.md) from its
// folder without simulating, prints them, and with --write replaces the "metrics" object of the
// folder's summary.json.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "app/cli.h"
#include "common/atomic_file.h"
#include "eval/metrics.h"
#include "logs/run_folder.h"

namespace turnlab::app {
namespace {

struct ScoreFlags {
  std::string dir;
  bool write = false;
  bool json = false;
};

// Prints the columns, one per line, then the per-vehicle PETs and the prediction records.
void PrintMetrics(const eval::RunMetrics& m) {
  for (const auto& [name, value, count] : m.Columns()) {
    if (std::isnan(value)) {
      std::printf("  %-20s -\n", name.c_str());
    } else {
      std::printf("  %-20s %.6g\n", name.c_str(), value);
    }
  }
  if (!m.pets.empty()) {
    std::printf("  PET per vehicle (s): first in, ego in-out, vehicle in-out\n");
    for (const auto& p : m.pets) {
      std::printf("    #%-4d %8.3f  %-7s  ego %.2f-%.2f  vehicle %.2f-%.2f\n", p.vehicle_id, p.pet,
                  p.ego_first ? "ego" : "vehicle", p.ego_enter, p.ego_exit, p.vehicle_enter,
                  p.vehicle_exit);
    }
  }
  if (!m.predictions.empty()) {
    std::printf("  intention prediction (cycle t, predicted, actual, order-based)\n");
    for (const auto& r : m.predictions) {
      std::printf("    #%-4d %6.1f  %-8s %-8s %-8s%s\n", r.vehicle_id, r.cycle_t,
                  r.predicted.c_str(), r.actual.c_str(), r.order_actual.c_str(),
                  r.at_commitment ? "  (at commitment)" : "");
    }
  }
}

// Replaces the "metrics" object of DIR/summary.json, keeping every other key and their order.
void WriteMetrics(const std::filesystem::path& dir, const eval::RunMetrics& m) {
  const std::filesystem::path path = dir / "summary.json";
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::ordered_json j = nlohmann::ordered_json::parse(ss.str(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) {
    throw BadInput(path.string() + ": not a valid JSON object");
  }
  j["metrics"] = nlohmann::ordered_json::parse(eval::MetricsJson(m));
  WriteFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace

void AddScoreCommands(CLI::App& app, Action& action) {
  auto flags = std::make_shared<ScoreFlags>();
  CLI::App* score =
      app.add_subcommand("score", "Recompute a run's metrics from its folder, without simulating");
  score->add_option("run_dir", flags->dir, "Run folder written by turnlab run")->required();
  score->add_flag("--write", flags->write,
                  "Replace the metrics object of the folder's summary.json");
  score->add_flag("--json", flags->json, "Print the metrics as the JSON object of summary.json");
  score->callback([&action, flags] {
    action = [flags] {
      const sim::RunLog log = logs::ReadRunFolder(flags->dir);
      const eval::RunMetrics m = eval::ComputeMetrics(log);
      if (flags->json) {
        std::printf("%s\n", eval::MetricsJson(m).c_str());
      } else {
        std::printf("%s: %s with planner %s, %s, %.1f s\n", flags->dir.c_str(),
                    log.scenario.name.c_str(), log.planner.c_str(),
                    std::string(sim::ToString(log.status)).c_str(), log.end_time);
        PrintMetrics(m);
      }
      if (flags->write) {
        WriteMetrics(flags->dir, m);
        if (!flags->json) std::printf("  metrics written to %s/summary.json\n", flags->dir.c_str());
      }
      return kExitOk;
    };
  });
}

}  // namespace turnlab::app
