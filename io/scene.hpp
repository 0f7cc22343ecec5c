// Scene files: TOML in sections with SI units, validated in one place.
// Every key has a schema entry (type, default, range, unit); `--set key=value` overrides any.
// Errors throw SceneError naming the file and line (or the flag), the key, and what was expected.
#pragma once
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "core/step/simulation.hpp"

namespace fictio::io {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using SceneValue = std::variant<double, long long, bool, std::string, Vec3>;

struct SceneEntry {
  SceneValue value;
  std::string origin;  // "file.toml:12", "--set", or "default"
};

struct Scene {
  std::string path;
  std::map<std::string, SceneEntry> entries;  // every schema key, resolved
  SimulationConfig config;
};

// Loads a scene, applies `key=value` overrides in order, validates, derives the config.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// Every known key, in schema order, as the validator knows it (what `fictio keys` lists).
struct KeyInfo {
  std::string key, unit, description;
  std::string type;           // "number", "integer", "bool", "string", "3 numbers"
  std::string default_value;  // as TOML: 0.005, "steady", [0.15, 0.15, 0.6]
  std::string range;          // numbers the validator accepts: "> 0", "in [0, 1)"; "" any
  std::vector<std::string> choices;  // strings the validator accepts; empty: any
  std::string checked_elsewhere;     // words for a check made by a parser or across keys
  std::string inherits;              // unset: takes this key's value
};
std::vector<KeyInfo> scene_keys();

// A key's allowed values in words: its range or choices, then checked_elsewhere.
std::string allowed_in_words(const KeyInfo& k);

std::string format_value(const SceneValue& v);

}  // namespace fictio::io
