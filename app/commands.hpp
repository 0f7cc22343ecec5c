// The fictio subcommands; main.cpp only parses flags.
#pragma once
#include <ostream>
#include <string>
#include <vector>

#include "core/step/plan.hpp"
#include "core/step/simulation.hpp"
#include "io/scene.hpp"

namespace fictio::app {

struct RunOptions {
  RunOptions(std::string out, int threads_, bool quiet_, Schedule schedule_ = Schedule::Graph,
             std::string trace = {})
      : out_dir(std::move(out)),
        threads(threads_),
        quiet(quiet_),
        schedule(schedule_),
        trace_path(std::move(trace)) {}
  std::string out_dir;
  int threads = 1;
  bool quiet = false;
  Schedule schedule = Schedule::Graph;  // --schedule
  std::string trace_path;               // --trace: Chrome trace-event JSON ("" = none)
  bool overwrite = false;               // --overwrite: replace a run in out_dir (app/out_dir.hpp)
  bool restart = false;                 // --restart: continue the run in out_dir (coupled runs)
  std::string command_line;             // for the message that says how to continue
};

// Writes the trace of a run (Chrome trace-event JSON, opens in Perfetto) where asked for.
void write_trace(const Trace& trace, const std::string& path);

// Runs one loaded scene into out_dir (created); writes fields, summary.json, history.csv.
RunResult run_scene(const io::Scene& scene, const RunOptions& options);

// `fictio sweep --emit slurm DIR`: the job array's requests. Time and memory come from the
// cost model (app/sweep_slurm.cpp, docs/scaling.md) unless given.
struct SlurmOptions {
  int cpus = 2;                      // --cpus-per-task, the run's --threads
  std::string time;                  // --time as Slurm takes it; "" from the cost model
  std::string mem;                   // --mem as Slurm takes it; "" from the cost model
  double cost_particle_step_s = 0;   // core-seconds per particle and DEM step; 0: default
  double cost_cell_iteration_s = 0;  // core-seconds per cell and gas outer iteration; 0: default
  std::vector<std::string> sbatch;   // extra #SBATCH options (--partition=..., --account=...)
};

struct SweepOptions {
  std::string scene_path;
  std::vector<std::string> sets;    // fixed overrides for every member
  std::vector<std::string> varies;  // key=v1,v2,...
  int repeats = 1;
  int threads = 1;
  int jobs = 0;  // concurrent members (0: as many as threads)
  std::string out_dir;
  bool quiet = false;
  std::string emit_dir;  // --emit slurm DIR: write the folder and job.sh, run nothing
  SlurmOptions slurm;
  std::string command_line;  // recorded in members.toml and job.sh
  bool overwrite = false;    // --overwrite: replace a sweep in out_dir
};
int run_sweep(const SweepOptions& options);  // exit status

std::string default_out_dir(const std::string& scene_path);

// The plan a loaded scene runs: gas, coupled, DEM alone, or (packing) `fictio pack`.
Plan plan_of(const io::Scene& scene, bool packing = false);
// Keys the plan does not use (io/plan_scene.hpp): refused ones throw io::SceneError, idle ones
// print a warning line each on stderr (each distinct line once per process: sweep members).
void vet_keys(const io::Scene& scene, const Plan& plan);

// fictio keys: every scene key starting with prefix, plain aligned text or a Markdown table;
// throws io::SceneError when none does.
int print_keys(const std::string& prefix, bool markdown, std::ostream& out);

}  // namespace fictio::app
