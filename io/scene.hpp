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

// Every known key, in schema order: key, unit, description.
struct KeyInfo {
  std::string key, unit, description;
};
std::vector<KeyInfo> scene_keys();

std::string format_value(const SceneValue& v);

}  // namespace fictio::io
