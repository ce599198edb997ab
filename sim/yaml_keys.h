// The keys of a YAML map as the loaders of scenario and study files read them: in file order,
// with their lines, a key that is not a plain scalar or that repeats an earlier key of the same
// map reported and flagged. Included only by the .cpp files of loaders that link yaml-cpp
// (sim/scenario_loader.cpp, study/study.cpp).
#pragma once

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>
#include <vector>

namespace turnlab::sim {

/// One key of a YAML map.
struct MapKey {
  YAML::Node key;
  YAML::Node value;
  std::string name;  // the key's text; "?" when it is not a scalar
  int line = 0;      // 1-based line of the key; 0 when unknown
  bool bad = false;  // not a plain key, or a repeat: reported, to be skipped
};

/// Reports a problem at `line` of the key `name` with `message`.
using KeyProblem = std::function<void(int line, const std::string& name, std::string message)>;

/// The keys of `map` (none when it is not a map). A key that is a map or a sequence ("expected
/// a plain key, got a map") or repeats an earlier key ("duplicate key (first given on line
/// N)") goes to `problem` and is flagged bad. Linear in the number of keys (a hash of the
/// names seen).
std::vector<MapKey> MapKeys(const YAML::Node& map, const KeyProblem& problem);

/// The 1-based line of `n`, 0 when unknown.
int LineOf(const YAML::Node& n);

/// What `n` is, for messages: "a sequence", "a map", "nothing (null)" or "a scalar".
const char* KindOf(const YAML::Node& n);

}  // namespace turnlab::sim
