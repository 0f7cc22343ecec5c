#include "app/coupled_run.hpp"

#include <tbb/task_arena.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>

#include "app/out_dir.hpp"
#include "app/restart.hpp"
#include "app/run_log.hpp"
#include "app/settle_eta.hpp"
#include "app/signals.hpp"
#include "core/dem/packing.hpp"
#include "core/step/dem_steps.hpp"
#include "core/step/min_fluidization.hpp"
#include "core/step/runner.hpp"
#include "core/step/start_state.hpp"
#include "io/coupled_output.hpp"
#include "io/coupled_run_folder.hpp"
#include "io/coupled_scene.hpp"
#include "io/dem/bed_file.hpp"
#include "io/dem/particle_vtp.hpp"
#include "io/plan_scene.hpp"
#include "io/program.hpp"
#include "io/scene_bed.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::app {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// The guard.* keys into the step's config (core/step/coupled.hpp).
void apply_guard(const io::Scene& scene, CoupledConfig& c) {
  auto num = [&](const char* key) { return std::get<double>(scene.entries.at(key).value); };
  c.velocity_limit_m_s = num("guard.max_speed");
  c.min_void_fraction = num("guard.min_void_fraction");
  c.max_overlap = num("guard.max_overlap");
  c.max_kinetic_energy_per_particle_J = num("guard.max_kinetic_energy_per_particle");
}

}  // namespace

bool is_coupled_scene(const io::Scene& scene) { return io::is_coupled_scene(scene); }
void check_coupled(const io::Scene& scene) {
  // the keys the plan refuses too (sweep validates its members with this before any runs)
  const io::CoupledScene cs = io::coupled_scene(scene);
  (void)io::unused_key_warnings(scene, make_plan(io::plan_scene(cs, scene.config.output)));
}

namespace {
// The last lines of a run: trouble, interruption or error, the result, where the files are.
void final_lines(RunLog& log, const CoupledSimulation& sim, const CoupledOutcome& outcome,
                 const io::CoupledRunInfo& info, const std::string& out,
                 const std::string& checkpoint, const std::string& continue_with) {
  if (!outcome.trouble.empty())
    log.say(
        "error: " + outcome.trouble + "\n  " +
        (sim.holds_last_good_state()
             ? "last good state: " + out + "/*_last_good.*"
             : "state at the trouble: " + out +
                   "/*_at_trouble.*; the last good one is the previous snapshot in fields.pvd") +
        (checkpoint.empty() ? "" : "\n  the last checkpoint before it: " + checkpoint));
  if (outcome.stop_signal != 0 || info.stopped_by == "run.end_time") {
    std::ostringstream o;
    if (outcome.stop_signal != 0)
      o << "interrupted by " << info.stopped_by << " at t = " << sim.time_s() << " s (gas step "
        << sim.steps() << "); kept in " << out
        << ": history.csv and the trajectories up to this step, the snapshot *_final.* (in the "
           ".pvd collections), run.log and summary.json (status \"interrupted\")";
    else
      o << "stopped by run.end_time at t = " << sim.time_s() << " s (gas step " << sim.steps()
        << ")";
    if (!checkpoint.empty())
      o << "\n  checkpoint " << checkpoint << "; continue with:\n    " << continue_with
        << (outcome.stop_signal != 0 ? "" : "  (with a later run.end_time)");
    log.say(o.str());
  }
  std::ostringstream o;
  o << sim.steps() << " gas steps (" << sim.dem().timings().steps
    << " DEM steps) to t = " << sim.time_s() << " s in " << info.wall_time_s << " s";
  for (std::size_t s = 0; s < outcome.settled_height_over_Hi.size(); ++s)
    o << "; sphere " << s << " height / H_i = " << outcome.settled_height_over_Hi[s];
  if (outcome.u_mf_m_per_s > 0) o << "; u_mf = " << outcome.u_mf_m_per_s << " m/s";
  const io::MinFluidizationInfo& mf = info.min_fluidization;
  if (mf.measured) {
    auto said = [](const FluidizationIntersection& r) {
      return r.not_found.empty() ? std::to_string(r.u_mf_m_per_s) + " m/s"
                                 : "not found (" + r.not_found + ")";
    };
    o << "; u_mf at the plateau: rising " << said(mf.rising);
    if (mf.has_falling) o << ", falling " << said(mf.falling);
  }
  o << "; bed bulk density " << outcome.bulk_density_kg_m3 << " kg/m3";
  o << "\n  output: " << out << "/summary.json";
  log.say(o.str());
}
}  // namespace

