// The coupled step: DEM particles and free spheres in a transient gas [docs/model.md §2–§7].
//
// One gas step of Δt_gas = dem_substeps × Δt_DEM is a tbb::flow::graph built from the modules
// the scene activates:
//
//   [deposit ε_p, U_p (CIC)] ──┐
//                              ├─► [ε, U_FPM, β_FPM] ─► [SIMPLE outer iterations] ─► [gas → solids
//                              forces] ─► [DEM sub-steps] ─► [monitor]
//   [sphere subdivision]* ─────┘
//   * only where a sphere exists; it runs beside the deposit.
//
// Momentum exchange, exactly conservative: the gas face f receives, from each cell c it borders,
//   ½ V β_c (U_FPM,c − u_f)                                         [Eq. 9], implicit in u_f
// so cell c hands the gas β_c Σ_f ½V (U_FPM,c − u_f) over its solved faces f; the halves at its
// unsolved faces (inlet, walls) go to the boundary. The solids of c get the opposite of the
// whole, β_c V (U_FPM,c − ũ_c), split per unit solids volume with κ_c = β_c / (1 − ε_c):
//   particle i:  f_i = Σ_c w_ic V_p r_c κ_c (ũ_c − U_i) − V_p ∇p(x_i)          [Eq. 25]
//   sphere j:    F_j = Σ_c ε_sj,c ε_fic V κ_c (ũ_c − U_sj,c) − ε_fic ε_sj,c V ∇p_c   [Eq. 28]
// (w_ic: cloud-in-cell weights, r_c: the share of ε_p kept after clipping, ũ_c: mean gas
// velocity over the cell's two faces). Σ_i w_ic V_p r_c = ε_p V and Eq. 15 make the sums equal:
// the momentum the gas and the boundaries gain equals what the solids lose, to round-off.
// The forces are held over the DEM sub-steps (explicit coupling; the particle relaxation time
// m_p (1 − ε) / (β V_p) ≈ 0.6 s in the §8.3 bed is far longer than Δt_gas).
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/dem/dem_solver.hpp"
#include "core/drag/drag_law.hpp"
#include "core/fpm/fpm.hpp"
#include "core/fractions/particle_deposit.hpp"
#include "core/fractions/sphere_fraction.hpp"
#include "core/gas/simple.hpp"
#include "core/grid/grid.hpp"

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
  double max_particle_fraction = 0.64;  // ε_p ≤ this × (1 − α_s): the deposit's cap in sphere cells
  double velocity_limit_m_s = 50.0;  // |u| or |U_p| above this is numerical trouble
  // Prescribed particles at rest, as the ideal bed of §8.2: ε_p += this × (1 − α_s) below
  // ideal_bed_height_m (0: none). For tests of a free sphere without DEM particles.
  double ideal_bed_fraction = 0.0;
  double ideal_bed_height_m = 1e300;
  PhaseConfig phases;
  // true: the DEM sub-steps of a gas step run beside its SIMPLE iterations, with the gas forces
  // of the step before (lagged one gas step; the exchange stays exact, one step late)
  bool overlap_dem_with_gas = false;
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
  std::vector<SphereState> spheres;
};

// Momentum balance of the last exchange [N]: what the gas equations received, what the
// solids were given, and what the boundaries took (the halves of the cells at the inlet and
// the walls, whose faces the gas equations do not solve). The three sum to zero.
struct ExchangeBalance {
  dem::V3 gas_gain, solids_gain, boundary_gain;  // drag parts (pressure-gradient terms excluded)
};

struct CoupledTimings {  // wall seconds per graph node
  double deposit = 0.0, subdivision = 0.0, fractions = 0.0, gas = 0.0, forces = 0.0, dem = 0.0,
         monitor = 0.0;
};

// The graph's nodes a coupled scene activates, in order (what `fictio check` lists).
namespace node {
inline constexpr const char* deposit = "deposit ε_p, U_p (cloud-in-cell)";
inline constexpr const char* subdivision = "sphere subdivision ε_sj [Eq. 18] (beside the deposit)";
inline constexpr const char* fractions = "ε [Eq. 8], U_FPM [Eq. 15], β_FPM [Eqs. 10-14]";
inline constexpr const char* gas = "gas: SIMPLEC outer iterations (transient)";
inline constexpr const char* forces = "gas -> solids forces [Eqs. 25, 28], fluid torque";
inline constexpr const char* dem =
    "DEM sub-steps: contact search, contact forces, integration [Eqs. 23-27]";
inline constexpr const char* monitor = "monitor: trajectory, trouble, phase";
}  // namespace node

inline std::vector<std::string> coupled_modules(bool has_spheres) {
  std::vector<std::string> m{node::deposit};
  if (has_spheres) m.push_back(node::subdivision);
  for (const char* n : {node::fractions, node::gas, node::forces, node::dem, node::monitor})
    m.push_back(n);
  return m;
}

class CoupledSimulation {
 public:
  CoupledSimulation(CoupledConfig config, dem::ParticleStore particles,
                    std::vector<dem::SphereBody> spheres);
  ~CoupledSimulation();
  CoupledSimulation(const CoupledSimulation&) = delete;  // the graph's nodes hold `this`
  CoupledSimulation& operator=(const CoupledSimulation&) = delete;

  // One gas step (the graph once); returns its record. Sets trouble() instead of advancing the
  // solids when the gas or the particles went bad.
  StepRecord step();
  // The phase at the current time and its inflow; "done" once the settling phase ended.
  std::string phase() const;
  bool done() const { return phase() == "done"; }

  const std::string& trouble() const { return trouble_; }
  // After trouble: true when the fields and solids are still those of the last good step (the
  // gas failed and was restored before the solids moved), false when the solids went bad.
  bool holds_last_good_state() const { return trouble_in_gas_; }
  double time_s() const { return time_s_; }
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
  const CoupledTimings& timings() const { return timings_; }
  std::vector<std::string> modules() const;  // graph nodes, in order

 private:
  struct Graph;
  void deposit();
  void subdivide();
  void fractions();
  void gas_step();
  void forces();
  void dem_substeps();
  void monitor();
  double inflow_now() const;
  double boundary_share(int d) const;

  CoupledConfig config_;
  DragLaw drag_law_;
  std::unique_ptr<GasSolver> gas_;
  std::unique_ptr<dem::DemSolver> dem_;
  std::unique_ptr<Graph> graph_;
  Field particle_fraction_, particle_fraction_raw_, deposit_share_, sphere_fraction_,
      void_fraction_, beta_;
  std::array<Field, 3> particle_velocity_;
  std::array<Field, 3> kappa_, cell_gas_velocity_,
      cell_pressure_gradient_;  // forces(): per cell, per direction
  SolidVelocityField solid_;
  std::vector<SphereCells> sphere_cells_;
  DepositWork deposit_work_;
  ExchangeBalance exchange_;
  CoupledTimings timings_;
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
};

}  // namespace fictio
