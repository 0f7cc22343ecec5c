#include "io/summary.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

#include "io/json.hpp"
#include "io/plan_scene.hpp"
#include "io/program.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::io {

namespace {

std::string json_vec_real(const Vec3& x) {
  std::string a = "[";  // piece by piece: see json_vec
  for (int d = 0; d < 3; ++d) {
    if (d) a += ", ";
    a += json_real(x[d]);
  }
  return a + "]";
}

std::string json_value(const SceneValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>)
          return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>)
          return json_string(x);
        else if constexpr (std::is_same_v<T, Vec3>)
          return json_vec_real(x);
        else if constexpr (std::is_same_v<T, NumberList>) {
          std::string a = "[";
          for (std::size_t m = 0; m < x.size(); ++m) {  // piece by piece: GCC 12 -Wrestrict
            if (m) a += ",";
            a += json_real(x[m]);
          }
          return a + "]";
        } else if constexpr (std::is_same_v<T, double>)
          return json_real(x);
        else
          return std::to_string(x);
      },
      v);
}

}  // namespace

std::string parameters_json(const Scene& scene) {
  std::ostringstream o;
  o << "{\n";
  const auto keys = scene_keys();
  for (std::size_t m = 0; m < keys.size(); ++m)
    o << "    " << json_string(keys[m].key) << ": "
      << json_value(scene.entries.at(keys[m].key).value) << (m + 1 < keys.size() ? ",\n" : "\n");
  o << "  }";
  return o.str();
}

std::string timings_json(const std::vector<Timing>& timings) {
  std::string o = "{";
  for (std::size_t t = 0; t < timings.size(); ++t) {
    const Timing& x = timings[t];
    if (t) o += ", ";  // appended piece by piece: see json_vec (a false -Wrestrict otherwise)
    o += json_string(x.id);
    o += ": ";
    if (x.parts.empty()) {
      o += json_real(x.seconds);
      continue;
    }
    std::vector<Timing> with_total{{"total", x.seconds}};
    with_total.insert(with_total.end(), x.parts.begin(), x.parts.end());
    o += timings_json(with_total);
  }
  return o + "}";
}

std::string summary_header_json(const SummaryHeader& h) {
  const ProgramInfo& p = program_info();
  std::ostringstream o;
  o << "{\n";
  o << "  \"schema\": " << json_string(summary_schema) << ",\n";
  o << "  \"program\": {\"name\": " << json_string(p.name)
    << ", \"version\": " << json_string(p.version) << ", \"commit\": " << json_string(p.commit)
    << "},\n";
  o << "  \"command\": " << json_string(command_line()) << ",\n";
  o << "  \"date\": " << json_string(utc_now_iso8601()) << ",\n";
  o << "  \"scene\": " << json_string(h.scene.path) << ",\n";
  o << "  \"threads\": " << h.threads << ",\n";
  o << "  \"kind\": " << json_string(h.plan.kind) << ",\n";
  o << "  \"status\": " << json_string(h.status) << ",\n";
  o << "  \"plan\": " << plan_json(h.plan, 4) << ",\n";
  o << "  \"parameters\": " << parameters_json(h.scene) << ",\n";
  o << "  \"timings_s\": " << timings_json(h.timings) << ",\n";
  o << "  \"peak_memory_MiB\": " << json_real(double(peak_memory_bytes()) / (1024.0 * 1024.0))
    << ",\n";
  return o.str();
}

namespace {
// RunResult::timings_s by stage id: "setup" and its stages ("setup.<id>"), each step's stages,
// the output stage
std::vector<Timing> gas_timings(const RunResult& r) {
  Timing setup{"setup"}, step{"step"}, output{"output"};
  for (const auto& [id, s] : r.timings_s) {
    if (id == "setup")
      setup.seconds = s;
    else if (id.rfind("setup.", 0) == 0)
      setup.parts.push_back({id.substr(6), s});
    else if (id == "output")
      output.seconds = s;
    else {
      step.parts.push_back({id, s});
      step.seconds += s;
    }
  }
  return {{"total", r.wall_time_s}, setup, step, output};
}
}  // namespace

