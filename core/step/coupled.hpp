// The coupled bed: DEM particles and free or fixed spheres in a transient gas [docs/model.md
// §2–§7]. One gas step of Δt_gas = dem_substeps × Δt_DEM runs the plan's stages
// (core/step/plan.cpp, `fictio check` prints them): the deposit and the moving spheres'
// subdivision side by side, then ε, U_FPM, β, the gas, the exchange [Eqs. 9, 25, 27, 28;
// core/fpm/exchange.hpp] with the particles' and the spheres' parts side by side, the DEM
// sub-steps, the monitor. The exchange is exact: what the gas and the boundaries gain equals
// what the solids lose, to round-off (ExchangeBalance).
//
// Sequential coupling: the DEM sub-steps of step n use the forces of step n's gas. Explicit
// coupling (time.overlap): they run beside step n's gas with the forces of step n − 1, as
// CFD–DEM codes such as CFDEMcoupling do; the first step is sequential, so that no DEM step
// uses the forces of the guessed start field. Corrected (time.overlap_correction, the default
// with it): once step n's forces are known, the velocities and positions get what they would
// have added over the sub-steps beyond those of step n − 1, so only the contact forces of the
// sub-steps differ from the sequential scheme's (computed from positions that lag by up to
// ½ ΔF/m Δt_gas² and velocities by ΔF/m Δt_gas; the tangential springs do not see it).
// The forces are held over the sub-steps (the particle relaxation time
// m_p (1 − ε) / (β V_p) ≈ 0.6 s in the §8.3 bed is far longer than Δt_gas).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/dem/dem_solver.hpp"
#include "core/drag/drag_law.hpp"
#include "core/fpm/exchange.hpp"
#include "core/fpm/fpm.hpp"
#include "core/fractions/particle_deposit.hpp"
#include "core/fractions/sphere_fraction.hpp"
#include "core/gas/simple.hpp"
#include "core/grid/grid.hpp"
#include "core/step/dem_steps.hpp"
#include "core/step/plan.hpp"
#include "core/step/runner.hpp"
#include "core/step/step_graph.hpp"

