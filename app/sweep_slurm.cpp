// `fictio sweep SCENE --vary ... --emit slurm DIR`: the sweep folder of app/sweep.hpp and
// DIR/job.sh, a Slurm job array with one member per array task, and the sbatch line.
//
// Cost model (docs/scaling.md), per member, in core-seconds:
//   coupled   c_p · N_particles · T/Δt_DEM  +  c_g · N_cells · (T/Δt_gas) · outer_iterations
//             (+ c_pack · N_particles when its bed has to be packed first),  T = fluidize + settle
//   gas only  c_g · N_cells · iterations   (steady: run.max_iterations; transient:
//             run.end_time/run.dt · run.outer_iterations)
//   memory    M_0 + m_p · N_particles + m_c · N_cells
// The array asks for the slowest member: --time = 2 · core-seconds / cpus + 10 min, --mem =
// 1.5 · memory + 256 MB. The constants were measured on the development VM (2 threads).
#include <sys/stat.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <regex>
#include <sstream>

#include "app/coupled_run.hpp"
#include "app/sweep.hpp"
#include "io/coupled_scene.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::app {

namespace {

namespace fs = std::filesystem;

// Measured 2026-12-16 on the development VM (2 vCPUs, AMD EPYC), docs/scaling.md "Cost model":
// the quick bed (44,226 particles, 7,840 cells), 0.25 s simulated on 2 threads, CPU seconds of
// the process split by summary.json's timings. The particle term holds the DEM, the deposit and
// the particle forces; the cell term the gas, the fractions and the monitor.
constexpr double kParticleStepCoreS = 1.8e-7;   // per particle and DEM step
constexpr double kCellIterationCoreS = 3.5e-7;  // per cell and gas outer iteration
// packing, per particle: docs/dem-benchmark.md's 333,775-particle pack (1,406 s on 2 threads of
// the loaded VM); the quick bed's 44,226 took 1.3e-3 (shorter column): an upper bound
constexpr double kPackParticleCoreS = 8.4e-3;
// peak resident memory: libraries, then per particle and per cell (docs/performance.md:
// 251-279 B per cell)
constexpr double kBaseMemoryB = 32e6, kParticleMemoryB = 600, kCellMemoryB = 300;

struct Cost {
  double core_s = 0, memory_B = 0;
  double particles = 0, particle_steps = 0, cell_iterations = 0;
  bool packs = false;
  std::string pack_cache;  // the cache it fills, "" none
};

// particles of a bed file: its header line "particles N"
double bed_file_particles(const std::string& path) {
  std::ifstream f(path);
  std::string word;
  double n = 0;
  for (int line = 0; line < 4 && f >> word; ++line)
    if (word == "particles" && (f >> n)) return n;
  return 0;
}

Cost member_cost(const io::Scene& s, const SlurmOptions& o) {
  const double cp = o.cost_particle_step_s > 0 ? o.cost_particle_step_s : kParticleStepCoreS;
  const double cg = o.cost_cell_iteration_s > 0 ? o.cost_cell_iteration_s : kCellIterationCoreS;
  Cost c;
  const double cells = double(s.config.grid.cell_count());
  if (app::is_coupled_scene(s)) {
    const io::CoupledScene cs = io::coupled_scene(s);
    c.particles =
        cs.dem.bed_file.empty() ? double(cs.dem.rain.count) : bed_file_particles(cs.dem.bed_file);
    const double t = cs.config.phases.fluidize_s + cs.config.phases.settle_s;
    const double dem_steps = std::ceil(t / cs.config.dem.dt_s);
    c.particle_steps = c.particles * dem_steps;
    c.cell_iterations =
        cells * std::ceil(dem_steps / cs.config.dem_substeps) * cs.config.outer_iterations;
    c.packs = cs.dem.bed_file.empty() && (cs.pack_cache.empty() || !fs::exists(cs.pack_cache));
    if (c.packs) c.pack_cache = cs.pack_cache;
    c.core_s = cp * c.particle_steps + cg * c.cell_iterations +
               (c.packs ? kPackParticleCoreS * c.particles : 0);
  } else {
    const bool transient = s.config.gas.transient;
    c.cell_iterations =
        cells * (transient ? std::ceil(s.config.run.end_time_s / s.config.gas.dt_s) *
                                 double(s.config.run.outer_iterations)
                           : double(s.config.run.max_iterations));
    c.core_s = cg * c.cell_iterations;
  }
  c.memory_B = kBaseMemoryB + kParticleMemoryB * c.particles + kCellMemoryB * cells;
  return c;
}

std::string slurm_time(double seconds) {
  const long m = long(std::ceil(seconds / 60.0));
  char b[64];
  if (m >= 24 * 60)
    std::snprintf(b, sizeof b, "%ld-%02ld:%02ld:00", m / 1440, (m % 1440) / 60, m % 60);
  else
    std::snprintf(b, sizeof b, "%02ld:%02ld:00", m / 60, m % 60);
  return b;
}

std::string quoted(const std::string& s) {  // for the shell, in single quotes
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

void check_options(const SlurmOptions& o) {
  static const std::regex time_re(R"(^(\d+-)?\d+(:\d+){0,2}$)"), mem_re(R"(^\d+[KMGT]?$)");
  if (!o.time.empty() && !std::regex_match(o.time, time_re))
    throw io::SceneError("--time " + o.time +
                         ": expected a Slurm time (minutes, HH:MM:SS, D-HH:MM:SS, D-HH, ...)");
  if (!o.mem.empty() && !std::regex_match(o.mem, mem_re))
    throw io::SceneError("--mem " + o.mem + ": expected a Slurm memory size (4000, 4000M, 4G)");
  for (const auto& a : o.sbatch)
    if (a.rfind("--", 0) != 0 || a.find('\n') != std::string::npos)
      throw io::SceneError("--sbatch " + a + ": expected one sbatch option, e.g. --partition=long");
}

}  // namespace

int emit_slurm(const SweepOptions& o, const SweepPlan& plan) {
  check_options(o.slurm);
  const std::string dir = fs::absolute(o.emit_dir).lexically_normal().string();
  if (fs::exists(dir) && !(fs::is_directory(dir) && fs::is_empty(dir)))
    throw io::SceneError("--emit slurm " + o.emit_dir +
                         ": the folder exists and is not empty (expected a new folder)");
  const int cpus = o.slurm.cpus;

  // the slowest and the largest member set the array's requests
  std::size_t slow = 0, large = 0;
  std::vector<Cost> costs;
  std::map<std::string, std::vector<int>>
      packers;  // missing bed cache → members that would pack it
  for (std::size_t m = 0; m < plan.members.size(); ++m) {
    costs.push_back(member_cost(plan.members[m].scene, o.slurm));
    if (costs[m].core_s > costs[slow].core_s) slow = m;
    if (costs[m].memory_B > costs[large].memory_B) large = m;
    if (costs[m].packs && !costs[m].pack_cache.empty())
      packers[costs[m].pack_cache].push_back(int(m));
  }
  const Cost& cs = costs[slow];
  const double wall_s = cs.core_s / cpus;
  const std::string time = o.slurm.time.empty() ? slurm_time(2.0 * wall_s + 600.0) : o.slurm.time;
  const long mem_mb = long(std::ceil((1.5 * costs[large].memory_B + 256e6) / 1e6));
  const std::string mem = o.slurm.mem.empty() ? std::to_string(mem_mb) + "M" : o.slurm.mem;

  write_sweep_folder(plan, dir, o);
  const std::string self = fs::read_symlink("/proc/self/exe").string();
  const int last = int(plan.members.size()) - 1;
  std::ostringstream job;
  job.precision(3);
  job << "#!/bin/bash\n"
      << "# A fictio sweep as a Slurm job array: task N runs member_N (" << plan.members.size()
      << " members), with its output and logs in its folder. Made by:\n#   " << o.command_line
      << "\n"
      << "# Requests: the slowest member (" << plan.members[slow].name << ") " << cs.particle_steps
      << " particle-steps + " << cs.cell_iterations << " cell-iterations"
      << (cs.packs ? " + packing" : "") << " = " << cs.core_s
      << " core-s (cost model: docs/scaling.md),\n#   " << wall_s << " s on " << cpus
      << " cpus; --time " << (o.slurm.time.empty() ? "= 2 x that + 10 min" : "given") << "; --mem "
      << (o.slurm.mem.empty() ? "= 1.5 x the largest member's estimate + 256 MB" : "given") << ".\n"
      << "# A member stopped by Slurm reruns from its start when resubmitted (fictio sweep "
         "--collect\n"
      << "# prints the line); the TERM warning 120 s before the limit goes to the run itself "
         "(exec).\n"
      << "#SBATCH --job-name=fictio_" << fs::path(dir).filename().string() << "\n"
      << "#SBATCH --array=0-" << last << "\n"
      << "#SBATCH --ntasks=1\n"
      << "#SBATCH --cpus-per-task=" << cpus << "\n"
      << "#SBATCH --time=" << time << "\n"
      << "#SBATCH --mem=" << mem << "\n"
      << "#SBATCH --signal=B:TERM@120\n"
      << "#SBATCH --output=" << dir << "/member_%3a/slurm.out\n"
      << "#SBATCH --error=" << dir << "/member_%3a/slurm.err\n";
  for (const auto& a : o.slurm.sbatch) job << "#SBATCH " << a << "\n";
  job << "set -eu\n"
      << "member=$(printf '%s/member_%03d' " << quoted(dir) << " \"$SLURM_ARRAY_TASK_ID\")\n"
      << "cd \"$member\"\n"
      << "exec \"${FICTIO:-" << self
      << "}\" run \"$member/scene.toml\" --threads \"${SLURM_CPUS_PER_TASK:-1}\""
      << " --out \"$member\" --overwrite\n";
  const std::string job_path = dir + "/job.sh";
  io::write_file_atomically(job_path, job.str());
  fs::permissions(job_path, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add);

  std::cout << "emitted " << plan.members.size() << " members into " << dir
            << " (one array task each: " << cpus << " cpus, --time=" << time << ", --mem=" << mem
            << ")\n";
  if (packers.empty()) {
    std::cout << "submit:\n  sbatch " << job_path << "\n";
  } else {  // one member per missing bed packs and caches it; the others load it after
    std::vector<int> first, rest;
    for (const auto& [cache, members] : packers) first.push_back(members[0]);
    std::sort(first.begin(), first.end());
    for (int m = 0; m <= last; ++m)
      if (!std::binary_search(first.begin(), first.end(), m)) rest.push_back(m);
    std::cout << packers.size() << " bed(s) not packed yet (bed.pack_cache): member(s) "
              << array_spec(first)
              << " pack and cache them, the others start when those are done:\n  jid=$(sbatch "
                 "--parsable --array="
              << array_spec(first) << " " << job_path << ")";
    if (!rest.empty())
      std::cout << " && sbatch --dependency=afterok:${jid%%;*} --array=" << array_spec(rest) << " "
                << job_path;
    std::cout << "\n";
  }
  std::cout << "then: fictio sweep --collect " << dir << "\n";
  return 0;
}

}  // namespace fictio::app