CoupledOutcome run_coupled(const io::Scene& scene, const RunOptions& opt) {
  io::CoupledScene cs = io::coupled_scene(scene);  // bad input: before anything is written
  apply_guard(scene, cs.config);
  const Plan scene_plan = make_plan(io::plan_scene(cs, scene.config.output));
  vet_keys(scene, scene_plan);
  // a restart: the newest checkpoint that reads back and fits the scene (else exit 2)
  std::optional<io::Checkpoint> resume;
  std::string resume_path;
  std::vector<std::string> passed_over;
  if (opt.restart)
    resume = load_restart(scene, opt.out_dir, resume_path, passed_over);
  else
    check_out_dir(opt.out_dir, opt.overwrite);  // used or unwritable: before anything is written
  RunLog log(opt.quiet);
  for (const std::string& w : io::unused_key_warnings(scene, scene_plan)) log.record(w);
  const double end_time_s = scene.config.run.end_time_s;  // 0: no limit
  CoupledOutcome outcome;
  io::CoupledRunInfo info;
  info.scene_path = scene.path;
  info.threads = opt.threads;
  const std::string& out = opt.out_dir;

  tbb::task_arena arena(opt.threads);
  arena.execute([&] {
    std::vector<dem::ContactHistory> histories;
    StartState initial;
    if (resume) {  // the bodies as the checkpoint holds them (restore() sets the rest)
      const io::RunProgress& r = resume->run;
      initial.particles = resume->state.dem.particles;
      initial.spheres = resume->state.dem.spheres;
      info.bed_source = r.bed_source, info.pack_s = r.pack_s;
      info.particles_carved = r.particles_carved;
      info.sphere_start_m = r.sphere_start_m, info.sphere_place = r.sphere_place;
      info.restarts = r.restarts;
      info.restarts.push_back("gas step " + std::to_string(resume->state.steps) + ", t = " +
                              std::to_string(resume->state.time_s) + " s, from " + resume_path);
      log.open(out, true);
      for (const std::string& p : passed_over) log.say("passed over: " + p);
      log.say("restart from " + resume_path + " (gas step " + std::to_string(resume->state.steps) +
              ", t = " + std::to_string(resume->state.time_s) + " s)");
    } else {
      io::SceneBed scene_bed =
          io::obtain_scene_bed(scene, cs, [&](const std::string& line) { log.say(line); });
      dem::ParticleStore bed = std::move(scene_bed.particles);
      histories = std::move(scene_bed.histories);
      info.bed_source = scene_bed.source, info.pack_s = scene_bed.pack_s;
      prepare_out_dir(out, opt.overwrite);  // --overwrite: the previous run's files go now
      log.open(out);
      // the run's start: place the spheres, perturb (run.seed), carve particles out of them
      initial = start_state(bed, cs.dem.spheres, std::move(histories),
                            StartSpec{cs.place_on_bed, cs.seed, cs.dem.particle_diameter_m});
      bed = {};
      info.particles_carved = initial.carved;
      for (std::size_t j = 0; j < initial.spheres.size(); ++j) {
        info.sphere_start_m.push_back(initial.spheres[j].position);
        info.sphere_place.push_back(std::get<std::string>(
            scene.entries.at("sphere." + std::to_string(j) + ".place").value));
      }
      histories = std::move(initial.histories);
    }

    cs.config.schedule = opt.schedule;
    CoupledSimulation sim(cs.config, std::move(initial.particles), std::move(initial.spheres));
    Trace trace;
    if (!opt.trace_path.empty()) sim.set_trace(&trace);
    if (!histories.empty()) {  // the packed bed's tangential springs, before the first step
      const std::size_t placed = sim.dem().set_contact_histories(histories);
      log.say("contact histories: " + std::to_string(placed) + " of " +
              std::to_string(histories.size()) + " placed");
      histories = {};
    }
    double wall_before_s = 0.0;  // of the run's earlier parts (restarts)
    io::RunProgress* resumed = nullptr;
    if (resume) {  // the state, and the folder's files as they were at the checkpoint
      try {
        sim.restore(std::move(resume->state));
      } catch (const std::invalid_argument& e) {
        throw io::SceneError("--restart " + out + ": " + resume_path +
                             " does not fit the scene: " + e.what());
      }
      io::RunProgress& r = resume->run;
      wall_before_s = r.wall_time_s;
      info.output_s = r.output_s;
      info.max_exchange_N = r.max_exchange_N;
      info.max_exchange_imbalance_N = r.max_exchange_imbalance_N;
      info.solids_volume_start_m3 = r.solids_volume_start_m3;
      resumed = &r;
    } else {
      info.solids_volume_start_m3 = sim.particle_volume_m3();
    }
    io::CoupledRunFolder folder(
        out,
        io::SnapshotKeys{cs.output_interval_s, cs.iso_level, cs.write_fields, cs.write_particles,
                         cs.write_particle_forces},
        sim.dem().spheres().size(), info, resumed, [&] { log.flush(); });
    const std::vector<StepRecord>& rows = folder.rows();
    auto write_summary = [&] {
      io::write_file_atomically(out + "/summary.json",
                                io::coupled_summary_json(scene, sim, rows, info));
    };
    const auto start = Clock::now();
    const double start_time_s = sim.time_s();
    const long start_steps = sim.steps();
    // what the folder's files and summary.json need beside the state (a checkpoint holds it)
    auto progress = [&] {
      io::RunProgress r;
      folder.fill(r);
      r.bed_source = info.bed_source, r.pack_s = info.pack_s;
      r.solids_volume_start_m3 = info.solids_volume_start_m3;
      r.wall_time_s = wall_before_s + since(start), r.output_s = info.output_s;
      r.max_exchange_N = info.max_exchange_N;
      r.max_exchange_imbalance_N = info.max_exchange_imbalance_N;
      r.particles_carved = info.particles_carved;
      r.sphere_start_m = info.sphere_start_m, r.sphere_place = info.sphere_place;
      r.restarts = info.restarts;
      r.scene_text = io::restart_scene_text(scene);
      return r;
    };
    CheckpointSchedule checkpoints(scene, sim.time_s());
    std::string last_checkpoint = resume ? resume_path : "";
    auto write_checkpoint = [&] {
      folder.wait();  // the snapshots it lists are on disk
      folder.flush();
      last_checkpoint = checkpoints.write(out, sim.state(), progress(), sim.time_s());
      info.checkpoint_s += checkpoints.last_write_s();
      log.record("checkpoint " + last_checkpoint + " (" +
                 std::to_string(checkpoints.last_write_s()).substr(0, 5) + " s)");
    };
    try {
      if (!resume) folder.snapshot(sim, StepRecord{});
      // the plan's output stage, after each step's monitor: a snapshot when one is due
      sim.set_output([&](const StepRecord& rec) { folder.snapshot_if_due(sim, rec); },
                     cs.write_fields && cs.iso_level > 0.0);

      SettleEstimate likely_end(cs.config.phases);  // the ETA's end time
      const double n_particles = double(std::max<std::size_t>(sim.dem().particles().size(), 1));
      for (const StepRecord& r : rows)
        likely_end.add(r.time_s, r.phase, r.kinetic_energy_J / n_particles);
      // the one runner (core/step/runner.hpp): the phases, run.end_time, a signal, trouble
      auto after_step = [&] {
        const StepRecord& rec = sim.last_record();
        folder.record(rec);
        folder.flush_if_due();
        likely_end.add(sim.time_s(), rec.phase, rec.kinetic_energy_J / n_particles);
        const ExchangeBalance& ex = sim.exchange();
        for (int d = 0; d < 3; ++d) {
          info.max_exchange_N = std::max(info.max_exchange_N, std::abs(ex.gas_gain[d]));
          info.max_exchange_imbalance_N =
              std::max(info.max_exchange_imbalance_N,
                       std::abs(ex.gas_gain[d] + ex.boundary_gain[d] + ex.solids_gain[d]));
        }
        if (checkpoints.due(sim.time_s())) write_checkpoint();
        if (log.progress_due()) {
          const double el = since(start), t = sim.time_s(), run_t = t - start_time_s;
          const double t_end =
              end_time_s > 0.0 ? std::min(end_time_s, likely_end.end_s()) : likely_end.end_s();
          const double eta = run_t > 0 ? std::max(0.0, el * (t_end - t) / run_t) : 0.0;
          const std::string sphere =
              rec.spheres.empty() ? ""
                                  : "  sphere z/H_i " + std::to_string(rec.spheres[0].position.z /
                                                                       sim.initial_bed_height_m())
                                                            .substr(0, 5);
          char line[256];
          std::snprintf(line, sizeof line,
                        "t = %.3f / ~%.3f s (%s)  %.1f gas steps/s  %.3g s wall per s  ETA ~%.0f "
                        "s%s",
                        t, t_end, rec.phase.c_str(),
                        (sim.steps() - start_steps) / std::max(el, 1e-9),
                        el / std::max(run_t, 1e-12), eta, sphere.c_str());
          log.progress(line);
        }
      };
      const StopReason why =
          run_until_stop(sim, StopRules{end_time_s, [] { return stop_signal() != 0; }}, after_step);
      if (why == StopReason::EndTime) info.stopped_by = "run.end_time";
      if (why == StopReason::Signal) {  // SIGINT, SIGTERM: between steps
        info.stopped_by = stop_signal_name();
        info.status = "interrupted";
        outcome.stop_signal = stop_signal();
      }
      // a run stopped by a signal or run.end_time can be continued from here
      if (sim.trouble().empty() && info.stopped_by != "phases") write_checkpoint();
      info.wall_time_s = wall_before_s + since(start);
      const StepRecord last = rows.empty() ? StepRecord{} : rows.back();
      // after trouble: the restored state when the gas failed, else the bad state (the last
      // good one is the previous snapshot)
      const std::string final_label =
          sim.trouble().empty() ? "final"
                                : (sim.holds_last_good_state() ? "last_good" : "at_trouble");
      folder.snapshot(sim, last, final_label, true);
      info.solids_volume_end_m3 = sim.particle_volume_m3();
      for (std::size_t s = 0; s < sim.dem().spheres().size(); ++s)
        io::write_trajectory(rows, s, out, false);  // the .vtp; the CSV is streamed
      if (!sim.trouble().empty()) info.stopped_by = "trouble";
      if (cs.config.phases.ramp_to_m_s > 0.0) {
        std::vector<double> ramp_u, ramp_dp, fall_u, fall_dp;  // the pressure-drop curve
        for (const StepRecord& r : rows) {
          if (r.time_s <= cs.config.phases.fluidize_s + 1e-12) {
            ramp_u.push_back(r.superficial_velocity_m_s);
            ramp_dp.push_back(r.inlet_pressure_Pa);
          } else if (r.time_s <= cs.config.phases.gas_off_s() + 1e-12) {  // its falling branch
            fall_u.push_back(r.superficial_velocity_m_s);
            fall_dp.push_back(r.inlet_pressure_Pa);
          }
        }
        info.u_mf_m_per_s = minimum_fluidization_velocity(ramp_u, ramp_dp);
        // the bed's weight per unit of the box's cross-section, Σ m_p |g| / A = ρ_b H_i |g|
        // (each particle's own mass: a bed of several species too; no buoyancy: the gas
        // momentum equation carries no gravity, docs/model.md §2, so ∇p has no hydrostatic part)
        io::MinFluidizationInfo& mf = info.min_fluidization;
        mf.measured = true;
        mf.weight_per_area_Pa = sim.initial_bulk_density_kg_m3() * sim.initial_bed_height_m() *
                                dem::norm(cs.config.dem.gravity);
        mf.rising = fluidization_intersection(ramp_u, ramp_dp, mf.weight_per_area_Pa);
        mf.has_falling = cs.config.phases.ramp_down_s > 0.0;
        if (mf.has_falling)
          mf.falling = fluidization_intersection(fall_u, fall_dp, mf.weight_per_area_Pa);
      }
      folder.flush();
      write_summary();
      write_trace(trace, opt.trace_path);
    } catch (const std::exception& e) {
      // an error (a full disk, a failed write): the rows so far and summary.json (status
      // "error") stay on disk where they can still be written; main reports the error
      info.status = "error";
      info.stopped_by = "error";
      info.error = e.what();
      try {
        folder.wait();
      } catch (const std::exception&) {
      }
      try {
        folder.flush();
      } catch (const std::exception&) {
      }
      try {
        write_summary();
      } catch (const std::exception&) {
      }
      log.record(std::string("error: ") + e.what());
      throw;
    }

    outcome.trouble = sim.trouble();
    outcome.wall_time_s = info.wall_time_s;
    outcome.simulated_time_s = sim.time_s();
    outcome.gas_steps = sim.steps();
    outcome.final_phase = sim.phase();
    outcome.u_mf_m_per_s = info.u_mf_m_per_s;
    outcome.bulk_density_kg_m3 = sim.initial_bulk_density_kg_m3();
    for (const auto& b : sim.dem().spheres())
      outcome.settled_height_over_Hi.push_back(b.position.z / sim.initial_bed_height_m());
    final_lines(log, sim, outcome, info, out, last_checkpoint, opt.command_line);
  });
  return outcome;
}

}  // namespace fictio::app
