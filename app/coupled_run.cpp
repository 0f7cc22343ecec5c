#include "app/coupled_run.hpp"

#include <tbb/task_arena.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/settle_eta.hpp"
#include "core/dem/packing.hpp"
#include "core/step/min_fluidization.hpp"
#include "core/step/start_state.hpp"
#include "io/coupled_output.hpp"
#include "io/coupled_scene.hpp"
#include "io/dem/bed_file.hpp"
#include "io/dem/particle_vtp.hpp"
#include "core/step/dem_steps.hpp"
#include "io/plan_scene.hpp"
#include "io/program.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::app {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// A bed file checked against the scene (io/dem/bed_file.hpp: box, diameter, density).
dem::ParticleStore load_bed(const io::Scene& scene, const std::string& key, const std::string& path,
                            std::vector<dem::ContactHistory>& histories) {
  io::BedFile b = io::load_scene_bed(scene, key, path, true);
  histories = std::move(b.histories);
  return std::move(b.particles);
}

// The bed: bed.file, else bed.pack_cache when present, else rain and pack (and fill the cache);
// its contact histories (particles named by index in the bed) into `histories`.
dem::ParticleStore obtain_bed(const io::Scene& scene, const io::CoupledScene& cs, bool quiet, std::string& source,
                              double& pack_s, std::vector<dem::ContactHistory>& histories) {
  if (!cs.dem.bed_file.empty()) {
    source = cs.dem.bed_file;
    return load_bed(scene, "bed.file", cs.dem.bed_file, histories);
  }
  if (!cs.pack_cache.empty() && std::filesystem::exists(cs.pack_cache)) {
    source = cs.pack_cache;
    if (!quiet) std::fprintf(stderr, "bed from the pack cache %s\n", cs.pack_cache.c_str());
    return load_bed(scene, "bed.pack_cache", cs.pack_cache, histories);
  }
  const auto t0 = Clock::now();
  dem::DemSolver packer(cs.dem.params, dem::rain(cs.dem.rain), {});
  if (!quiet) std::fprintf(stderr, "packing %zu particles (seed %llu)...\n", packer.particles().size(),
                           static_cast<unsigned long long>(cs.dem.rain.seed));
  auto last = Clock::now();
  const double n = double(std::max<std::size_t>(1, packer.particles().size()));
  DemSteps steps(packer, dem_substep_stages());  // the pack plan's DEM sub-step
  long packed = 0;
  const dem::PackResult r = dem::pack(
      packer, cs.dem.pack,
      [&](long step, double ke, char stage) {
        if (quiet || since(last) < 5.0) return;
        last = Clock::now();
        std::fprintf(stderr, "  pack stage %c: step %ld  KE/N %.3e J\n", stage, step, ke / n);
      },
      [&](long k) { steps.run(k, packed += k); });
  pack_s = since(t0);
  if (!quiet)
    std::fprintf(stderr, "packed in %.1f s: height %.4f m, packing fraction %.3f%s\n", pack_s, r.metrics.bed_height_m,
                 r.metrics.packing_fraction, r.settled ? "" : " (not settled: raise pack.max_steps)");
  source = "rained and packed (seed " + std::to_string(cs.dem.rain.seed) + ")";
  histories = packer.contact_histories();
  if (!cs.pack_cache.empty()) {
    const auto parent = std::filesystem::path(cs.pack_cache).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    io::write_bed_file(cs.pack_cache, packer.particles(), cs.dem.params.domain.box,
                       {{"seed", std::to_string(cs.dem.rain.seed)},
                        {"bed_height_m", std::to_string(r.metrics.bed_height_m)},
                        {"packing_fraction", std::to_string(r.metrics.packing_fraction)},
                        {"scene", scene.path},
                        {"packed_by", io::version_line()}},
                       histories);
    source += ", cached in " + cs.pack_cache;
  }
  // a fresh store at rest (the packer's sort order and velocities are not kept)
  dem::ParticleStore out;
  const auto& p = packer.particles();
  out.reserve(p.size());
  std::vector<std::uint32_t> index(p.size(), io::kRemoved);  // packer id → index in `out`
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.add(p.position[i], p.radius[i], cs.dem.particle_density_kg_m3);
    if (p.id[i] < index.size()) index[p.id[i]] = std::uint32_t(i);
  }
  io::renumber_histories(histories, index);
  return out;
}

}  // namespace

