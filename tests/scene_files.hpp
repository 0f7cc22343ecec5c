// Scene files written by the tests, and the error a scene gives (shared by the scene tests).
#pragma once
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/scene.hpp"

namespace fictio::test {

// TEXT into <temp>/<folder>/<name>; returns the path.
inline std::string write_scene(const std::string& folder, const std::string& name,
                               const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / folder;
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  return path;
}

// The SceneError's message of loading PATH with SETS ("" when it loads).
inline std::string error_of(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    io::load_scene(path, sets);
  } catch (const io::SceneError& e) {
    return e.what();
  }
  return "";
}

}  // namespace fictio::test