std::string summary_json(const Scene& scene, const RunResult& r, const RunInfo& info) {
  const DerivedParameters d = derive(scene.config);
  const Plan plan = make_plan(plan_scene(scene.config));
  const std::string status = !r.trouble.empty()                            ? "trouble"
                             : r.interrupted                               ? "interrupted"
                             : !scene.config.gas.transient && !r.converged ? "not_converged"
                                                                           : "done";
  std::ostringstream o;
  o << summary_header_json({scene, plan, status, info.threads, gas_timings(r)});
  o << "  \"steps\": " << r.steps << ",\n";
  o << "  \"simulated_time_s\": " << json_number(r.simulated_time_s) << ",\n";
  o << "  \"wall_time_s\": " << json_number(r.wall_time_s) << ",\n";
  o << "  \"converged\": " << (r.converged ? "true" : "false") << ",\n";
  o << "  \"continuity_residual\": " << json_number(r.continuity_residual) << ",\n";
  o << "  \"trouble\": " << (r.trouble.empty() ? "null" : json_string(r.trouble)) << ",\n";
  o << "  \"bed_dpdz_Pa_per_m\": " << json_number(r.bed_dpdz_Pa_m) << ",\n";
  if (scene.config.bed.kind == BedKind::Frozen)
    o << "  \"frozen_bed\": {\"particles_carved_out\": " << r.frozen_particles_removed
      << ", \"solids_volume_clipped\": " << json_number(r.frozen_volume_clipped) << "},\n";
  o << "  \"fields_pvd\": " << (info.fields_pvd.empty() ? "null" : json_string(info.fields_pvd))
    << ",\n";
  o << "  \"derived\": {\n";
  o << "    \"cells\": [" << scene.config.grid.n[0] << ", " << scene.config.grid.n[1] << ", "
    << scene.config.grid.n[2] << "],\n";
  o << "    \"cell_count\": " << d.cells << ",\n";
  o << "    \"sphere_reynolds\": " << json_number(d.sphere_reynolds) << ",\n";
  o << "    \"particle_reynolds\": " << json_number(d.particle_reynolds) << ",\n";
  o << "    \"beta_inside_kg_m3_s\": " << json_number(d.beta_inside) << ",\n";
  o << "    \"d_fic_m\": " << json_number(d.d_fic_m) << ",\n";
  o << "    \"sphere_cells_across\": " << json_number(d.sphere_cells_across) << ",\n";
  o << "    \"ergun_dpdz_Pa_per_m\": " << json_number(d.ergun_dpdz_Pa_m) << "\n";
  o << "  },\n";
  o << "  \"spheres\": [";
  for (std::size_t s = 0; s < r.spheres.size(); ++s) {
    const SphereResult& sr = r.spheres[s];
    const double vol = M_PI / 6.0 * std::pow(scene.config.spheres[s].diameter_m, 3);
    o << (s ? ",\n" : "\n") << "    {\"fluid_force_N\": " << json_vec(sr.fluid_force_N)
      << ", \"fluid_torque_Nm\": " << json_vec(sr.fluid_torque_Nm)
      << ", \"last_fluid_force_N\": " << json_vec(sr.last_force_N)
      << ", \"max_uz_inside_over_u0\": " << json_number(sr.max_uz_inside_over_u0)
      << ", \"volume_from_fractions_over_exact\": "
      << json_number(sr.volume_from_fractions_m3 / vol) << "}";
  }
  o << (r.spheres.empty() ? "]\n" : "\n  ]\n");
  o << "}\n";
  return o.str();
}

void write_summary(const std::string& dir, const Scene& scene, const RunResult& result,
                   const RunInfo& info) {
  write_file_atomically(dir + "/summary.json", summary_json(scene, result, info));
  std::ostringstream h;
  h.precision(10);
  h << "step,monitor\n";
  for (std::size_t m = 0; m < result.monitor_history.size(); ++m)
    h << m + 1 << "," << result.monitor_history[m] << "\n";
  write_file_atomically(dir + "/history.csv", h.str());
}

