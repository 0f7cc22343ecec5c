// Gas runs with a prescribed bed: an ideal [§8.2] or frozen packed bed and fixed spheres,
// steady or transient. The stages and their edges are the plan's (core/step/plan.hpp), run as a
// tbb::flow::graph or one after another (core/step/step_graph.hpp); the equations live in
// core/{fractions,drag,fpm,gas} and core/step/gas_stage.hpp, shared with the coupled bed.
#pragma once
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/drag/drag_law.hpp"
#include "core/fpm/fpm.hpp"
#include "core/fractions/sphere_fraction.hpp"
#include "core/gas/simple.hpp"
#include "core/grid/grid.hpp"
#include "core/step/plan.hpp"
#include "core/step/step_graph.hpp"

namespace fictio {

// Particles: a DEM bed (core/dem); the gas coupling to it is not built yet (issue 4).
enum class BedKind { None, Ideal, Frozen, Particles };

struct BedConfig {
  BedKind kind = BedKind::Ideal;
  double particle_diameter_m = 2e-3;
  double particle_fraction = 0.6;  // ε_p outside spheres
  double height_m = 0.0;           // bed top; 0 = fills the box
  // packing limit in the part of a sphere cell outside it: deposited ε_p ≤ this (1 − α_s)
  double max_particle_fraction = 0.64;
  // Frozen: a packed bed (from `fictio pack`) held still and deposited onto the cells
  std::string file;
  std::vector<Vec3> frozen_centres_m;
  std::vector<double> frozen_radii_m;
};

struct FpmConfig {
  double d_fic_over_dp = 0.5;
  double eps_fic = 0.74;
  double beta_inside_factor = 1000.0;
  int subdivisions = 10;
};

struct SphereConfig {
  double diameter_m = 0.04;
  double density_kg_m3 = 1530.0;
  Vec3 position_m{0.075, 0.075, 0.2};
  bool fixed = true;
  // DEM and coupled runs only (a gas run holds its spheres fixed):
  Vec3 velocity_m_s{0, 0, 0}, angular_velocity_rad_s{0, 0, 0};  // a free sphere's start
  bool place_on_bed = false;  // sphere.place = "bed-surface": resting on the loaded bed
};

struct RunConfig {
  double end_time_s = 0.0;    // transient: stop at this simulated time
  int max_iterations = 2000;  // steady: iteration cap
  int min_iterations = 10;
  double tolerance = 1e-5;        // continuity residual Σ|ṁ| / ṁ_in
  double force_tolerance = 1e-3;  // steady: F_D change over the last tenth of iterations
  int outer_iterations = 20;      // transient: SIMPLE iterations per time step (cap)
  double average_window_s = 0.0;  // transient: force-averaging window (0: last tenth of steps)
  bool start_at_rest = false;     // gas at rest and p = 0 at the start, not the 1-D estimate
  Schedule schedule = Schedule::Graph;  // the plan's stages as a graph, or one after another
};

struct OutputConfig {
  bool fields = true;
  int every = 0;                  // steady: snapshot every N iterations (0: final only)
  double interval_s = 0.0;        // transient: snapshot interval (0: final only)
  double isosurface_level = 0.8;  // ε of the void isosurface written with fields (0: none)
};

struct SimulationConfig {
  Grid grid;
  GasParameters gas;
  std::string drag_law = "ergun-wen-yu";
  BedConfig bed;
  FpmConfig fpm;
  std::vector<SphereConfig> spheres;
  RunConfig run;
  OutputConfig output;
};

// Values derived from a config (shown by `fictio check`, stored in summary.json).
struct DerivedParameters {
  std::size_t cells = 0;
  double sphere_reynolds = 0.0;    // Re_s = u0 d_s / ν [Eq. 29]
  double particle_reynolds = 0.0;  // ρ u0 d_p / μ
  double beta_inside = 0.0;        // β at α_s = 1
  double ergun_dpdz_Pa_m = 0.0;    // Ergun bed pressure gradient at the bed's ε
  double d_fic_m = 0.0;
  double sphere_cells_across = 0.0;  // d_s / Δx
};
DerivedParameters derive(const SimulationConfig& config);
// What a config activates, for its plan.
PlanScene plan_scene(const SimulationConfig& config);

struct SphereResult {
  Vec3 fluid_force_N{0, 0, 0};    // time-averaged [Eq. 28]
  Vec3 fluid_torque_Nm{0, 0, 0};  // time-averaged, about the centre
  Vec3 last_force_N{0, 0, 0};
  double max_uz_inside_over_u0 = 0.0;
  double volume_from_fractions_m3 = 0.0;  // Σ ε_sj V_cell
};

struct RunResult {
  int steps = 0;
  double simulated_time_s = 0.0;
  bool converged = false;
  double continuity_residual = 0.0;
  double wall_time_s = 0.0;
  std::vector<SphereResult> spheres;
  std::vector<double> monitor_history;  // F_D,z of the first sphere, or the inlet pressure
  std::string trouble;                  // non-empty when the run stopped on numerical trouble
  bool interrupted = false;             // the stop hook asked the run to stop (a signal)
  double bed_dpdz_Pa_m = 0.0;           // mean −dp/dz between 10% and 25% of the bed height
  std::vector<std::pair<std::string, double>> timings_s;  // seconds per module (graph node)
  std::size_t frozen_particles_removed = 0;  // frozen bed: particles inside a sphere, carved out
  double frozen_volume_clipped = 0.0;        // frozen bed: fraction of solids volume clipped
};

struct Progress {
  int step = 0;
  double time_s = 0.0;
  double residual = 0.0;
  double monitor = 0.0;
  int max_steps = 0;
  double end_time_s = 0.0;
};

class Simulation {
 public:
  explicit Simulation(SimulationConfig config);
  ~Simulation();

