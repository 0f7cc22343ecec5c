// The gas–solids momentum exchange, discretised once for every kind of run [docs/model.md §7].
//
// The gas face f receives, from each cell c it borders, ½ V β_c (U_FPM,c − u_f) [Eq. 9],
// implicit in u_f. The solids of c get the opposite of the whole, β_c V (U_FPM,c − ũ_c), shared
// per unit solids volume with κ_c = β_c / (1 − ε_c):
//   particle i:  f_i = Σ_c w_ic V_p r_c κ_c (ũ_c − U_i) − V_p ∇p(x_i)               [Eq. 25]
//   sphere j:    F_j = Σ_c ε_sj,c ε_fic V κ_c (ũ_c − U_sj,c) − ε_fic ε_sj,c V ∇p_c  [Eq. 28]
//                T_j = Σ_c (x_c − x_j) × (the cell's part of F_j)                    [Eq. 27]
// ũ_c: the mean gas velocity over the cell's two faces along each direction (a boundary face,
// the inlet's or a wall's, counts too, so a boundary cell's solids feel the whole cell's drag);
// ∇p_c: the mean of the one-sided gradients over the faces the gas equations solve (p = 0 on the
// outlet plane, half a cell above the top layer).
#pragma once
#include <array>

#include "core/fpm/fpm.hpp"
#include "core/fractions/sphere_fraction.hpp"
#include "core/gas/simple.hpp"
#include "core/grid/grid.hpp"

namespace fictio {

struct CellExchange {
  Field kappa;                        // κ_c = β_c / (1 − ε_c) (0 where there are no solids)
  std::array<Field, 3> gas_velocity;  // ũ_c
  std::array<Field, 3> pressure_gradient;  // ∇p_c
  // directions with solved faces (not a single cell between two walls): only these carry drag
  std::array<bool, 3> active{true, true, true};
};

// κ, ũ and ∇p of every cell from the gas state, ε and β.
void cell_exchange(const GasSolver& gas_solver, const Field& void_fraction, const Field& beta,
                   CellExchange& out);

// The load of one sphere moving rigidly [Eqs. 27, 28]; `drag_N`, when given, receives the drag
// part of the force alone (the momentum the gas hands over; the pressure term is excluded).
FluidLoad sphere_load(const Grid& grid, const CellExchange& exchange, const SphereCells& cells,
                      const SphereMotion& motion, double fictitious_fraction,
                      Vec3* drag_N = nullptr);

}  // namespace fictio