namespace fictio {

// Phases of a run [§8.3]: fluidize at u0 (or ramp u0 linearly to ramp_to over the phase, and
// with ramp_down_s > 0 back to u0 over that time: "defluidize"), then stop the gas (inflow 0)
// and let everything settle.
struct PhaseConfig {
  double fluidize_s = 3.0;
  double ramp_to_m_s = 0.0;                // > 0: u0 ramps from gas.superficial_velocity to this
  double ramp_down_s = 0.0;                // > 0 (with ramp_to): then back to u0 over this time
  double settle_s = 1.0;                   // cap of the settling phase (0: no settling phase)
  double settle_ke_per_particle_J = 1e-9;  // settled when KE / N falls below this
  double settle_min_s = 0.1;               // settle at least this long after the gas stops
  double gas_off_s() const { return fluidize_s + ramp_down_s; }  // the gas stops here
};

struct CoupledConfig {
  Grid grid;
  GasParameters gas;  // transient; gas.dt_s is set to dem_substeps × dem.dt_s
  std::string drag_law = "ergun-wen-yu";
  FpmParameters fpm;
  int subdivisions = 10;
  dem::DemParameters dem;
  int dem_substeps = 1;                 // DEM steps per gas step (time.dem_substeps)
  int outer_iterations = 8;             // SIMPLE iterations per gas step (cap)
  double tolerance = 1e-4;              // continuity residual that ends the outer iterations
  double max_particle_fraction = 0.64;  // ε_p ≤ this (1 − α_s) in sphere cells (bed.max_…)
  // The numerical guard, every gas step (scene keys guard.*): trouble when the gas, a particle
  // or a sphere is faster than velocity_limit_m_s, ε leaves [min_void_fraction, 1], or the
  // solids' kinetic energy per particle exceeds max_kinetic_energy_per_particle_J, or a contact
  // overlaps by more than max_overlap of the particle's radius.
  double velocity_limit_m_s = 50.0;  // guard.max_speed
  double min_void_fraction = 0.05;   // guard.min_void_fraction
  double max_overlap = 1.0;          // guard.max_overlap: of a particle's radius, any contact
  double max_kinetic_energy_per_particle_J = 0.01;  // guard.max_kinetic_energy_per_particle
  // Prescribed particles at rest, as the ideal bed of §8.2: ε_p += this × (1 − α_s) below
  // ideal_bed_height_m (0: none). For tests of a free sphere without DEM particles.
  double ideal_bed_fraction = 0.0;
  double ideal_bed_height_m = 1e300;
  PhaseConfig phases;
  // true: explicit coupling, the DEM sub-steps of a gas step beside its SIMPLE iterations with
  // the gas forces of the step before (the exchange stays exact, one step late); the first step
  // is sequential
  bool overlap_dem_with_gas = false;
  // with it: after the gas step, each particle and free sphere gets what the step's own forces
  // add over the sub-steps beyond the lagged ones they held, as under a constant acceleration
  // ΔF/m: Δv = ΔF Δt_gas / m, Δx = ΔF Δt_gas² / 2m (Δω from the torque likewise);
  // the contact forces of the sub-steps keep the lagged path
  bool overlap_correction = true;
  Schedule schedule = Schedule::Graph;
};

// What one gas step did (the trajectory and history rows).
struct SphereState {
  dem::V3 position, velocity, omega;
  dem::V3 fluid_force, fluid_torque;  // [Eqs. 27–28] of this gas step
  dem::V3 contact_force;              // mean over the DEM sub-steps
  double weight_N = 0.0;              // |m_s g|
};
struct StepRecord {
  long step = 0;
  double time_s = 0.0;
  std::string phase;
  double superficial_velocity_m_s = 0.0;
  double inlet_pressure_Pa = 0.0;  // mean pressure of the bottom cell layer (bed Δp, outlet p = 0)
  double continuity_residual = 0.0;
  int outer_iterations = 0;
  double kinetic_energy_J = 0.0;
  double min_void_fraction = 1.0;
  double bed_surface_m = 0.0, bubble_fraction = 0.0;  // core/fractions/bed_measures.hpp
  std::vector<SphereState> spheres;
};

// Momentum balance of the last exchange [N]: what the gas equations received, what the
// solids were given, and what the boundaries took (the halves of the cells at the inlet and
// the walls, whose faces the gas equations do not solve). The three sum to zero.
// Particle volume that the deposit spread into sphere cells and the ε_p cap hid from the gas,
// as a share of the particle volume deposited (the DEM keeps every particle).
struct ClippedVolume {
  double last_share = 0.0;  // of the last step
  double max_share = 0.0;   // the largest of any step
  double share_sum = 0.0;   // summed over the steps (mean = share_sum / steps)
};

struct ExchangeBalance {
  dem::V3 gas_gain, solids_gain, boundary_gain;  // drag parts (pressure-gradient terms excluded)
};

// What a coupled run carries from one gas step to the next; a checkpoint holds it and restoring
// it continues the run bit for bit: the DEM, the gas with both time levels and its previous
// iterate, the void fraction of the step before (a step takes the gas's old time level from
// it), the clock, the settling rule's state, the clipped-volume tallies, the last exchange
// balance and the measures of the bed as it was loaded.
struct CoupledState {
  dem::DemState dem;
  GasState gas;
  double gas_reference_mass_flux = 0.0, superficial_velocity_m_s = 0.0;
  Field void_fraction;
  double time_s = 0.0, settle_start_s = -1.0;
  long steps = 0;
  bool settled = false;
  ClippedVolume clip;
  ExchangeBalance exchange;
  double initial_bed_height_m = 0.0, initial_bulk_density_kg_m3 = 0.0;
};

// What a coupled bed activates, for its plan; `output`: snapshots written by the output stage
// (CoupledSimulation::set_output), `isosurface`: with the void-fraction isosurface.
PlanScene plan_scene(const CoupledConfig& config, const std::vector<dem::SphereBody>& spheres,
                     bool output = false, bool isosurface = false);

class CoupledSimulation final : public Stepper {
 public:
  CoupledSimulation(CoupledConfig config, dem::ParticleStore particles,
                    std::vector<dem::SphereBody> spheres);
  ~CoupledSimulation();
  CoupledSimulation(const CoupledSimulation&) = delete;  // the graph's nodes hold `this`
  CoupledSimulation& operator=(const CoupledSimulation&) = delete;

  // One gas step (the graph once); returns its record. Sets trouble() instead of advancing the
  // solids when the gas or the particles went bad.
  StepRecord step();
  // The runner's view (core/step/runner.hpp): a step; the phases' end; Δt_gas.
  bool advance() override {
    step();
    return trouble_.empty();
  }
  bool finished() const override { return done(); }
  const StepRecord& last_record() const { return record_; }  // of the last step
  double step_s() const override { return config_.dem_substeps * config_.dem.dt_s; }
  // The phase at the current time and its inflow; "done" once the settling phase ended.
  std::string phase() const;
  bool done() const { return phase() == "done"; }

