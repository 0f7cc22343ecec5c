// `fictio pack` and `fictio run` for DEM scenes (bed.kind = "particles", no gas).
#include "app/dem/dem_commands.hpp"

#include <tbb/task_arena.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/commands.hpp"  // vet_keys
#include "app/out_dir.hpp"
#include "app/run_log.hpp"
#include "app/signals.hpp"
#include "core/step/dem_steps.hpp"
#include "io/dem/bed_file.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/dem/dem_summary.hpp"
#include "io/dem/particle_vtp.hpp"
#include "io/plan_scene.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::app {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// Particles of the scene: the bed file or a fresh rain, minus the particles overlapping a sphere;
// the bed file's contact histories, renamed to the kept particles, into `histories`.
dem::ParticleStore initial_particles(const io::Scene& scene, const io::DemScene& d, bool& rained,
                                     std::vector<dem::ContactHistory>& histories) {
  rained = d.bed_file.empty();
  io::BedFile b;
  if (rained)
    b.particles = dem::rain(d.rain);
  else
    b = io::load_scene_bed(scene, "bed.file", d.bed_file, true);  // box, diameter, density
  histories = std::move(b.histories);
  if (d.spheres.empty()) return std::move(b.particles);
  dem::ParticleStore kept;
  kept.reserve(b.particles.size());
  std::vector<std::uint32_t> new_id(b.particles.size(), io::kRemoved);
  for (std::size_t i = 0; i < b.particles.size(); ++i) {
    bool inside = false;
    for (const auto& s : d.spheres)
      inside = inside ||
               dem::norm(b.particles.position[i] - s.position) < s.radius + b.particles.radius[i];
    if (!inside) new_id[i] = std::uint32_t(kept.add_copy(b.particles, i, b.particles.position[i]));
  }
  io::renumber_histories(histories, new_id);
  return kept;
}

struct Session {
  const io::Scene& scene;
  const DemOptions& opt;
  io::DemScene d;
  io::PvdSeries series;
  io::DemRunInfo info;
  Session(const io::Scene& s, const DemOptions& o, const char* command)
      : scene(s), opt(o), d(io::dem_scene(s)), series(o.out_dir, "particles") {
    info.command = command;
    info.threads = o.threads;
  }
  void snapshot(const dem::DemSolver& solver, const std::string& label) {
    const auto t0 = Clock::now();
    series.add(solver.time_s(), io::write_particles_vtp(solver, opt.out_dir, label));
    info.particles_pvd = "particles.pvd";
    info.output_s += since(t0);
  }
  void pack(dem::DemSolver& solver) {
    const auto t0 = Clock::now();
    const double n = double(std::max<std::size_t>(1, solver.particles().size()));
    auto last = Clock::now();
    DemSteps steps(solver, dem_substep_stages());  // the pack plan's DEM sub-step
    long packed = 0;
    dem::PackResult r = dem::pack(
        solver, d.pack,
        [&](long step, double ke, char stage) {
          if (opt.quiet || since(last) < 2.0) return;
          last = Clock::now();
          std::fprintf(stderr, "pack stage %c: step %ld  KE/N %.3e J (threshold %.1e)\n", stage,
                       step, ke / n, d.pack.ke_per_particle_J);
        },
        [&](long k) { steps.run(k, packed += k); });
    info.pack_s += since(t0);
    info.pack_steps_a = r.steps_a, info.pack_steps_b = r.steps_b;
    info.settled = r.settled;
    if (!opt.quiet)
      std::fprintf(
          stderr, "packed: %ld + %ld steps in %.1f s, height %.4f m, packing fraction %.3f%s\n",
          r.steps_a, r.steps_b, info.pack_s, r.metrics.bed_height_m, r.metrics.packing_fraction,
          r.settled ? "" : " (NOT settled: raise pack.max_steps)");
  }
};
}  // namespace

bool is_dem_scene(const io::Scene& scene) { return io::is_dem_scene(scene); }
void check_dem(const io::Scene& scene) { (void)io::dem_scene(scene); }

