#include "sim/embedded_scenarios.h"

#include <stdexcept>
#include <string>

#include "sim/scenario_loader.h"

namespace turnlab::sim {
namespace {

struct EmbeddedEntry {
  std::string_view name;
  std::string_view text;
};

// {"default", R"turnlab_yaml(...)turnlab_yaml"}, ... in file-name order
constexpr EmbeddedEntry kEmbedded[] = {
#include "sim/embedded_scenarios_data.inc"
};

}  // namespace

std::vector<std::string_view> EmbeddedScenarioNames() {
  std::vector<std::string_view> names;
  for (const auto& e : kEmbedded) names.push_back(e.name);
  return names;
}

std::string_view EmbeddedScenario(std::string_view name) {
  for (const auto& e : kEmbedded) {
    if (e.name == name) return e.text;
  }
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