  const std::string& trouble() const { return trouble_; }
  // After trouble: true when the fields and solids are still those of the last good step (the
  // gas failed and was restored before the solids moved), false when the solids went bad.
  bool holds_last_good_state() const { return trouble_in_gas_; }
  double time_s() const override { return time_s_; }
  long steps() const { return steps_; }
  double initial_bed_height_m() const { return initial_bed_height_m_; }
  // ρ_b of the loaded bed: particle mass / (box floor area × initial_bed_height_m()); the
  // sphere is not counted
  double initial_bulk_density_kg_m3() const { return initial_bulk_density_kg_m3_; }
  double particle_volume_m3() const;  // Σ V_p (solids mass / ρ_p is constant)

  const CoupledConfig& config() const { return config_; }
  const Grid& grid() const { return config_.grid; }
  const GasSolver& gas() const { return *gas_; }
  const dem::DemSolver& dem() const { return *dem_; }
  dem::DemSolver& dem() {
    return *dem_;
  }  // before the first step: placing a bed's contact histories
  const Field& void_fraction() const { return void_fraction_; }
  const Field& sphere_fraction() const { return sphere_fraction_; }
  const Field& particle_fraction() const { return particle_fraction_; }
  const Field& beta() const { return beta_; }
  const SolidVelocityField& solid_velocity() const { return solid_; }
  const ExchangeBalance& exchange() const { return exchange_; }
  const ClippedVolume& clipped_volume() const { return clip_; }
  const Plan& plan() const { return plan_; }
  // wall seconds per stage id (a DEM sub-step's stages as "dem.<id>"), in plan order
  std::vector<std::pair<std::string, double>> timings() const;
  void set_trace(Trace* trace);  // before the first step: each stage's start and end, per step
  // Before the first step: the output stage, after the monitor of each step that did not fail,
  // calls `write` with the step's record (the writer decides whether a snapshot is due).
  void set_output(std::function<void(const StepRecord&)> write, bool isosurface);

  // The state after the last step (checkpoints); only without trouble.
  CoupledState state() const;
  // Continues from `s`, a state of a run of the same config whose bodies this simulation was
  // made with (their count and kind); throws std::invalid_argument when it does not fit.
  void restore(CoupledState s);

 private:
  void build_graphs();
  void deposit();
  void subdivide(bool moving_only);
  void fractions();
  void gas_step();
  void cell_exchange_stage();
  void particle_forces();
  void sphere_forces();
  void dem_substeps();
  void monitor();  // (coupled_monitor.cpp, with the guard)
  void guard();
  double inflow_now() const;
  double boundary_share(int d) const;

  CoupledConfig config_;
  DragLaw drag_law_;
  std::unique_ptr<GasSolver> gas_;
  std::unique_ptr<dem::DemSolver> dem_;
  Plan plan_;
  Trace* trace_ = nullptr;
  std::function<void(const StepRecord&)> output_;
  std::unique_ptr<StepGraph> graph_, first_graph_;
  std::unique_ptr<DemSteps> dem_steps_;
  Field particle_fraction_, particle_fraction_raw_, deposit_share_, sphere_fraction_,
      void_fraction_, beta_;
  std::array<Field, 3> particle_velocity_;
  CellExchange cell_exchange_;
  using Lanes8 = double __attribute__((vector_size(64)));  // (GCC's vector extension)
  dem::V3 particle_drag_, sphere_drag_;                    // the solids' gains of this step
  SolidVelocityField solid_;
  std::vector<SphereCells> sphere_cells_;
  DepositWork deposit_work_;
  Field particle_sauter_;  // a bed of several sizes: each cell's d_32 [Eq. 22]; else empty
  ExchangeBalance exchange_;
  ClippedVolume clip_;
  StepRecord record_;
  std::vector<dem::V3> contact_sum_;  // per sphere, over the sub-steps
  // overlap: the solids as the gas step saw them (the DEM moves on meanwhile)
  std::vector<dem::V3> snap_position_, snap_velocity_;
  std::vector<std::uint32_t> snap_id_, index_of_id_;
  std::vector<dem::SphereBody> snap_spheres_;
  void snapshot_solids();
  std::string trouble_;
  double time_s_ = 0.0, initial_bed_height_m_ = 0.0, settle_start_s_ = -1.0;
  double initial_bulk_density_kg_m3_ = 0.0;
  long steps_ = 0;
  bool settled_ = false;
  bool trouble_in_gas_ = false;
  bool lagged_step_ = false;  // this step's DEM runs beside its gas (explicit coupling)
  // the force stages correct the solids for this step's new forces (time.overlap_correction)
  bool corrects_lag() const { return lagged_step_ && config_.overlap_correction; }
};

}  // namespace fictio
