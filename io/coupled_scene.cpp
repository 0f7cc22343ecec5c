#include "io/coupled_scene.hpp"

#include <cstdio>

#include "io/dem/bed_file.hpp"
#include "io/plan_scene.hpp"

namespace fictio::io {

namespace {
const SceneEntry& at(const Scene& s, const std::string& key) { return s.entries.at(key); }
double num(const Scene& s, const std::string& k) { return std::get<double>(at(s, k).value); }
long long integer(const Scene& s, const std::string& k) {
  return std::get<long long>(at(s, k).value);
}
bool flag(const Scene& s, const std::string& k) { return std::get<bool>(at(s, k).value); }
[[noreturn]] void fail(const Scene& s, const std::string& key, const std::string& what) {
  throw SceneError(at(s, key).origin + ": key '" + key + "': " + what);
}
}  // namespace

bool is_coupled_scene(const Scene& scene) {
  return is_dem_scene(scene) && flag(scene, "coupling.enabled");
}

CoupledScene coupled_scene(const Scene& s) {
  if (!is_coupled_scene(s))
    fail(s, "coupling.enabled",
         "a coupled scene needs bed.kind = \"particles\" and coupling.enabled = true");
  CoupledScene cs;
  cs.dem = dem_scene(s);
  const SimulationConfig& sc = s.config;
  CoupledConfig& c = cs.config;
  c.grid = sc.grid;
  c.gas = sc.gas;
  c.drag_law = sc.drag_law;
  c.dem = cs.dem.params;
  c.dem_substeps = int(integer(s, "time.dem_substeps"));
  c.overlap_dem_with_gas = flag(s, "time.overlap");
  c.overlap_correction = flag(s, "time.overlap_correction");
  c.outer_iterations = sc.run.outer_iterations;
  c.tolerance = sc.run.tolerance;
  c.max_particle_fraction = num(s, "bed.max_particle_fraction");
  c.subdivisions = sc.fpm.subdivisions;
  const double dp = cs.dem.particle_diameter_m;
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = sc.fpm.d_fic_over_dp * dp;
  c.fpm.fictitious_fraction = sc.fpm.eps_fic;
  c.fpm.beta_inside = beta_inside_from_factor(sc.fpm.beta_inside_factor, dp,
                                              sc.gas.superficial_velocity_m_s, sc.gas.gas);
  c.phases.fluidize_s = num(s, "phases.fluidize");
  c.phases.ramp_to_m_s = num(s, "phases.ramp_to");
  c.phases.ramp_down_s = num(s, "phases.ramp_down");
  if (c.phases.ramp_down_s > 0.0 && !(c.phases.ramp_to_m_s > 0.0 && c.phases.fluidize_s > 0.0))
    fail(s, "phases.ramp_down",
         "a falling ramp needs a rising one: phases.ramp_to > 0 and phases.fluidize > 0");
  c.phases.settle_s = num(s, "phases.settle");
  c.phases.settle_ke_per_particle_J = num(s, "phases.settle_kinetic_energy");
  if (c.phases.fluidize_s + c.phases.settle_s <= 0.0)
    fail(s, "phases.fluidize", "phases.fluidize + phases.settle must be > 0");
  // the gas step must not let a particle cross more than a cell per step at 10 m/s
  const double gas_dt = c.dem_substeps * c.dem.dt_s;
  if (gas_dt * 10.0 > c.grid.cell_size_m)
    fail(s, "time.dem_substeps",
         "gas step dem.dt × time.dem_substeps = " + format_value(gas_dt) +
             " s is too long for cells of " + format_value(c.grid.cell_size_m) +
             " m (expected ≤ cell_size / 10 m/s)");
  // the name carries a hash of every key that shapes the bed: another bed never matches
  cs.pack_cache = pack_cache_path(s, cs.dem.rain.count);
  for (const SphereConfig& one : sc.spheres) cs.place_on_bed.push_back(one.place_on_bed);
  cs.seed = std::uint64_t(integer(s, "run.seed"));
  cs.output_interval_s = sc.output.interval_s;
  cs.iso_level = sc.output.isosurface_level;
  cs.write_fields = sc.output.fields;
  cs.write_particles = flag(s, "output.particles");
  cs.write_particle_forces = flag(s, "output.particle_forces");
  return cs;
}

PlanScene plan_scene(const CoupledScene& cs, const OutputConfig& output) {
  // snapshots are always written (at least the start and the end)
  return fictio::plan_scene(cs.config, cs.dem.spheres, true,
                            output.fields && output.isosurface_level > 0.0);
}

}  // namespace fictio::io