namespace {
// The gas Δt in every mode (and the DEM Δt where there is a DEM), as `fictio check` shows them.
std::string time_steps_text(const Scene& scene) {
  auto num = [&](const char* k) { return std::get<double>(scene.entries.at(k).value); };
  const bool dem = scene.config.bed.kind == BedKind::Particles;
  const bool coupled = dem && std::get<bool>(scene.entries.at("coupling.enabled").value);
  std::ostringstream o;
  o.precision(6);
  if (coupled) {
    const long long sub = std::get<long long>(scene.entries.at("time.dem_substeps").value);
    o << "  gas dt = dem.dt x time.dem_substeps = " << num("dem.dt") << " s x " << sub << " = "
      << num("dem.dt") * double(sub) << " s\n";
  } else if (dem) {
    o << "  gas dt: none (DEM alone)\n";
  } else if (scene.config.gas.transient) {
    o << "  gas dt = run.dt = " << scene.config.gas.dt_s
      << " s, to run.end_time = " << scene.config.run.end_time_s << " s\n";
  } else {
    o << "  gas dt: none (steady: pseudo-time SIMPLEC iterations, at most run.max_iterations = "
      << scene.config.run.max_iterations << ")\n";
  }
  if (dem) o << "  DEM dt = dem.dt = " << num("dem.dt") << " s\n";
  const double end = scene.config.run.end_time_s;
  if ((coupled || dem) && end > 0.0) o << "  stops at run.end_time = " << end << " s\n";
  return o.str();
}
}  // namespace

std::string describe_scene(const Scene& scene, const Plan& plan) {
  std::ostringstream o;
  o << "scene " << scene.path << "\n\nparameters:\n";
  for (const auto& k : resolved_keys(scene)) {
    const auto& e = scene.entries.at(k.key);
    std::string line = "  " + k.key + " = " + format_value(e.value);
    if (line.size() < 44) line.resize(44, ' ');
    o << line << "  " << (k.unit.empty() ? "" : "[" + k.unit + "] ") << "(" << e.origin << ")\n";
  }
  const DerivedParameters d = derive(scene.config);
  const auto& g = scene.config.grid;
  o << "\nderived:\n";
  o << "  cells = " << g.n[0] << " x " << g.n[1] << " x " << g.n[2] << " = " << d.cells << "\n";
  if (!scene.config.spheres.empty()) {
    o << "  Re_s = u0 d_s / nu = " << d.sphere_reynolds << "   [Eq. 29]\n";
    o << "  d_s / dx = " << d.sphere_cells_across << "\n";
  }
  if (has_size_distribution(scene)) {  // the model's one d_p [Eq. 22, §6]
    const dem::SizeDistribution sd = scene_size_distribution(scene);
    o << "  d_p = Sauter mean d_32 of bed.size_distribution = " << sd.sauter_mean()
      << " m (diameters " << sd.min_diameter() << " to " << sd.max_diameter() << " m)\n";
  }
  for (const SpeciesConfig& sp : scene_species(scene))
    o << "  species " << sp.name << ": " << sp.density_kg_m3 << " kg/m3, volume fraction "
      << sp.fraction << "\n";
  if (scene.config.bed.kind == BedKind::Ideal || scene.config.bed.kind == BedKind::Frozen) {
    o << "  Re_p = rho u0 d_p / mu = " << d.particle_reynolds << "\n";
    o << "  d_fic = " << d.d_fic_m << " m\n";
    o << "  beta at alpha_s = 1 = " << d.beta_inside << " kg/(m3 s)   ["
      << scene.config.fpm.beta_inside_factor << " x beta_Ergun(0.4, d_p), Eq. 30]\n";
    o << "  bed dp/dz (drag law at the bed's eps) = " << d.ergun_dpdz_Pa_m << " Pa/m\n";
  }
  o << "\ntime steps:\n" << time_steps_text(scene);
  o << "\n" << plan.text();
  return o.str();
}

}  // namespace fictio::io
