// The soak's findings (assets/studies/soak.yaml, docs/reliability.md), each a scenario under
// tests/sim/data/soak/ with only the fields that differ from the default scenario. Each file says
// what it must give in a line "# expect: completed" or "# expect: timeout", and may ask for a
// least PET in a line "# expect PET >= 1.0" (seconds); none may collide.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "eval/metrics.h"
#include "sim/scenario_loader.h"
#include "sim/simulation.h"

namespace turnlab::sim {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Findings() {
  std::vector<fs::path> files;
  for (const auto& e :
       fs::directory_iterator(fs::path(TURNLAB_SOURCE_DIR) / "tests/sim/data/soak")) {
    if (e.path().extension() == ".yaml") files.push_back(e.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

// The status named by the file's "# expect: STATUS" line ("" when it has none).
std::string Expected(const fs::path& file) {
  std::ifstream in(file);
  const std::string key = "# expect: ";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) == 0) return line.substr(key.size());
  }
  return "";
}

// The least PET [s] named by the file's "# expect PET >= X" line (NaN when it has none).
double ExpectedPet(const fs::path& file) {
  std::ifstream in(file);
  const std::string key = "# expect PET >= ";
  for (std::string line; std::getline(in, line);) {
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(key.size()));
  }
  return std::numeric_limits<double>::quiet_NaN();
}

TEST(SoakFindings, EveryFindingRunsAsItsFileExpectsWithoutCollision) {
  const std::vector<fs::path> files = Findings();
  ASSERT_FALSE(files.empty());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    const std::string expected = Expected(file);
    ASSERT_TRUE(expected == "completed" || expected == "timeout")
        << "expected a line '# expect: completed' or '# expect: timeout'";
    const RunLog log = RunScenario(LoadScenarioFile(file.string()));
    EXPECT_NE(log.status, RunStatus::kCollision) << log.message;
    EXPECT_EQ(std::string(ToString(log.status)), expected) << log.message;
    if (const double pet = ExpectedPet(file); !std::isnan(pet)) {
      EXPECT_GE(eval::ComputeMetrics(log).pet_s, pet);  // NaN (no conflict) fails too
    }
  }
}

}  // namespace
}  // namespace turnlab::sim
