// turnlab peer sumo SCENARIO --out DIR: SUMO's left-turner on the scenario's traffic, written
// as a run folder (docs/sumo.md) that `turnlab score` and `turnlab render` read like any other.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "app/cli.h"
#include "common/atomic_file.h"
#include "logs/outputs.h"
#include "peer/sumo_outputs.h"
#include "peer/sumo_peer.h"
#include "sim/run_log.h"

namespace turnlab::app {
namespace {

namespace fs = std::filesystem;

struct PeerFlags {
  std::string scenario;
  std::string out;
  peer::SumoOptions sumo;
};

// Runs SUMO into DIR/sumo/ and writes DIR as a run folder, with SUMO's own least PET beside
// turnlab's.
int RunSumoPeer(const PeerFlags& f) {
  const sim::Scenario scenario = LoadScenarioArgument(f.scenario);
  const fs::path out =
      f.out.empty() ? fs::path("out") / (scenario.name + "-sumo") : fs::path(f.out);
  const fs::path work = out / "sumo";
  const sim::RunLog log = peer::RunSumoPeer(scenario, f.sumo, work);
  WriteFileAtomic(out / "scene.json", logs::SceneJson(scenario));
  const auto files = logs::WriteRunOutputs(log, out);
  std::printf("%s: %s (%s) with SUMO's left-turner, seed %d, %.1f s simulated\n",
              scenario.name.c_str(), std::string(sim::ToString(log.status)).c_str(),
              log.message.c_str(), scenario.seed, log.end_time);
  if (log.travel_time >= 0.0) std::printf("  travel time %.2f s\n", log.travel_time);
  std::ifstream ssm(work / "ssm.xml", std::ios::binary);
  std::ostringstream text;
  text << ssm.rdbuf();
  const double pet = peer::SsmMinPet(text.str(), (work / "ssm.xml").string());
  if (std::isfinite(pet)) std::printf("  SUMO's SSM: least PET %.2f s\n", pet);
  std::printf("  outputs in %s: scene.json", out.string().c_str());
  for (const auto& p : files) std::printf(" %s", p.filename().string().c_str());
  std::printf("; SUMO's inputs and outputs in %s\n", work.string().c_str());
  return kExitOk;
}

}  // namespace

void AddPeerCommands(CLI::App& app, Action& action) {
  CLI::App* peer = app.add_subcommand("peer",
                                      "Run a traffic simulator's own left-turner on a "
                                      "scenario's traffic, as a run folder");
  peer->require_subcommand(1);
  auto flags = std::make_shared<PeerFlags>();
  CLI::App* sumo = peer->add_subcommand(
      "sumo",
      "SUMO's left-turner on the same network, signal and oncoming vehicles (docs/sumo.md)");
  sumo->add_option("scenario", flags->scenario, "Scenario file (YAML) or embedded:NAME")
      ->required();
  sumo->add_option("--out", flags->out, "Run folder (default out/<scenario name>-sumo)");
  sumo->add_option("--sumo", flags->sumo.sumo, "The sumo program (default: sumo on the PATH)");
  sumo->add_option("--netconvert", flags->sumo.netconvert,
                   "The netconvert program (default: netconvert on the PATH)");
  sumo->add_option("--time-limit", flags->sumo.time_limit_s,
                   "Wall seconds allowed to netconvert and to sumo each")
      ->check(CLI::Range(1.0, 86400.0))
      ->capture_default_str();
  sumo->callback([&action, flags] { action = [flags] { return RunSumoPeer(*flags); }; });
}

}  // namespace turnlab::app