int run_pack(const io::Scene& scene, const DemOptions& opt) {
  Session s(scene, opt, "pack");  // bad input: before anything is written
  vet_keys(scene, make_plan(io::plan_scene_dem(true)));
  check_out_dir(opt.out_dir, opt.overwrite);
  prepare_out_dir(opt.out_dir, opt.overwrite);
  int rc = 0;
  tbb::task_arena arena(opt.threads);
  arena.execute([&] {
    io::DemScene d = s.d;
    d.bed_file.clear();  // pack always rains
    bool rained = true;
    std::vector<dem::ContactHistory> none;
    dem::DemSolver solver(d.params, initial_particles(scene, d, rained, none), d.spheres);
    if (!opt.quiet) std::fprintf(stderr, "raining %zu particles\n", solver.particles().size());
    s.snapshot(solver, "rain");
    s.pack(solver);
    s.snapshot(solver, "packed");
    const dem::BedMetrics m = dem::measure_bed(solver);
    s.info.bed_file = "packed_bed.fbed";
    std::vector<dem::ContactHistory> histories = solver.contact_histories();
    s.info.contact_histories = long(histories.size());
    io::write_bed_file(opt.out_dir + "/packed_bed.fbed", solver.particles(), d.params.domain.box,
                       {{"seed", std::to_string(d.rain.seed)},
                        {"bed_height_m", std::to_string(m.bed_height_m)},
                        {"packing_fraction", std::to_string(m.packing_fraction)},
                        {"scene", scene.path}},
                       std::move(histories));
    s.info.steps = 0;
    io::write_dem_summary(opt.out_dir, scene, solver, s.info);
    if (!opt.quiet)
      std::fprintf(stderr, "  output: %s/packed_bed.fbed, summary.json\n", opt.out_dir.c_str());
    rc = s.info.settled ? 0 : 4;
  });
  return rc;
}

int run_dem(const io::Scene& scene, const DemOptions& opt) {
  Session s(scene, opt, "run");
  vet_keys(scene, make_plan(io::plan_scene_dem(false)));
  check_out_dir(opt.out_dir, opt.overwrite);
  int rc = 0;
  const double end_time_s = scene.config.run.end_time_s;  // 0: no limit
  tbb::task_arena arena(opt.threads);
  arena.execute([&] {
    const auto t_load = Clock::now();
    bool rained = false;
    std::vector<dem::ContactHistory> histories;
    dem::ParticleStore particles =
        initial_particles(scene, s.d, rained, histories);  // a bad bed file: nothing written
    prepare_out_dir(opt.out_dir, opt.overwrite);
    RunLog log(opt.quiet);
    log.open(opt.out_dir);
    dem::DemSolver solver(s.d.params, std::move(particles), s.d.spheres);
    if (!histories.empty())
      s.info.contact_histories = long(solver.set_contact_histories(histories));
    histories = {};
    s.info.load_s = since(t_load);
    if (rained) s.pack(solver);
    solver.reset_timings();
    // the plan's DEM sub-step through the graph builder (the same bits as DemSolver::run)
    DemSteps dem_steps(solver, dem_substep_stages());
    s.snapshot(solver, "initial");
    const long every = s.d.output_every;
    // dem.steps, or fewer where run.end_time comes first; the one runner (core/step/runner.hpp)
    DemRun run(dem_steps, solver,
               dem_steps_until(solver.time_s(), end_time_s, s.d.params.dt_s, s.d.steps),
               every > 0 ? every : 100);
    auto last = Clock::now();
    const StopReason why =
        run_until_stop(run, StopRules{end_time_s, [] { return stop_signal() != 0; }}, [&] {
          const long done = run.done();
          if (every > 0 && done < run.total()) s.snapshot(solver, "step_" + std::to_string(done));
          if (since(last) > 2.0) {
            last = Clock::now();
            char line[128];
            std::snprintf(
                line, sizeof line, "step %ld / %ld  %.3g particle-steps/s", done, run.total(),
                double(solver.particles().size()) * done / std::max(run.stepping_s(), 1e-9));
            log.progress(line);
          }
        });
    if (why == StopReason::Signal) {  // SIGINT, SIGTERM: between chunks of steps
      s.info.status = "interrupted";
      rc = stop_exit_status();
    }
    const long done = run.done();
    const double wall = run.stepping_s();
    s.snapshot(solver, "final");
    s.info.steps = done;
    s.info.wall_time_s = wall;
    s.info.bed_file = s.d.bed_file;
    io::write_dem_summary(opt.out_dir, scene, solver, s.info);
    if (rc != 0)
      log.say(std::string("interrupted by ") + stop_signal_name() + " after step " +
              std::to_string(done) + "; kept in " + opt.out_dir +
              ": the snapshot particles_final.vtp (in particles.pvd), run.log and summary.json "
              "(status \"interrupted\")");
    const auto& t = solver.timings();
    char line[320];
    std::snprintf(line, sizeof line,
                  "%ld steps of %zu particles in %.3f s: %.4g particle-steps/s (search %.3f s, "
                  "forces %.3f s, integration %.3f s, %ld rebuilds)\n  output: %s/summary.json",
                  done, solver.particles().size(), wall,
                  double(solver.particles().size()) * done / std::max(wall, 1e-9), t.contact_search,
                  t.contact_forces, t.integration, t.rebuilds, opt.out_dir.c_str());
    log.say(line);
  });
  return rc;
}

}  // namespace fictio::app
