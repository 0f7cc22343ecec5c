// What a resolved scene activates, as core/step/plan.hpp needs it (the gas and coupled runs'
// mappings are the engine's own, core/step/{simulation,coupled}.hpp; the DEM runs' are here),
// and the plan as JSON (summary.json "plan").
#pragma once
#include <string>
#include <vector>

#include "core/step/coupled.hpp"
#include "core/step/plan.hpp"
#include "core/step/simulation.hpp"
#include "io/scene.hpp"

namespace fictio::io {

// A gas run: fictio::plan_scene(const SimulationConfig&) (core/step/simulation.hpp).
// The coupled bed: io::plan_scene(const CoupledScene&, const OutputConfig&) (io/coupled_scene.hpp).
// DEM alone (`fictio run` of a gas-free DEM scene) or packing (`fictio pack`).
PlanScene plan_scene_dem(bool packing);

// {"kind": ..., "setup": [stage...], "first_step": [...], "step": [...], "substep": [...]}
// (substep: the DEM sub-step within `dem`); a stage is
// {"id": ..., "label": ..., "after": [...]}. `indent`: the column of the object's keys.
std::string plan_json(const Plan& plan, int indent = 4);

// Keys the scene sets (in its file or by --set) that the plan does not use. Refused (throws
// SceneError naming the place, the key and why) where running would contradict the key:
//   coupled: run.dt (the gas Δt is dem.dt × time.dem_substeps), gas.mode = "steady" (the
//   coupled gas is transient), dem.periodic (the gas has walls on all four sides: a periodic
//   DEM beside it would carry particles through a gas wall)
// Flagged otherwise: one warning line per key ("warning: FILE:LINE: key 'K': ..."), for keys
// that are merely idle in this plan (steady-only keys in a transient run and the reverse, DEM
// keys in a gas run, gas keys in a DEM run, ...): a scene shared between modes, or a sweep
// that sets every key, stays valid.
std::vector<std::string> unused_key_warnings(const Scene& scene, const Plan& plan);

// false for a key the plan does not use, whatever its value (the idle keys above, and the
// coupled plan's run.dt, gas.mode, dem.periodic): a resolved member scene leaves such keys out.
bool key_used_by_plan(const Scene& scene, const std::string& key, const Plan& plan);

}  // namespace fictio::io
