// summary.json and history.csv of one run.
#pragma once
#include <string>

#include "core/step/simulation.hpp"
#include "io/scene.hpp"

namespace fictio::io {

struct RunInfo {
  int threads = 1;
  std::string scene_path;
  std::string fields_pvd;  // "" when no fields were written
};

std::string summary_json(const Scene& scene, const RunResult& result, const RunInfo& info);
// Every resolved scene key as a JSON object (the "parameters" of every summary.json).
std::string parameters_json(const Scene& scene);
void write_summary(const std::string& dir, const Scene& scene, const RunResult& result,
                   const RunInfo& info);

// "key = value  # unit  (origin)" lines for `fictio check`, then the derived parameters.
std::string describe_scene(const Scene& scene);

}  // namespace fictio::io
