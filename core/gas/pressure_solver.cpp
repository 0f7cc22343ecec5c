#include "core/gas/pressure_solver.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#include <cmath>
#include <stdexcept>
#include <string>

namespace fictio {

PressureSolverKind pressure_solver_from_name(std::string_view name) {
  if (name == "pcg") return PressureSolverKind::Pcg;
  if (name == "eigen-cg") return PressureSolverKind::EigenCg;
  throw std::invalid_argument("unknown pressure solver '" + std::string(name) + "'");
}

namespace {

constexpr std::size_t kGrain = 4096;

// Diagonal of A: Σ_f c_f over the cell's six faces.
double diagonal(const PressureSystem& s, int i, int j, int k) {
  const Grid& g = s.grid;
  return s.coef[0][g.face(0, i, j, k)] + s.coef[0][g.face(0, i + 1, j, k)] +
         s.coef[1][g.face(1, i, j, k)] + s.coef[1][g.face(1, i, j + 1, k)] +
         s.coef[2][g.face(2, i, j, k)] + s.coef[2][g.face(2, i, j, k + 1)];
}

template <class Body>
void for_planes(const Grid& g, Body&& body) {
  tbb::parallel_for(tbb::blocked_range<int>(0, g.n[2]), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k < r.end(); ++k) body(k);
  });
}

// Deterministic (thread-count independent) dot product.
double dot(const Field& a, const Field& b) {
  return tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, a.size(), kGrain), 0.0,
      [&](const tbb::blocked_range<std::size_t>& r, double acc) {
        for (std::size_t m = r.begin(); m < r.end(); ++m) acc += a[m] * b[m];
        return acc;
      },
      std::plus<double>(), tbb::simple_partitioner());
}

}  // namespace

void apply_pressure_operator(const PressureSystem& s, const Field& x, Field& y) {
  const Grid& g = s.grid;
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  for_planes(g, [&](int k) {
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const std::size_t c = g.cell(i, j, k);
        const double xc = x[c];
        double acc = 0.0;
        double cf;
        cf = s.coef[0][g.face(0, i, j, k)];
        acc += cf * (xc - (i > 0 ? x[c - 1] : 0.0));
        cf = s.coef[0][g.face(0, i + 1, j, k)];
        acc += cf * (xc - (i + 1 < nx ? x[c + 1] : 0.0));
        cf = s.coef[1][g.face(1, i, j, k)];
        acc += cf * (xc - (j > 0 ? x[c - nx] : 0.0));
        cf = s.coef[1][g.face(1, i, j + 1, k)];
        acc += cf * (xc - (j + 1 < ny ? x[c + nx] : 0.0));
        cf = s.coef[2][g.face(2, i, j, k)];
        acc += cf * (xc - (k > 0 ? x[c - std::size_t(nx) * ny] : 0.0));
        cf = s.coef[2][g.face(2, i, j, k + 1)];
        acc += cf * (xc - (k + 1 < nz ? x[c + std::size_t(nx) * ny] : 0.0));
        y[c] = acc;
      }
  });
}

PressureSolver::PressureSolver(PressureSolverKind kind, std::size_t cells) : kind_(kind) {
  if (kind_ == PressureSolverKind::Pcg) {
    r_.assign(cells, 0.0);
    z_.assign(cells, 0.0);
    s_.assign(cells, 0.0);
    q_.assign(cells, 0.0);
  }
}

LinearSolveReport PressureSolver::solve(const PressureSystem& sys, const Field& rhs, Field& x,
                                        double rel_tol, int max_iterations) {
  const Grid& g = sys.grid;
  const std::size_t n = g.cell_count();
  LinearSolveReport rep;
  const double b_norm = std::sqrt(dot(rhs, rhs));
  if (b_norm == 0.0) {
    std::fill(x.begin(), x.end(), 0.0);
    return rep;
  }

  if (kind_ == PressureSolverKind::EigenCg) {
    using SpMat = Eigen::SparseMatrix<double, Eigen::RowMajor>;
    std::vector<Eigen::Triplet<double>> t;
    t.reserve(7 * n);
    const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
    for (int k = 0; k < nz; ++k)
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          const int c = int(g.cell(i, j, k));
          t.emplace_back(c, c, diagonal(sys, i, j, k));
          auto off = [&](bool has, int nb, double cf) {
            if (has && cf != 0.0) t.emplace_back(c, nb, -cf);
          };
          off(i > 0, c - 1, sys.coef[0][g.face(0, i, j, k)]);
          off(i + 1 < nx, c + 1, sys.coef[0][g.face(0, i + 1, j, k)]);
          off(j > 0, c - nx, sys.coef[1][g.face(1, i, j, k)]);
          off(j + 1 < ny, c + nx, sys.coef[1][g.face(1, i, j + 1, k)]);
          off(k > 0, c - nx * ny, sys.coef[2][g.face(2, i, j, k)]);
          off(k + 1 < nz, c + nx * ny, sys.coef[2][g.face(2, i, j, k + 1)]);
        }
    SpMat a{Eigen::Index(n), Eigen::Index(n)};
    a.setFromTriplets(t.begin(), t.end());
    Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper,
                             Eigen::IncompleteCholesky<double>> cg;
    cg.setTolerance(rel_tol);
    cg.setMaxIterations(max_iterations);
    cg.compute(a);
    Eigen::Map<const Eigen::VectorXd> b(rhs.data(), long(n));
    Eigen::Map<Eigen::VectorXd> xv(x.data(), long(n));
    xv = cg.solveWithGuess(b, Eigen::VectorXd(xv));
    rep.iterations = int(cg.iterations());
    rep.relative_residual = cg.error();
    return rep;
  }

  // Jacobi-preconditioned CG, matrix-free.
  apply_pressure_operator(sys, x, q_);
  tbb::parallel_for(std::size_t(0), n, [&](std::size_t m) { r_[m] = rhs[m] - q_[m]; });
  auto precondition = [&]() {
    for_planes(g, [&](int k) {
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          const std::size_t c = g.cell(i, j, k);
          const double dg = diagonal(sys, i, j, k);
          z_[c] = dg > 0.0 ? r_[c] / dg : r_[c];
        }
    });
  };
  precondition();
  s_ = z_;
  double rz = dot(r_, z_);
  double r_norm = std::sqrt(dot(r_, r_));
  int it = 0;
  while (r_norm > rel_tol * b_norm && it < max_iterations) {
    apply_pressure_operator(sys, s_, q_);
    const double alpha = rz / dot(s_, q_);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t m = r.begin(); m < r.end(); ++m) {
                          x[m] += alpha * s_[m];
                          r_[m] -= alpha * q_[m];
                        }
                      });
    precondition();
    const double rz_new = dot(r_, z_);
    const double beta = rz_new / rz;
    rz = rz_new;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, kGrain),
                      [&](const tbb::blocked_range<std::size_t>& r) {
                        for (std::size_t m = r.begin(); m < r.end(); ++m)
                          s_[m] = z_[m] + beta * s_[m];
                      });
    r_norm = std::sqrt(dot(r_, r_));
    ++it;
  }
  rep.iterations = it;
  rep.relative_residual = r_norm / b_norm;
  return rep;
}

}  // namespace fictio