  // Writer called from the graph's output node (label: "step_N", "final", "last_good").
  using OutputHook =
      std::function<void(const Simulation&, int step, double time_s, const std::string& label)>;
  using ProgressHook = std::function<void(const Progress&)>;
  // stop: polled before each step (iteration); true ends the run there, as done but
  // `interrupted` (the final snapshot is written)
  using StopHook = std::function<bool()>;
  RunResult run(OutputHook on_output = {}, ProgressHook on_progress = {}, StopHook stop = {});

  const SimulationConfig& config() const { return config_; }
  const GasSolver& gas() const { return *gas_; }
  const Field& void_fraction() const { return void_fraction_; }
  const Field& sphere_fraction() const { return sphere_fraction_; }
  const Field& particle_fraction() const { return particle_fraction_; }  // empty: no bed
  const Field& beta() const { return beta_; }
  const std::vector<SphereCells>& sphere_cells() const { return sphere_cells_; }
  const Plan& plan() const { return plan_; }
  void set_trace(Trace* trace) { trace_ = trace; }  // each stage's start and end, per step

 private:
  class Run;  // one run's state between steps (the runner's Stepper)
  void setup_fractions();
  void frozen_bed_fraction();

  SimulationConfig config_;
  FpmParameters fpm_;
  DragLaw drag_law_;
  std::unique_ptr<GasSolver> gas_;
  Field particle_fraction_, sphere_fraction_, void_fraction_, beta_;
  Field particle_sauter_;  // a frozen bed of several sizes: each cell's d_32 [Eq. 22]
  std::vector<SphereCells> sphere_cells_;
  Plan plan_;
  std::vector<std::pair<std::string, double>> setup_seconds_;
  Trace* trace_ = nullptr;
  std::size_t frozen_removed_ = 0;
  double frozen_clipped_ = 0.0;
};

// "" when the gas fields are sound; otherwise where (face, position) and the probable cause of
// NaN or runaway velocity (|u| ≥ velocity_limit).
std::string numerical_trouble(const Grid& grid, const GasState& state, double velocity_limit,
                              int step);

// Prescribed ideal bed [§8.2]: ε_p = fraction × (1 − α_s) × (cell share below the bed top).
void ideal_bed_fraction(const Grid& grid, const BedConfig& bed, const Field& sphere_fraction,
                        Field& particle_fraction);

}  // namespace fictio
