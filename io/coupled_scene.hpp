// The coupled part of a scene (bed.kind = "particles", coupling.enabled = true): the gas, FPM and
// DEM keys resolved into a CoupledConfig, plus how the run starts and what it writes.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/step/coupled.hpp"
#include "core/step/plan.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/scene.hpp"

namespace fictio::io {

struct CoupledScene {
  CoupledConfig config;
  DemScene dem;                    // particles (bed file or rain + pack), spheres, DEM laws
  std::string pack_cache;          // bed.pack_cache
  std::vector<bool> place_on_bed;  // per sphere: sphere.<j>.place = "bed-surface"
  std::uint64_t seed = 0;          // run.seed: perturbation of the start (0: none)
  double output_interval_s = 0.0;
  double iso_level = 0.8;
  bool write_fields = true, write_particles = true;
  bool write_particle_forces = false;  // output.particle_forces
};

bool is_coupled_scene(const Scene& scene);
CoupledScene coupled_scene(const Scene& scene);  // throws SceneError
// What the coupled scene activates (its fixed and moving spheres, coupling, output).
PlanScene plan_scene(const CoupledScene& cs, const OutputConfig& output);

}  // namespace fictio::io
