#include "sim/embedded_scenarios.h"

#include <stdexcept>
#include <string>

#include "common/embedded_file.h"
#include "sim/scenario_loader.h"

namespace turnlab::sim {
namespace {

// {"default", R"turnlab_embed(...)turnlab_embed"}, ... in file-name order
constexpr EmbeddedFile kEmbedded[] = {
#include "sim/embedded_scenarios_data.inc"
};

}  // namespace

std::vector<std::string_view> EmbeddedScenarioNames() {
  std::vector<std::string_view> names;
  for (const auto& e : kEmbedded) names.push_back(e.name);
  return names;
}

std::string_view EmbeddedScenario(std::string_view name) {
  if (const auto text = FindEmbedded(kEmbedded, name)) return *text;
  std::string known;
  for (const auto& e : kEmbedded) known += (known.empty() ? "" : ", ") + std::string(e.name);
  throw std::out_of_range("no embedded scenario \"" + std::string(name) + "\"; expected one of " +
                          known);
}

Scenario LoadEmbeddedScenario(std::string_view name) {
  const std::string_view text = EmbeddedScenario(name);
  return LoadScenarioText(text, "<embedded>/" + std::string(name) + ".yaml");
}

}  // namespace turnlab::sim
