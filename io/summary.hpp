// summary.json and history.csv of one run.
#pragma once
#include <string>
#include <vector>

#include "core/step/plan.hpp"
#include "core/step/simulation.hpp"
#include "io/scene.hpp"

namespace fictio::io {

// summary.json of every kind of run (gas, coupled, dem, pack) opens with the same header:
//   "schema": "fictio.summary/1", "program": {name, version, commit}, "command", "date" (UTC,
//   when written), "scene", "threads", "kind" (the plan's), "status", "plan", "parameters"
//   (every resolved scene key, typed), "timings_s" (nested per stage id), "peak_memory_MiB"
// then the results of its kind. summary_header_json writes the opening brace and these keys,
// each line ending ",\n"; the writer of the kind goes on and closes the object.
inline constexpr const char* summary_schema = "fictio.summary/1";

// Wall seconds of a stage; with parts, an object {"total": seconds, part...}.
struct Timing {
  std::string id;
  double seconds = 0.0;
  std::vector<Timing> parts = {};
};
std::string timings_json(const std::vector<Timing>& timings);

struct SummaryHeader {
  const Scene& scene;
  const Plan& plan;
  std::string status;  // "done", "trouble", "not_converged" (steady gas), "not_settled" (pack)
  int threads = 1;
  std::vector<Timing> timings;  // "total", "setup", "step" (per stage id), "output", ...
};
std::string summary_header_json(const SummaryHeader& header);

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

// "key = value  # unit  (origin)" lines for `fictio check`, then the derived parameters, the
// time steps (the gas Δt in every mode) and the plan's text.
std::string describe_scene(const Scene& scene, const Plan& plan);

}  // namespace fictio::io
