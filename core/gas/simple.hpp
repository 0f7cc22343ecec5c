// Locally averaged incompressible gas flow on a staggered (MAC) grid, SIMPLEC coupling.
//
//   [Eqs. 1, 6]     ∂(ρε)/∂t + ∇·(ρ ε u) = 0
//   [Eqs. 2, 7, 9]  ∂(ρεu)/∂t + ∇·(ρ ε u u) = −ε ∇p + μ ∇²(ε u)
//                                                 + β (U_FPM − u)
//
// One iteration (steady: a pseudo-time SIMPLEC iteration; transient: an outer iteration of
// a time step, implicit Euler):
//   1. momentum per face, first-order upwind convection (mass fluxes frozen from the previous
//      iterate), central diffusion of εu, drag β on the diagonal (implicit: stable for any β),
//      under-relaxation α_u; red–black Gauss–Seidel sweeps.
//   2. d_f = ε_f A / (a_P/α_u − Σ a_nb)   (SIMPLEC)
//   3. Σ_f ρ ε_f A d_f (p'_P − p'_nb) = −ṁ_P   (PressureSolver)
//   4. u_f += d_f (p'_upwind-cell − p'_downwind-cell),  p += p'
// Boundaries: z = 0 uniform inflow of superficial velocity u0 (interstitial u0/ε);
// z = top: p = 0 and zero-gradient velocity; x, y walls slip or no-slip.
// Velocities are interstitial; ε u is the superficial velocity.
#pragma once
#include <array>

#include "core/drag/drag_law.hpp"
#include "core/gas/pressure_solver.hpp"
#include "core/grid/grid.hpp"

namespace fictio {

enum class WallKind { Slip, NoSlip };

struct GasParameters {
  GasProperties gas;
  double superficial_velocity_m_s = 1.127;
  WallKind walls = WallKind::Slip;
  bool transient = false;
  double dt_s = 1e-5;
  double velocity_relaxation = 0.8;
  double pressure_relaxation = 1.0;  // SIMPLEC needs none
  int momentum_sweeps = 1;
  PressureSolverKind pressure_solver = PressureSolverKind::MgPcg;
  double pressure_rel_tol = 0.05;
  int pressure_max_iterations = 2000;
};

// Solid velocity seen by the gas per cell (U_FPM [Eq. 15]); absent when all solids rest.
struct SolidVelocityField {
  std::array<Field, 3> u;
};

struct GasIteration {
  double mass_residual = 0.0;  // Σ|ṁ_P| / inflow mass flux, before the correction
  int pressure_iterations = 0;
};

struct GasState {
  Field pressure_Pa;                        // cells, gauge (outlet = 0)
  std::array<Field, 3> velocity;            // faces, interstitial m/s
  std::array<Field, 3> velocity_prev;       // previous iterate (fluxes, relaxation)
  std::array<Field, 3> velocity_old_step;   // transient only
  Field void_fraction_old_step;             // transient only
  Field pressure_old_step;                  // transient only: for restore_time_step()
  std::array<Field, 3> coef;                // momentum d_f, then pressure-equation c_f
  std::array<Field, 3> void_fraction_face;  // ε_f, mean of the cells sharing the face
  std::array<Field, 3> mass_flux;           // ρ A ε_f u_f of the previous iterate
  Field pressure_prev;                      // previous iterate, for a last good state
  Field pressure_correction, mass_imbalance;
};

class GasSolver {
 public:
  GasSolver(const Grid& grid, const GasParameters& params);
  const GasState& state() const { return state_; }
  const Grid& grid() const { return grid_; }
  const GasParameters& params() const { return params_; }

  // Uniform interstitial inflow u0/ε everywhere (z), and a 1-D pressure estimate from β.
  void initialise(const Field& void_fraction, const Field& beta);
  // An initial condition: face velocities (interstitial) and cell pressures, also taken as the
  // previous iterate. Sizes must match the grid's faces and cells.
  void set_fields(const std::array<Field, 3>& velocity, const Field& pressure_Pa);
  // Transient: store the old time level.
  void begin_time_step(const Field& void_fraction);
  GasIteration iterate(const Field& void_fraction, const Field& beta,
                       const SolidVelocityField* solid);
  // Σ|ṁ_P| / inflow mass flux of the current fields.
  double continuity_residual(const Field& void_fraction) const;
  // Interstitial gas velocity at a cell centre (mean of its two faces per direction).
  Vec3 cell_velocity(int i, int j, int k) const;
  double inflow_mass_flux() const;
  // Residuals are normalised by this: the inflow of the initial u0 (so that u0 may reach 0).
  double reference_mass_flux() const { return reference_flux_; }
  // Changes the inflow (a ramp, or stopping the gas); the old time level is kept.
  void set_superficial_velocity(double u0_m_s) { params_.superficial_velocity_m_s = u0_m_s; }
  // Back to the fields before the last iterate() (after numerical trouble).
  void restore_previous_iterate();
  // Transient: back to the fields at begin_time_step(), before any of the step's iterations.
  void restore_time_step();
  // Continues from a saved state (a checkpoint: every field, both time levels, the previous
  // iterate), its residual reference and inflow; throws std::invalid_argument when a field's
  // size is neither the grid's nor empty.
  void restore(GasState state, double reference_mass_flux, double superficial_velocity_m_s);

 private:
  void momentum(int d, const Field& beta, const SolidVelocityField* solid);
  void mass_imbalance(const Field& eps, Field& out) const;
  void update_face_fields(const Field& eps);

  Grid grid_;
  GasParameters params_;
  GasState state_;
  PressureSolver pressure_solver_;
  double reference_flux_ = 0.0;
};

}  // namespace fictio
