// libFuzzer target: a study file (study/study.h), loaded and, when small, expanded into its
// runs. Any text is either a study or an InputError (exit 2); anything else is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "common/error.h"
#include "study/study.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const turnlab::study::StudySpec spec = turnlab::study::LoadStudyText(text, "fuzz.yaml", ".");
    // the expansion resolves every run's scenario: keep an execution short
    std::size_t runs =
        spec.cells.size() * static_cast<std::size_t>(spec.scenarios) * spec.planners.size();
    for (const auto& axis : spec.sweep) runs *= axis.values.size();
    if (runs <= 64) (void)turnlab::study::ExpandStudy(spec);
  } catch (const turnlab::InputError&) {
  }
  return 0;
}
