// `fictio run`: one scene, its fields, summary.json and history.csv.
#include <tbb/task_arena.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <set>
#include <sstream>

#include "app/commands.hpp"
#include "app/out_dir.hpp"
#include "app/run_log.hpp"
#include "app/signals.hpp"
#include "io/coupled_scene.hpp"
#include "io/dem/bed_file.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/plan_scene.hpp"
#include "io/summary.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::app {

std::string default_out_dir(const std::string& scene_path) {
  return "runs/" + std::filesystem::path(scene_path).stem().string();
}

Plan plan_of(const io::Scene& scene, bool packing) {
  if (io::is_coupled_scene(scene))
    return make_plan(io::plan_scene(io::coupled_scene(scene), scene.config.output));
  if (io::is_dem_scene(scene)) return make_plan(io::plan_scene_dem(packing));
  return make_plan(fictio::plan_scene(scene.config));
}

void vet_keys(const io::Scene& scene, const Plan& plan) {
  const std::vector<std::string> warnings = io::unused_key_warnings(scene, plan);
  // each line once per process: the members of a sweep share their scene's warnings
  static std::mutex mutex;
  static std::set<std::string> printed;
  const std::lock_guard<std::mutex> lock(mutex);
  for (const std::string& w : warnings)
    if (printed.insert(w).second) std::cerr << w << "\n";
}

// The scene's config, with a frozen bed's particles loaded from its file (before anything is
// written: a bad file is bad input).
SimulationConfig prepared_config(const io::Scene& scene) {
  SimulationConfig config = scene.config;
  BedConfig& bed = config.bed;
  if (bed.kind != BedKind::Frozen) return config;
  // box and diameter (io/dem/bed_file.hpp); a frozen bed's density is not used
  const io::BedFile file = io::load_scene_bed(scene, "bed.file", bed.file, false);
  const auto& p = file.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    bed.frozen_centres_m.push_back(p.position[i].array());
    bed.frozen_radii_m.push_back(p.radius[i]);
  }
  return config;
}

void write_trace(const Trace& trace, const std::string& path) {
  if (path.empty()) return;
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "w");
  const std::string json = trace.json();
  const bool ok = f && std::fwrite(json.data(), 1, json.size(), f) == json.size();
  if (f) std::fclose(f);
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write the trace " + path);
  }
}

RunResult run_scene(const io::Scene& scene, const RunOptions& options) {
  const Plan plan = plan_of(scene);
  vet_keys(scene, plan);
  SimulationConfig config = prepared_config(scene);
  config.run.schedule = options.schedule;
  check_out_dir(options.out_dir, options.overwrite);
  Trace trace;
  prepare_out_dir(options.out_dir, options.overwrite);
  RunLog log(options.quiet);
  log.open(options.out_dir);
  for (const std::string& w : io::unused_key_warnings(scene, plan)) log.record(w);
  io::PvdSeries series(options.out_dir, "fields"), iso_series(options.out_dir, "void_iso");
  std::string pvd;
  auto on_output = [&](const Simulation& sim, int step, double time_s, const std::string& label) {
    const auto files =
        io::write_gas_output(sim, options.out_dir, label, sim.config().output.isosurface_level);
    const double t = sim.config().gas.transient ? time_s : double(step);
    series.add(t, files.fields);
    if (!files.isosurface.empty()) iso_series.add(t, files.isosurface);
    pvd = "fields.pvd";
  };

  const auto start = std::chrono::steady_clock::now();
  auto on_progress = [&](const Progress& p) {
    if (!log.progress_due() && p.step != 1) return;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - start).count();
    char line[256];
    if (p.end_time_s > 0.0 && scene.config.gas.transient) {
      const double eta = p.time_s > 0 ? elapsed * (p.end_time_s - p.time_s) / p.time_s : 0.0;
      std::snprintf(line, sizeof line,
                    "t = %.4g / %.4g s  step %d  %.1f steps/s  residual %.2e  ETA %.0f s", p.time_s,
                    p.end_time_s, p.step, p.step / std::max(elapsed, 1e-9), p.residual, eta);
    } else {
      std::snprintf(line, sizeof line, "iteration %d / %d  %.1f it/s  residual %.2e  monitor %.6g",
                    p.step, p.max_steps, p.step / std::max(elapsed, 1e-9), p.residual, p.monitor);
    }
    log.progress(line, p.step == 1);
  };

  RunResult result;
  tbb::task_arena arena(options.threads);
  arena.execute([&] {
    Simulation sim(config);
    if (!options.trace_path.empty()) sim.set_trace(&trace);
    // (quiet: the log's progress lines only); SIGINT / SIGTERM end it between iterations
    result = sim.run(on_output, on_progress, [] { return stop_signal() != 0; });
  });

  write_trace(trace, options.trace_path);
  io::RunInfo info{options.threads, scene.path, pvd};
  io::write_summary(options.out_dir, scene, result, info);
  if (!result.trouble.empty()) {
    const std::string text = "error: " + result.trouble +
                             "\n  last good state: " + options.out_dir +
                             "/fields_last_good.vti; summary: " + options.out_dir + "/summary.json";
    if (options.quiet) std::cerr << text << "\n";  // shown even with --quiet, as before
    log.say(text);
  } else {
    std::ostringstream o;
    if (result.interrupted)
      o << "interrupted by " << stop_signal_name() << "; kept in " << options.out_dir
        << ": the snapshot fields_final.vti (in fields.pvd), run.log and summary.json (status "
           "\"interrupted\"); a new run starts from the beginning (--overwrite)\n";
    o << (result.converged ? "converged" : "not converged") << " after " << result.steps
      << " steps in " << result.wall_time_s << " s";
    for (std::size_t s = 0; s < result.spheres.size(); ++s)
      o << "; sphere " << s << " F = (" << result.spheres[s].fluid_force_N[0] << ", "
        << result.spheres[s].fluid_force_N[1] << ", " << result.spheres[s].fluid_force_N[2]
        << ") N";
    o << "\n  output: " << options.out_dir << "/summary.json";
    log.say(o.str());
  }
  return result;
}

}  // namespace fictio::app