bool is_coupled_scene(const io::Scene& scene) { return io::is_coupled_scene(scene); }
void check_coupled(const io::Scene& scene) {
  // the keys the plan refuses too (sweep validates its members with this before any runs)
  const io::CoupledScene cs = io::coupled_scene(scene);
  (void)io::unused_key_warnings(scene, make_plan(io::plan_scene(cs, scene.config.output)));
}

CoupledOutcome run_coupled(const io::Scene& scene, const RunOptions& opt) {
  io::CoupledScene cs = io::coupled_scene(scene);  // bad input: before anything is written
  vet_keys(scene, make_plan(io::plan_scene(cs, scene.config.output)));
  const double end_time_s = scene.config.run.end_time_s;  // 0: no limit
  const double gas_dt_s = cs.config.dem_substeps * cs.config.dem.dt_s;
  CoupledOutcome outcome;
  io::CoupledRunInfo info;
  info.scene_path = scene.path;
  info.threads = opt.threads;
  const bool tty = isatty(fileno(stderr));

  tbb::task_arena arena(opt.threads);
  arena.execute([&] {
    std::vector<dem::ContactHistory> histories;
    dem::ParticleStore bed = obtain_bed(scene, cs, opt.quiet, info.bed_source, info.pack_s, histories);
    std::filesystem::create_directories(opt.out_dir);
    // the run's start: place the spheres, perturb (run.seed), carve particles out of them
    StartState initial = start_state(bed, cs.dem.spheres, std::move(histories),
                                     StartSpec{cs.place_on_bed, cs.seed, cs.dem.particle_diameter_m,
                                               cs.dem.particle_density_kg_m3});
    bed = {};
    info.particles_carved = initial.carved;
    for (std::size_t j = 0; j < initial.spheres.size(); ++j) {
      info.sphere_start_m.push_back(initial.spheres[j].position);
      info.sphere_place.push_back(
          std::get<std::string>(scene.entries.at("sphere." + std::to_string(j) + ".place").value));
    }
    histories = std::move(initial.histories);

    cs.config.schedule = opt.schedule;
    CoupledSimulation sim(cs.config, std::move(initial.particles), std::move(initial.spheres));
    Trace trace;
    if (!opt.trace_path.empty()) sim.set_trace(&trace);
    if (!histories.empty()) {  // the packed bed's tangential springs, before the first step
      const std::size_t placed = sim.dem().set_contact_histories(histories);
      if (!opt.quiet) std::fprintf(stderr, "contact histories: %zu of %zu placed\n", placed, histories.size());
      histories = {};
    }
    info.solids_volume_start_m3 = sim.particle_volume_m3();
    io::PvdSeries fields(opt.out_dir, "fields"), iso(opt.out_dir, "void_iso"), parts(opt.out_dir, "particles"),
        sph(opt.out_dir, "spheres");
    std::vector<StepRecord> rows;
    int snapshot = 0;
    auto write_snapshot = [&](const std::string& label, const StepRecord& last) {
      const auto t0 = Clock::now();
      const double t = sim.time_s();
      if (cs.write_fields) {
        const auto files = io::write_gas_output(
            io::GasFieldsView{sim.grid(), sim.gas(), sim.void_fraction(), sim.sphere_fraction(), &sim.particle_fraction(),
                              sim.beta()},
            opt.out_dir, label, cs.iso_level);
        fields.add(t, files.fields);
        info.fields_pvd = "fields.pvd";
        if (!files.isosurface.empty()) iso.add(t, files.isosurface), info.iso_pvd = "void_iso.pvd";
      }
      if (cs.write_particles) parts.add(t, io::write_particles_vtp(sim.dem(), opt.out_dir, label)), info.particles_pvd = "particles.pvd";
      if (!sim.dem().spheres().empty()) sph.add(t, io::write_spheres_vtp(sim, last, opt.out_dir, label)), info.spheres_pvd = "spheres.pvd";
      info.output_s += since(t0);
    };
    auto label_of = [](int n) {
      char b[32];
      std::snprintf(b, sizeof b, "%04d", n);
      return std::string(b);
    };
    write_snapshot(label_of(snapshot++), StepRecord{});
    double next_output = cs.output_interval_s > 0 ? cs.output_interval_s : 1e300;
    // the plan's output stage, after each step's monitor: a snapshot when one is due
    sim.set_output(
        [&](const StepRecord& rec) {
          if (sim.time_s() < next_output - 1e-12) return;
          write_snapshot(label_of(snapshot++), rec);
          next_output += cs.output_interval_s;
        },
        cs.write_fields && cs.iso_level > 0.0);

    SettleEstimate likely_end(cs.config.phases);  // the ETA's end time
    const double n_particles = double(std::max<std::size_t>(sim.dem().particles().size(), 1));
    const auto start = Clock::now();
    auto last_print = start - std::chrono::seconds(10);
    std::vector<double> ramp_u, ramp_dp, fall_u, fall_dp;
    while (!sim.done()) {
      // run.end_time stops the run whatever its phase: at the first gas step at or past it
      if (end_time_s > 0.0 && sim.time_s() >= end_time_s - 1e-6 * gas_dt_s) {
        info.stopped_by = "run.end_time";
        break;
      }
      const StepRecord rec = sim.step();
      if (!sim.trouble().empty()) break;
      rows.push_back(rec);
      likely_end.add(sim.time_s(), rec.phase, rec.kinetic_energy_J / n_particles);
      const ExchangeBalance& ex = sim.exchange();
      for (int d = 0; d < 3; ++d) {
        info.max_exchange_N = std::max(info.max_exchange_N, std::abs(ex.gas_gain[d]));
        info.max_exchange_imbalance_N = std::max(info.max_exchange_imbalance_N, std::abs(ex.gas_gain[d] + ex.boundary_gain[d] + ex.solids_gain[d]));
      }
      if (sim.time_s() <= cs.config.phases.fluidize_s + 1e-12) {  // the pressure-drop curve
        ramp_u.push_back(rec.superficial_velocity_m_s);
        ramp_dp.push_back(rec.inlet_pressure_Pa);
      } else if (sim.time_s() <= cs.config.phases.gas_off_s() + 1e-12) {  // its falling branch
        fall_u.push_back(rec.superficial_velocity_m_s);
        fall_dp.push_back(rec.inlet_pressure_Pa);
      }
      if (!opt.quiet && since(last_print) >= (tty ? 0.5 : 10.0)) {
        last_print = Clock::now();
        const double el = since(start), t = sim.time_s();
        const double t_end =
            end_time_s > 0.0 ? std::min(end_time_s, likely_end.end_s()) : likely_end.end_s();
        const double eta = t > 0 ? std::max(0.0, el * (t_end - t) / t) : 0.0;
        char line[256];
        std::snprintf(line, sizeof line, "t = %.3f / ~%.3f s (%s)  %.1f gas steps/s  %.3g s wall per s  ETA ~%.0f s%s",
                      t, t_end, rec.phase.c_str(), sim.steps() / std::max(el, 1e-9), el / std::max(t, 1e-12), eta,
                      rec.spheres.empty() ? "" : ("  sphere z/H_i " + std::to_string(rec.spheres[0].position.z / sim.initial_bed_height_m()).substr(0, 5)).c_str());
        if (tty) std::fprintf(stderr, "\r%-110s", line);
        else std::fprintf(stderr, "%s\n", line);
      }
    }
    if (!opt.quiet && tty) std::fprintf(stderr, "\n");
    info.wall_time_s = since(start);
    const StepRecord last = rows.empty() ? StepRecord{} : rows.back();
    // after trouble: the restored state when the gas failed, else the bad state (the last good
    // one is the previous snapshot)
    const std::string final_label =
        sim.trouble().empty() ? "final" : (sim.holds_last_good_state() ? "last_good" : "at_trouble");
    write_snapshot(final_label, last);
    info.solids_volume_end_m3 = sim.particle_volume_m3();
    for (std::size_t s = 0; s < sim.dem().spheres().size(); ++s)
      info.trajectory_files.push_back(io::write_trajectory(rows, s, opt.out_dir));
    if (!sim.trouble().empty()) info.stopped_by = "trouble";
    io::write_coupled_history(rows, opt.out_dir);
    if (cs.config.phases.ramp_to_m_s > 0.0) {
      info.u_mf_m_per_s = minimum_fluidization_velocity(ramp_u, ramp_dp);
      // the bed's weight per unit of the box's cross-section (no buoyancy: the gas momentum
      // equation carries no gravity, docs/model.md §2, so ∇p has no hydrostatic part)
      io::MinFluidizationInfo& mf = info.min_fluidization;
      const auto& box = cs.config.dem.domain.box;
      mf.measured = true;
      mf.weight_per_area_Pa = cs.dem.particle_density_kg_m3 * dem::norm(cs.config.dem.gravity) *
                              info.solids_volume_start_m3 / (box.x * box.y);
      mf.rising = fluidization_intersection(ramp_u, ramp_dp, mf.weight_per_area_Pa);
      mf.has_falling = cs.config.phases.ramp_down_s > 0.0;
      if (mf.has_falling)
        mf.falling = fluidization_intersection(fall_u, fall_dp, mf.weight_per_area_Pa);
    }
    io::write_file_atomically(opt.out_dir + "/summary.json", io::coupled_summary_json(scene, sim, rows, info));
    write_trace(trace, opt.trace_path);

    outcome.trouble = sim.trouble();
    outcome.wall_time_s = info.wall_time_s;
    outcome.simulated_time_s = sim.time_s();
    outcome.gas_steps = sim.steps();
    outcome.final_phase = sim.phase();
    outcome.u_mf_m_per_s = info.u_mf_m_per_s;
    outcome.bulk_density_kg_m3 = sim.initial_bulk_density_kg_m3();
    for (const auto& b : sim.dem().spheres()) outcome.settled_height_over_Hi.push_back(b.position.z / sim.initial_bed_height_m());
    if (!opt.quiet) {
      if (!outcome.trouble.empty())
        std::cerr << "error: " << outcome.trouble << "\n  "
                  << (sim.holds_last_good_state() ? "last good state: " + opt.out_dir + "/*_last_good.*"
                                                  : "state at the trouble: " + opt.out_dir +
                                                        "/*_at_trouble.*; the last good one is the previous snapshot in fields.pvd")
                  << "\n";
      std::cerr << sim.steps() << " gas steps (" << sim.dem().timings().steps << " DEM steps) to t = " << sim.time_s()
                << " s in " << info.wall_time_s << " s";
      for (std::size_t s = 0; s < outcome.settled_height_over_Hi.size(); ++s)
        std::cerr << "; sphere " << s << " height / H_i = " << outcome.settled_height_over_Hi[s];
      if (outcome.u_mf_m_per_s > 0) std::cerr << "; u_mf = " << outcome.u_mf_m_per_s << " m/s";
      const io::MinFluidizationInfo& mf = info.min_fluidization;
      if (mf.measured) {
        auto said = [](const FluidizationIntersection& r) {
          return r.not_found.empty() ? std::to_string(r.u_mf_m_per_s) + " m/s"
                                     : "not found (" + r.not_found + ")";
        };
        std::cerr << "; u_mf at the plateau: rising " << said(mf.rising);
        if (mf.has_falling) std::cerr << ", falling " << said(mf.falling);
      }
      std::cerr << "; bed bulk density " << outcome.bulk_density_kg_m3 << " kg/m3";
      std::cerr << "\n  output: " << opt.out_dir << "/summary.json\n";
    }
  });
  return outcome;
}

}  // namespace fictio::app
