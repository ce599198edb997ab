#include "sim/yaml_keys.h"

#include <unordered_map>

namespace turnlab::sim {

int LineOf(const YAML::Node& n) {
  const YAML::Mark m = n.Mark();
  return m.is_null() || m.line < 0 ? 0 : m.line + 1;
}

const char* KindOf(const YAML::Node& n) {
  if (n.IsSequence()) return "a sequence";
  if (n.IsMap()) return "a map";
  if (n.IsNull()) return "nothing (null)";
  return "a scalar";
}

std::vector<MapKey> MapKeys(const YAML::Node& map, const KeyProblem& problem) {
  std::vector<MapKey> keys;
  if (!map.IsMap()) return keys;
  std::unordered_map<std::string, int> first_line;  // key -> line of its first occurrence
  for (auto it = map.begin(); it != map.end(); ++it) {
    MapKey k{it->first, it->second, "?", LineOf(it->first), false};
    if (!k.key.IsScalar()) {
      problem(k.line, k.name, std::string("expected a plain key, got ") + KindOf(k.key));
      k.bad = true;
    } else {
      k.name = k.key.Scalar();
      if (const auto [first, fresh] = first_line.emplace(k.name, k.line); !fresh) {
        problem(k.line, k.name,
                "duplicate key (first given on line " + std::to_string(first->second) + ")");
        k.bad = true;
      }
    }
    keys.push_back(std::move(k));
  }
  return keys;
}

}  // namespace turnlab::sim
