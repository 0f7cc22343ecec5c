// The fictitious particle method: the gas sees each sphere as a packing of fictitious
// particles (d_fic, ε_fic) that exist only in these formulas.
//   ε       = 1 − ε_p − ε_s ε_fic                                   [Eq. 8]
//   U_FPM   = (ε_p U_p + ε_s ε_fic U_s) / (1 − ε)                   [Eq. 15], U_s [Eq. 17]
//   <d_FPM> = (1 − ε) / (ε_p/d_p + ε_s ε_fic/d_fic)                 [Eq. 22]
//             d_p: the cell's Sauter mean of its particles in a bed of several sizes
//   β_FPM   = drag law(ε, <d_FPM>, |U_FPM − u|)                      [Eqs. 10–14]
//             β_inside where α_s = 1 (set directly)                  [§6, Eq. 30]
//   F_D,j   = Σ_cells ε_sj V [β ε_fic/(1−ε) (u − U_sj) − ε_fic ∇p]  [Eq. 28]
#pragma once
#include <vector>

#include "core/drag/drag_law.hpp"
#include "core/fractions/sphere_fraction.hpp"
#include "core/gas/simple.hpp"
#include "core/grid/grid.hpp"

namespace fictio {

struct FpmParameters {
  double particle_diameter_m = 2e-3;    // d_p
  double fictitious_diameter_m = 1e-3;  // d_fic (cut cells)
  double fictitious_fraction = 0.74;    // ε_fic
  double beta_inside = 0.0;             // β where α_s = 1 [kg m⁻³ s⁻¹]
  // A bed of several sizes: each cell's Sauter mean of its particles, Σ w V_i / Σ w V_i/d_i
  // (deposit_sauter_mean), the d_p of [Eq. 22] there (0 in a cell without particles); null:
  // d_p everywhere. Owned by the simulation that deposits it.
  const Field* local_diameter = nullptr;
};

// β at α_s = 1: factor × β_Ergun(ε = 0.4, d_p) [Eq. 30] at the emulsion's Reynolds number
// Re = ρ u0 d_p / μ (Eq. 14 with ε|u| = u0).
double beta_inside_from_factor(double factor, double particle_diameter_m,
                               double superficial_velocity_m_s, const GasProperties& gas);

// [Eq. 8]
inline double fpm_void_fraction(double particle_fraction, double sphere_fraction,
                                double fictitious_fraction) {
  return 1.0 - particle_fraction - sphere_fraction * fictitious_fraction;
}

// [Eq. 15] solid velocity of the cell's mixture (one component): U_FPM = (ε_p U_p + ε_s ε_fic
// U_s)/(1 − ε)
inline double fpm_solid_velocity(double particle_fraction, double particle_velocity,
                                 double sphere_fraction, double sphere_velocity,
                                 double fictitious_fraction) {
  const double fic = sphere_fraction * fictitious_fraction;
  return (particle_fraction * particle_velocity + fic * sphere_velocity) /
         (particle_fraction + fic);
}

// [Eq. 22] Sauter mean of real and fictitious particles; requires ε_p + ε_s > 0.
double fpm_mean_diameter(double particle_fraction, double sphere_fraction,
                         const FpmParameters& fpm);

// β_FPM of one cell [Eqs. 10–14, §6].
double fpm_beta(const DragLaw& law, const FpmParameters& fpm, const GasProperties& gas,
                double particle_fraction, double sphere_fraction, double slip_m_s);

// Cell fields ε from ε_p and α_s [Eq. 8]. An empty particle field means no particles.
void update_void_fraction(const Field& particle_fraction, const Field& sphere_fraction,
                          double fictitious_fraction, Field& void_fraction);

// Cell field β from the current gas velocity (solid at rest where `solid` is null; an empty
// particle field means no particles).
void update_beta(const GasSolver& gas_solver, const DragLaw& law, const FpmParameters& fpm,
                 const Field& particle_fraction, const Field& sphere_fraction,
                 const SolidVelocityField* solid, Field& beta);

struct SphereMotion {
  Vec3 velocity_m_s{0, 0, 0};
  Vec3 angular_velocity_rad_s{0, 0, 0};
  Vec3 centre_m{0, 0, 0};
};

// The load on one sphere [Eqs. 27, 28] (computed in core/fpm/exchange.hpp).
struct FluidLoad {
  Vec3 force_N{0, 0, 0};
  Vec3 torque_Nm{0, 0, 0};
};

// Largest streamwise (z) interstitial gas velocity in the sphere's cells with ε_sj = 1
// (0 if it has none).
double max_uz_fully_inside(const GasSolver& gas_solver, const SphereCells& cells);

}  // namespace fictio
