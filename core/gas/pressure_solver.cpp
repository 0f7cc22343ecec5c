#include "core/gas/pressure_solver.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>
#include <tbb/partitioner.h>

#include "core/grid/plane_loop.hpp"

// GCC 12 with -march=native (AVX-512) warns "'__Y' may be used uninitialized" in
// avx512fintrin.h, inlined from Eigen's dense product kernel (gebp_kernel → ploadquad, via the
// Cholesky solve) and its conjugate_gradient: Eigen's packet code builds on
// _mm256_undefined_pd() on purpose. Silenced for Eigen's headers only; the warning stays on
// for this file's own code.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <Eigen/Cholesky>
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCore>
#pragma GCC diagnostic pop
#include <cmath>
#include <stdexcept>
#include <string>

namespace fictio {

PressureSolverKind pressure_solver_from_name(std::string_view name) {
  if (name == "pcg") return PressureSolverKind::Pcg;
  if (name == "eigen-cg") return PressureSolverKind::EigenCg;
  if (name == "mg-pcg") return PressureSolverKind::MgPcg;
  throw std::invalid_argument("unknown pressure solver '" + std::string(name) + "'");
}

namespace {

constexpr std::size_t kGrain = 4096;

// Diagonal of A along row (j, k): out(i, Σ_f c_f over cell (i, j, k)'s six faces) for each i.
template <class Out>
void row_diagonal(const PressureSystem& s, int j, int k, Out&& out) {
  const Grid& g = s.grid;
  const auto& [cx, cy, cz] = s.coef;
  const double* xf = &cx[g.face(0, 0, j, k)];
  const double *ym = &cy[g.face(1, 0, j, k)], *yp = &cy[g.face(1, 0, j + 1, k)];
  const double *zm = &cz[g.face(2, 0, j, k)], *zp = &cz[g.face(2, 0, j, k + 1)];
  for (int i = 0; i < g.n[0]; ++i) out(i, xf[i] + xf[i + 1] + ym[i] + yp[i] + zm[i] + zp[i]);
}

// One row (j, k) of the 7-point stencil: index bases of its cells, x-faces and y-faces
// (z-faces share the cell index) and which neighbour rows exist.
struct StencilRow {
  int j, k;
  std::size_t cell, x_face, y_face;
  bool has_ym, has_yp, has_zm, has_zp;
};

// Calls body(row) for every row, z-planes in parallel.
template <class Body>
void for_each_row(const Grid& g, Body&& body) {
  const int nx = g.n[0], ny = g.n[1], nz = g.n[2];
  for_planes(g, [&](int k) {
    for (int j = 0; j < ny; ++j)
      body(StencilRow{j, k, std::size_t(nx) * (j + std::size_t(ny) * k),
                      std::size_t(nx + 1) * (j + std::size_t(ny) * k),
                      std::size_t(nx) * (j + std::size_t(ny + 1) * k), j > 0, j + 1 < ny, k > 0,
                      k + 1 < nz});
  });
}

// The dot product's sum over [m0, m1) split as TBB's deterministic reduction splits it (halves
// while longer than kGrain, left + right), on the calling thread.
double dot_tree(const Field& a, const Field& b, std::size_t m0, std::size_t m1) {
  if (m1 - m0 <= kGrain) {
    double acc = 0.0;
    for (std::size_t m = m0; m < m1; ++m) acc += a[m] * b[m];
    return acc;
  }
  const std::size_t mid = m0 + (m1 - m0) / 2;
  const double left = dot_tree(a, b, m0, mid);
  return left + dot_tree(a, b, mid, m1);
}

// Deterministic (thread-count independent) dot product; a short one on the calling thread, in
// the same order of sums (so the same bits).
double dot(const Field& a, const Field& b) {
  if (a.size() <= 4 * kGrain) return dot_tree(a, b, 0, a.size());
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
  const int nx = g.n[0];
  const std::size_t sz = std::size_t(nx) * g.n[1];
  const double* cx = s.coef[0].data();
  const double* cy = s.coef[1].data();
  const double* cz = s.coef[2].data();
  for_each_row(g, [&](const StencilRow& row) {
    for (int i = 0; i < nx; ++i) {
      const std::size_t c = row.cell + i;
      const double xc = x[c];
      // a neighbour outside the domain is 0 (Dirichlet outlet; walls have c_f = 0)
      double acc = cx[row.x_face + i] * (xc - (i > 0 ? x[c - 1] : 0.0));
      acc += cx[row.x_face + i + 1] * (xc - (i + 1 < nx ? x[c + 1] : 0.0));
      acc += cy[row.y_face + i] * (xc - (row.has_ym ? x[c - nx] : 0.0));
      acc += cy[row.y_face + nx + i] * (xc - (row.has_yp ? x[c + nx] : 0.0));
      acc += cz[c] * (xc - (row.has_zm ? x[c - sz] : 0.0));
      acc += cz[c + sz] * (xc - (row.has_zp ? x[c + sz] : 0.0));
      y[c] = acc;
    }
  });
}

// ---- multigrid -------------------------------------------------------------------------

struct MultigridLevel {
  Grid grid;                  // cell counts only
  std::array<Field, 3> coef;  // face coefficients (owned below the fine level)
  Field inv_diag, x, b, r;
  Eigen::LLT<Eigen::MatrixXd> coarsest;  // coarsest level only
};

namespace {

// Gauss–Seidel on one colour: x_P = (b_P + Σ c_f x_nb) / Σ c_f
void gs_colour(const Grid& g, const std::array<Field, 3>& coef, const Field& inv_diag,
               const Field& b, Field& x, int colour) {
  const int nx = g.n[0];
  const std::size_t sz = std::size_t(nx) * g.n[1];
  const double* cx = coef[0].data();
  const double* cy = coef[1].data();
  const double* cz = coef[2].data();
  for_each_row(g, [&](const StencilRow& row) {
    auto update = [&](int i, bool xm, bool xp, bool ym, bool yp, bool zm, bool zp) {
      const std::size_t c = row.cell + i;
      double acc = b[c];
      if (xm) acc += cx[row.x_face + i] * x[c - 1];
      if (xp) acc += cx[row.x_face + i + 1] * x[c + 1];
      if (ym) acc += cy[row.y_face + i] * x[c - nx];
      if (yp) acc += cy[row.y_face + nx + i] * x[c + nx];
      if (zm) acc += cz[c] * x[c - sz];
      if (zp) acc += cz[c + sz] * x[c + sz];
      x[c] = acc * inv_diag[c];
    };
    int i = (row.j + row.k + colour) & 1;
    if (row.has_ym && row.has_yp && row.has_zm && row.has_zp) {
      // an interior row: its inner cells have all six neighbours (no test per cell)
      if (i == 0) update(0, false, nx > 1, true, true, true, true), i += 2;
      for (; i + 1 < nx; i += 2) update(i, true, true, true, true, true, true);
      if (i < nx) update(i, true, false, true, true, true, true);
    } else {
      for (; i < nx; i += 2)
        update(i, i > 0, i + 1 < nx, row.has_ym, row.has_yp, row.has_zm, row.has_zp);
    }
  });
}

// The first colour-0 half sweep from x = 0 (every neighbour 0): x_P = b_P / Σ c_f; colour 1
// is left as it was.
void gs_colour_from_zero(const Grid& g, const Field& inv_diag, const Field& b, Field& x) {
  const int nx = g.n[0];
  for_each_row(g, [&](const StencilRow& row) {
    for (int i = (row.j + row.k) & 1; i < nx; i += 2) {
      const std::size_t c = row.cell + i;
      x[c] = b[c] * inv_diag[c];
    }
  });
}

// 1 / the diagonal per cell.
void inverse_diagonal(const PressureSystem& sys, Field& inv_diag) {
  const Grid& g = sys.grid;
  for_planes(g, [&](int k) {
    for (int j = 0; j < g.n[1]; ++j) {
      double* out = &inv_diag[g.cell(0, j, k)];
      row_diagonal(sys, j, k, [&](int i, double dg) { out[i] = dg > 0.0 ? 1.0 / dg : 1.0; });
    }
  });
}

constexpr std::size_t kCoarsestCells = 64;

}  // namespace

void PressureSolver::setup_multigrid(const PressureSystem& sys) {
  // level 0 borrows the fine system; coarse levels sum fine face coefficients
  const Grid* fine_grid = &sys.grid;
  const std::array<Field, 3>* fine_coef = &sys.coef;
  std::size_t l = 0;
  while (fine_grid->cell_count() > kCoarsestCells &&
         (fine_grid->n[0] > 1 || fine_grid->n[1] > 1 || fine_grid->n[2] > 1)) {
    if (levels_.size() <= l) levels_.push_back(std::make_unique<MultigridLevel>());
    MultigridLevel& lv = *levels_[l];
    Grid cg;
    for (int d = 0; d < 3; ++d) cg.n[d] = (fine_grid->n[d] + 1) / 2;
    cg.cell_size_m = 1.0;
    const bool fresh = lv.grid.n != cg.n;
    lv.grid = cg;
    if (fresh) {
      for (int d = 0; d < 3; ++d) lv.coef[d].assign(cg.face_count(d), 0.0);
      for (Field* f : {&lv.inv_diag, &lv.x, &lv.b, &lv.r}) f->assign(cg.cell_count(), 0.0);
    }
    for (int d = 0; d < 3; ++d) {
      // gathered per coarse face (z-planes in parallel): coarse face C along d is fine face 2C
      // (the last one the fine boundary face n_d), across d the fine faces 2C_e and 2C_e + 1;
      // summed in the fine faces' (k, j, i) order, as a scatter over the fine faces would
      const auto ffd = fine_grid->face_dims(d), cfd = cg.face_dims(d);
      const Field& fc = (*fine_coef)[d];
      Field& cc = lv.coef[d];
      // the fine index range [lo, hi] of coarse index C along e
      auto fine_range = [&](int e, int C, int& lo, int& hi) {
        if (e == d) {
          lo = hi = C == cg.n[d] ? fine_grid->n[d] : 2 * C;
        } else {
          lo = 2 * C;
          hi = std::min(2 * C + 1, ffd[e] - 1);
        }
      };
      for_planes_in(0, cfd[2], std::size_t(cfd[0]) * cfd[1], [&](int K) {
        for (int J = 0; J < cfd[1]; ++J) {
          // the (at most 4) fine face rows of coarse row (J, K), in (k, j) order
          const double* rows[4];
          int nr = 0, j0, j1, k0, k1;
          fine_range(1, J, j0, j1);
          fine_range(2, K, k0, k1);
          for (int k = k0; k <= k1; ++k)
            for (int j = j0; j <= j1; ++j) rows[nr++] = &fc[fine_grid->face(d, 0, j, k)];
          double* out = &cc[cg.face(d, 0, J, K)];
          for (int I = 0; I < cfd[0]; ++I) {
            int i0, i1;
            fine_range(0, I, i0, i1);
            double acc = 0.0;
            for (int r = 0; r < nr; ++r)
              for (int i = i0; i <= i1; ++i) acc += rows[r][i];
            out[I] = acc;
          }
        }
      });
    }
    inverse_diagonal(PressureSystem{lv.grid, lv.coef}, lv.inv_diag);
    fine_grid = &lv.grid;
    fine_coef = &lv.coef;
    ++l;
  }
  levels_.resize(l);
  // dense Cholesky on the coarsest level (the fine grid itself if it is tiny)
  if (!levels_.empty()) {
    MultigridLevel& lv = *levels_.back();
    const Grid& g = lv.grid;
    const int n = int(g.cell_count());
    Eigen::MatrixXd a = Eigen::MatrixXd::Zero(n, n);
    Field e(std::size_t(n), 0.0), col(std::size_t(n), 0.0);
    for (int m = 0; m < n; ++m) {
      e[std::size_t(m)] = 1.0;
      apply_pressure_operator(PressureSystem{g, lv.coef}, e, col);
      for (int q = 0; q < n; ++q) a(q, m) = col[std::size_t(q)];
      e[std::size_t(m)] = 0.0;
    }
    lv.coarsest.compute(a);
  }
}

namespace {

struct LevelView {
  const Grid* grid;
  const std::array<Field, 3>* coef;
  const Field* inv_diag;
  Field* b;
  Field* x;
  Field* r;
  const Eigen::LLT<Eigen::MatrixXd>* coarsest;  // set on the last level
};

constexpr int kSmoothingSweeps = 2;
static_assert(kSmoothingSweeps >= 1, "v_cycle_on's first sweep starts from x = 0");
// The coarse correction, scaled: the Galerkin operator of piecewise-constant 2 × 2 × 2
// aggregation is about twice as stiff as the coarse problem for smooth errors (a coarse face
// sums 4 fine faces at twice the distance), so the unscaled correction is about half of what
// smooth errors need. Scaled by ω < 2 the two-grid cycle stays a convergent, symmetric
// preconditioner (its coarse step has error propagation I − ωΠ, Π an A-orthogonal projection,
// eigenvalues 1 and 1 − ω). ω = 1.8 halves the CG iterations of the coupled quick scene
// (docs/gas-speed.md); PressureSolver::solve falls back to Jacobi should it lose definiteness.
constexpr double kCoarseCorrectionScale = 1.8;

void v_cycle_on(std::vector<LevelView>& lv, std::size_t l) {
  LevelView& v = lv[l];
  const Grid& g = *v.grid;
  if (v.coarsest) {
    Eigen::Map<const Eigen::VectorXd> b(v.b->data(), Eigen::Index(v.b->size()));
    Eigen::Map<Eigen::VectorXd> x(v.x->data(), Eigen::Index(v.x->size()));
    x = v.coarsest->solve(b);
    return;
  }
  // pre-smoothing from x = 0: the first colour-0 half sweep needs b alone (its neighbours are
  // colour 1, still 0), and colour 1 is then written from colour 0 before anything reads it, so
  // x is not filled with zeros first (the same values as sweeping a zeroed x)
  gs_colour_from_zero(g, *v.inv_diag, *v.b, *v.x);
  gs_colour(g, *v.coef, *v.inv_diag, *v.b, *v.x, 1);
  for (int s = 1; s < kSmoothingSweeps; ++s) {
    gs_colour(g, *v.coef, *v.inv_diag, *v.b, *v.x, 0);
    gs_colour(g, *v.coef, *v.inv_diag, *v.b, *v.x, 1);
  }
  apply_pressure_operator(PressureSystem{g, *v.coef}, *v.x, *v.r);
  // restriction: coarse right-hand side = Σ of the children's residuals
  LevelView& c = lv[l + 1];
  const Grid& cg = *c.grid;
  for_planes_in(0, cg.n[2], 8 * std::size_t(cg.n[0]) * cg.n[1], [&](int K) {
    for (int J = 0; J < cg.n[1]; ++J) {
      // the (at most 4) fine rows of coarse row (J, K), in (k, j) order
      std::size_t rows[4];
      int nr = 0;
      for (int k = 2 * K; k < std::min(2 * K + 2, g.n[2]); ++k)
        for (int j = 2 * J; j < std::min(2 * J + 2, g.n[1]); ++j) rows[nr++] = g.cell(0, j, k);
      double* out = &(*c.b)[cg.cell(0, J, K)];
      for (int I = 0; I < cg.n[0]; ++I) {
        const int i1 = std::min(2 * I + 2, g.n[0]);
        double acc = 0.0;
        for (int q = 0; q < nr; ++q)
          for (int i = 2 * I; i < i1; ++i) acc += (*v.b)[rows[q] + i] - (*v.r)[rows[q] + i];
        out[I] = acc;
      }
    }
  });
  v_cycle_on(lv, l + 1);
  // prolongation: piecewise constant, scaled by ω, on colour 0 only: the post-smoothing's first
  // half sweep (colour 1) overwrites colour 1 from its colour-0 neighbours without reading it
  for_planes(g, [&](int k) {
    for (int j = 0; j < g.n[1]; ++j) {
      double* x = &(*v.x)[g.cell(0, j, k)];
      const double* xc = &(*c.x)[cg.cell(0, j / 2, k / 2)];
      for (int i = (j + k) & 1; i < g.n[0]; i += 2) x[i] += kCoarseCorrectionScale * xc[i / 2];
    }
  });
  for (int s = 0; s < kSmoothingSweeps; ++s) {
    gs_colour(g, *v.coef, *v.inv_diag, *v.b, *v.x, 1);
    gs_colour(g, *v.coef, *v.inv_diag, *v.b, *v.x, 0);
  }
}

}  // namespace

PressureSolver::~PressureSolver() = default;
PressureSolver::PressureSolver(PressureSolver&&) noexcept = default;

PressureSolver::PressureSolver(PressureSolverKind kind, std::size_t cells) : kind_(kind) {
  if (kind_ != PressureSolverKind::EigenCg) {
    r_.assign(cells, 0.0);
    z_.assign(cells, 0.0);
    s_.assign(cells, 0.0);
    q_.assign(cells, 0.0);
    inv_diag_.assign(cells, 0.0);
  }
}

LinearSolveReport PressureSolver::solve(const PressureSystem& sys, const Field& rhs, Field& x,
                                        double rel_tol, int max_iterations, bool from_zero) {
  const Grid& g = sys.grid;
  const std::size_t n = g.cell_count();
  LinearSolveReport rep;
  if (from_zero) for_cells(n, [&](std::size_t m) { x[m] = 0.0; });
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
        row_diagonal(sys, j, k, [&](int i, double dg) {
          const int c = int(g.cell(i, j, k));
          t.emplace_back(c, c, dg);
          auto off = [&](bool has, int nb, double cf) {
            if (has && cf != 0.0) t.emplace_back(c, nb, -cf);
          };
          off(i > 0, c - 1, sys.coef[0][g.face(0, i, j, k)]);
          off(i + 1 < nx, c + 1, sys.coef[0][g.face(0, i + 1, j, k)]);
          off(j > 0, c - nx, sys.coef[1][g.face(1, i, j, k)]);
          off(j + 1 < ny, c + nx, sys.coef[1][g.face(1, i, j + 1, k)]);
          off(k > 0, c - nx * ny, sys.coef[2][g.face(2, i, j, k)]);
          off(k + 1 < nz, c + nx * ny, sys.coef[2][g.face(2, i, j, k + 1)]);
        });
    SpMat a{Eigen::Index(n), Eigen::Index(n)};
    a.setFromTriplets(t.begin(), t.end());
    Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper, Eigen::IncompleteCholesky<double>>
        cg;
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

  // CG, matrix-free; Jacobi or multigrid preconditioner
  if (from_zero) {
    for_cells(n, [&](std::size_t m) { r_[m] = rhs[m]; });  // A 0 = 0
  } else {
    apply_pressure_operator(sys, x, q_);
    for_cells(n, [&](std::size_t m) { r_[m] = rhs[m] - q_[m]; });
  }
  inverse_diagonal(sys, inv_diag_);
  std::vector<LevelView> views;
  if (kind_ == PressureSolverKind::MgPcg) {
    setup_multigrid(sys);
    if (!levels_.empty()) {
      views.push_back(LevelView{&g, &sys.coef, &inv_diag_, &r_, &z_, &q_, nullptr});
      for (auto& lv : levels_)
        views.push_back(
            LevelView{&lv->grid, &lv->coef, &lv->inv_diag, &lv->b, &lv->x, &lv->r, nullptr});
      views.back().coarsest = &levels_.back()->coarsest;
    }
  }
  auto precondition = [&]() {
    if (!views.empty()) {
      v_cycle_on(views, 0);
      return;
    }
    for_cells(n, [&](std::size_t m) { z_[m] = r_[m] * inv_diag_[m]; });
  };
  precondition();
  s_ = z_;
  double rz = dot(r_, z_);
  double r_norm = std::sqrt(dot(r_, r_));
  int it = 0;
  while (r_norm > rel_tol * b_norm && it < max_iterations) {
    apply_pressure_operator(sys, s_, q_);
    const double alpha = rz / dot(s_, q_);
    for_cells(n, [&](std::size_t m) {
      x[m] += alpha * s_[m];
      r_[m] -= alpha * q_[m];
    });
    precondition();
    double rz_new = dot(r_, z_);
    if (rz_new < 0.0 && !views.empty()) {
      // the cycle lost definiteness on this system (not seen): restart as Jacobi-PCG
      views.clear();
      precondition();
      rz_new = dot(r_, z_);
      rz = rz_new;
      std::fill(s_.begin(), s_.end(), 0.0);
    }
    const double beta = rz_new / rz;
    rz = rz_new;
    for_cells(n, [&](std::size_t m) { s_[m] = z_[m] + beta * s_[m]; });
    r_norm = std::sqrt(dot(r_, r_));
    ++it;
  }
  rep.iterations = it;
  rep.relative_residual = r_norm / b_norm;
  return rep;
}

}  // namespace fictio
