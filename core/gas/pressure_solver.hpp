// Pressure-correction solve of SIMPLE(C):  Σ_f c_f (p'_P − p'_nb) = −ṁ_P
// c_f = ρ ε_f A d_f lives on faces (0 on walls and the inlet); outlet faces couple to p' = 0
// (Dirichlet), so the matrix is symmetric positive definite.
// Backends:
//   Pcg      matrix-free conjugate gradients, Jacobi preconditioner, TBB-parallel and
//            deterministic (fixed-grain reductions): no matrix is stored.
//   MgPcg    CG preconditioned by one symmetric V-cycle of a cell-centred aggregation
//            multigrid: 2×2×2 cells per coarse cell, coarse face coefficients the sums of
//            the fine ones (the Galerkin product for piecewise-constant transfer),
//            red–black Gauss–Seidel smoothing, the coarse correction scaled by 1.8, dense
//            Cholesky on the coarsest level.
//   EigenCg  Eigen::ConjugateGradient with IncompleteCholesky on an assembled SparseMatrix.
#pragma once
#include <array>
#include <memory>
#include <string_view>
#include <vector>

#include "core/grid/grid.hpp"

namespace fictio {

enum class PressureSolverKind { Pcg, MgPcg, EigenCg };
PressureSolverKind pressure_solver_from_name(std::string_view name);  // throws

struct PressureSystem {
  const Grid& grid;
  const std::array<Field, 3>& coef;  // c_f per face direction
};

struct LinearSolveReport {
  int iterations = 0;
  double relative_residual = 0.0;
};

struct MultigridLevel;

class PressureSolver {
 public:
  PressureSolver(PressureSolverKind kind, std::size_t cells);
  ~PressureSolver();
  PressureSolver(PressureSolver&&) noexcept;
  // Solves A x = b to ‖r‖ ≤ rel_tol ‖b‖; x holds the initial guess on entry, or, with
  // `from_zero`, is set to 0 first (the CG solvers then take b itself as the first residual:
  // no operator pass; Eigen's solver forms it as before).
  LinearSolveReport solve(const PressureSystem& sys, const Field& rhs, Field& x, double rel_tol,
                          int max_iterations, bool from_zero = false);

 private:
  PressureSolverKind kind_;
  void setup_multigrid(const PressureSystem& sys);

  Field r_, z_, s_, q_, inv_diag_;                       // CG work vectors
  std::vector<std::unique_ptr<MultigridLevel>> levels_;  // MgPcg: levels below the fine grid
};

// y = A x (matrix-free); exposed for tests.
void apply_pressure_operator(const PressureSystem& sys, const Field& x, Field& y);

}  // namespace fictio
