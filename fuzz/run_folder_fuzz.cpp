// libFuzzer target: the run-folder reader (logs/run_folder.h) that `turnlab score` and `turnlab
// render` share. A run folder of a short run of the default scenario is written once; each input
// replaces one of its files (the first byte picks which, the rest is the file) and the folder is
// read back and scored. Any content gives a run log or an InputError (exit 2).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "common/error.h"
#include "eval/metrics.h"
#include "logs/outputs.h"
#include "logs/run_folder.h"
#include "sim/embedded_scenarios.h"
#include "sim/simulation.h"

namespace {

namespace fs = std::filesystem;

// the files of a run folder, in the order of the first byte of an input
constexpr const char* kFiles[] = {"summary.json", "ego.csv",     "tracks.csv",
                                  "drivers.csv",  "plans.jsonl", "scenario.yaml"};

fs::path base_dir, work_dir;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  const fs::path root =
      fs::temp_directory_path() / ("turnlab_fuzz_run_" + std::to_string(getpid()));
  base_dir = root / "base";
  work_dir = root / "work";
  turnlab::sim::Scenario s = turnlab::sim::LoadEmbeddedScenario("default");
  s.duration_s = 4.0;  // small files: many executions per second
  turnlab::logs::WriteRunOutputs(turnlab::sim::RunScenario(s), base_dir);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  fs::remove_all(work_dir);
  fs::copy(base_dir, work_dir);
  const char* file = kFiles[data[0] % (sizeof(kFiles) / sizeof(kFiles[0]))];
  std::ofstream(work_dir / file, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  try {
    (void)turnlab::eval::ComputeMetrics(turnlab::logs::ReadRunFolder(work_dir));
  } catch (const turnlab::InputError&) {
  }
  return 0;
}
