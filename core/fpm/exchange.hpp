// The gas–solids momentum exchange, discretised once for every kind of run [docs/model.md §7].
//
// The gas face f receives, from each cell c it borders, ½ V β_c (U_FPM,c − u_f) [Eq. 9],
// implicit in u_f. The solids of c get the opposite of the whole, β_c V (U_FPM,c − ũ_c), shared
// per unit solids volume with κ_c = β_c / (1 − ε_c):
//   particle i [Eq. 25]: f_i = Σ_c w_ic V_p r_c κ_c (ũ_c − U_i) − V_p ∇p(x_i)
//   sphere j   [Eq. 28]: F_j = Σ_c ε_sj,c ε_fic V (κ_c (ũ_c − U_sj,c) − ∇p_c)
//              [Eq. 27]: T_j = Σ_c (x_c − x_j) × (the cell's part of F_j)
// ũ_c: the mean gas velocity over the cell's two faces along each direction (a boundary face,
// the inlet's or a wall's, counts too, so a boundary cell's solids feel the whole cell's drag);
// ∇p_c: the mean of the one-sided gradients over the faces the gas equations solve (p = 0 on the
// outlet plane, half a cell above the top layer).
#pragma once
#include <array>
#include <vector>

#include "core/fpm/fpm.hpp"
#include "core/fractions/sphere_fraction.hpp"
#include "core/gas/simple.hpp"
#include "core/grid/grid.hpp"

namespace fictio {

// What the solids' forces read of a cell, in one 64-byte line (a particle's [Eq. 25] loads it
// as one 8-lane vector): ũ_c, −∇p_c, the particles' share r_c of the cell's solids, κ_c.
struct alignas(64) ExchangeCell {
  double gas_velocity[3];             // ũ_c
  double minus_pressure_gradient[3];  // −∇p_c
  double particle_share;              // r_c [Eq. 25], as the caller gives it (else 0)
  double kappa;                       // κ_c = β_c / (1 − ε_c) (0 where there are no solids)
};
static_assert(sizeof(ExchangeCell) == 64, "one cache line, eight doubles");

struct CellExchange {
  std::vector<ExchangeCell> cells;
  // directions with solved faces (not a single cell between two walls): only these carry drag
  std::array<bool, 3> active{true, true, true};
  double kappa(std::size_t c) const { return cells[c].kappa; }
  double gas_velocity(int d, std::size_t c) const { return cells[c].gas_velocity[d]; }
  double pressure_gradient(int d, std::size_t c) const {
    return -cells[c].minus_pressure_gradient[d];
  }
};

// κ, ũ and ∇p of every cell from the gas state, ε and β; r_c from `particle_share` if given.
void cell_exchange(const GasSolver& gas_solver, const Field& void_fraction, const Field& beta,
                   CellExchange& out, const Field* particle_share = nullptr);

// The load of one sphere moving rigidly [Eqs. 27, 28]; `drag_N`, when given, receives the drag
// part of the force alone (the momentum the gas hands over; the pressure term is excluded).
FluidLoad sphere_load(const Grid& grid, const CellExchange& exchange, const SphereCells& cells,
                      const SphereMotion& motion, double fictitious_fraction,
                      Vec3* drag_N = nullptr);

}  // namespace fictio
