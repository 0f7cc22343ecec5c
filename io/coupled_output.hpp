// Output of a coupled run: spheres (.vtp points with their loads), the sphere trajectory as CSV
// and as a .vtp polyline, history.csv and summary.json. VTK XML in inline binary (ParaView 5.11
// on Debian 12 cannot read appended data).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/step/coupled.hpp"
#include "core/step/min_fluidization.hpp"
#include "core/step/plan.hpp"
#include "io/scene.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::io {

// DIR/spheres_<label>.vtp: one vertex per sphere with id (j of the scene), radius, diameter,
// velocity, angular_velocity, fluid_force, contact_force: its data, for write_prepared.
PreparedVtk prepare_spheres_vtp(const CoupledSimulation& sim, const StepRecord& last,
                                const std::string& dir, const std::string& label);

// DIR/fields_<label>.vti (and the isosurface) of a coupled run: the gas fields of
// write_gas_output with solids_velocity U_FPM [Eq. 15] and drag_force_density.
GasOutputFiles write_coupled_fields(const CoupledSimulation& sim, const std::string& dir,
                                    const std::string& label, double iso_level);
PreparedVtk prepare_coupled_fields(const CoupledSimulation& sim, const std::string& dir,
                                   const std::string& label, double iso_level);
// The force per volume the solids hand the gas in each cell, β_c (U_FPM,c − ũ_c) [Eq. 9]
// [N/m^3] (ũ_c: the mean of the cell's two faces, core/fpm/exchange.hpp), as the exchange stage
// sums it: Σ_c of it × V = ExchangeBalance gas_gain + boundary_gain.
std::array<Field, 3> drag_force_density(const CoupledSimulation& sim);

// DIR/trajectory_sphere<j>.vtp (polyline through the centres, point arrays time, velocity,
// fluid_force, contact_force) and, with csv_too, .csv (a run streams the CSV instead: its
// rows are those of trajectory_csv_row). Returns the CSV name.
std::string write_trajectory(const std::vector<StepRecord>& rows, std::size_t sphere,
                             const std::string& dir, bool csv_too = true);
// The trajectory CSV: header, and the row of one gas step ("" when the step has no such sphere).
std::string trajectory_csv_header();
std::string trajectory_csv_row(const StepRecord& r, std::size_t sphere);

// DIR/history.csv: one row per gas step (time, phase, u0, inlet pressure, KE, residual, ...);
// the header and one row as a run streams them.
void write_coupled_history(const std::vector<StepRecord>& rows, const std::string& dir);
std::string history_csv_header();
std::string history_csv_row(const StepRecord& r);

// u_mf of a ramped run (phases.ramp_to > 0) by fluidization_intersection, per branch
struct MinFluidizationInfo {
  bool measured = false;
  double weight_per_area_Pa = 0.0;  // Σ m_p |g| / (box x · box y) = ρ_b H_i |g|
  FluidizationIntersection rising, falling;
  bool has_falling = false;  // phases.ramp_down > 0
};

struct CoupledRunInfo {
  std::string scene_path, fields_pvd, particles_pvd, spheres_pvd, iso_pvd;
  int threads = 1;
  // output_s: the steps' time in the output stage (copying a snapshot's data, waiting for the
  // previous one's files); output_thread_s: writing the files, beside the steps
  double wall_time_s = 0.0, output_s = 0.0, output_thread_s = 0.0, pack_s = 0.0;
  double solids_volume_start_m3 = 0.0, solids_volume_end_m3 = 0.0;
  double max_exchange_imbalance_N = 0.0, max_exchange_N = 0.0;
  double u_mf_m_per_s = -1.0;  // < 0: not measured (rising ramp, minimum_fluidization_velocity)
  MinFluidizationInfo min_fluidization;
  std::vector<std::string> trajectory_files;
  std::vector<dem::V3> sphere_start_m;    // each sphere's centre as the run starts (placed)
  std::vector<std::string> sphere_place;  // each sphere's sphere.<j>.place
  std::string bed_source;                 // file loaded or "rained and packed"
  std::string stopped_by = "phases";  // "phases", "run.end_time", "trouble", "SIGINT", "SIGTERM"
  std::string status = "done";  // summary.json "status" unless trouble: "interrupted", "error"
  std::string error;            // what went wrong ("error"), summary.json "error"
  std::size_t particles_carved = 0;
  std::vector<std::string> restarts;  // "gas step N, t = T s, from PATH" per restart
  double checkpoint_s = 0.0;          // wall seconds spent writing checkpoints
};

// The plan of a coupled run: its spheres (fixed or moving) and coupling from the simulation,
// the output keys from the scene.

std::string coupled_summary_json(const Scene& scene, const CoupledSimulation& sim,
                                 const std::vector<StepRecord>& rows, const CoupledRunInfo& info);

}  // namespace fictio::io
