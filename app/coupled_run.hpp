// `fictio run` of a coupled scene (bed.kind = "particles", coupling.enabled): load or pack the
// bed, place the sphere, run the phases, write fields, isosurfaces, particles, spheres,
// trajectories, history.csv and summary.json.
#pragma once
#include <cmath>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "io/scene.hpp"

namespace fictio::app {

struct CoupledOutcome {
  std::string trouble;
  double wall_time_s = 0.0, simulated_time_s = 0.0;
  long gas_steps = 0;
  std::vector<double> settled_height_over_Hi;  // per sphere
  double bulk_density_kg_m3 = NAN;             // ρ_b measured from the loaded bed
  double u_mf_m_per_s = -1.0;
  std::string final_phase;
  int stop_signal = 0;  // SIGINT or SIGTERM when the run was interrupted (app/signals.hpp)
};

bool is_coupled_scene(const io::Scene& scene);
// Resolves the coupled keys and refuses the keys its plan contradicts (throws SceneError).
void check_coupled(const io::Scene& scene);
// Refuses (io::SceneError) an output folder that holds a run unless options.overwrite; streams
// history.csv, the trajectories and run.log; stops between steps on SIGINT / SIGTERM
// (app/signals.hpp); writes summary.json however the run ends (status done, trouble,
// interrupted, error; an error is rethrown after).
CoupledOutcome run_coupled(const io::Scene& scene, const RunOptions& options);

}  // namespace fictio::app
