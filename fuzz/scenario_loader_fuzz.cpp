// libFuzzer target: a scenario file (sim/scenario_loader.h). Any text is either a scenario or an
// InputError (exit 2); any other exception, a crash, a hang or a sanitizer report is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/error.h"
#include "sim/scenario_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const turnlab::sim::Scenario s = turnlab::sim::LoadScenarioText(text, "fuzz.yaml");
    // what run folders carry must load back
    (void)turnlab::sim::LoadScenarioText(turnlab::sim::SaveScenarioYaml(s), "saved.yaml");
  } catch (const turnlab::InputError&) {
  }
  return 0;
}
