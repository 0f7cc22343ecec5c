#include "core/gas/simple.hpp"

#include <tbb/parallel_invoke.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/grid/plane_loop.hpp"

namespace fictio {

namespace {

using Index = std::array<int, 3>;

// Mean of a cell field over the (one or two) cells that share face f of direction d.
double face_mean(const Grid& g, int d, const Index& f, const Field& cells) {
  Index lo = f;
  --lo[d];
  const bool has_lo = f[d] > 0, has_hi = f[d] < g.n[d];
  const auto at = [&](const Index& c) { return cells[g.cell(c[0], c[1], c[2])]; };
  if (has_lo && has_hi) return 0.5 * (at(lo) + at(f));
  return has_lo ? at(lo) : at(f);
}

// One row of d-faces (fixed j, k; i = 0 … count − 1): its first face's index, the index of the
// cell at the row's face i = 0 (cell f, beside which lies cell f − e_d, cell_stride lower), and
// which of the two cells exist.
struct FaceRow {
  int d, j, k, count;
  std::size_t face, cell, cell_stride;
  int n_d;  // cells along d
  bool has_lo(int i) const { return (d == 0 ? i : d == 1 ? j : k) > 0; }
  bool has_hi(int i) const { return (d == 0 ? i : d == 1 ? j : k) < n_d; }
};

// Calls body(row) for every row of d-faces, z-planes of faces in parallel.
template <class Body>
void for_face_rows(const Grid& g, int d, Body&& body) {
  const auto fd = g.face_dims(d);
  const std::size_t cs[3] = {1, std::size_t(g.n[0]), std::size_t(g.n[0]) * g.n[1]};
  for_planes_in(0, fd[2], std::size_t(fd[0]) * fd[1], [&](int k) {
    for (int j = 0; j < fd[1]; ++j)
      body(FaceRow{d, j, k, fd[0], g.face(d, 0, j, k), cs[1] * j + cs[2] * k, cs[d], g.n[d]});
  });
}

// Momentum coefficients of one face control volume.
struct FaceEquation {
  double ap = 0.0;       // relaxed diagonal a_P/α
  double sum_anb = 0.0;  // Σ a_nb
  double rhs = 0.0;      // Σ a_nb u_nb + b
};

}  // namespace

GasSolver::GasSolver(const Grid& grid, const GasParameters& params)
    : grid_(grid), params_(params), pressure_solver_(params.pressure_solver, grid.cell_count()) {
  reference_flux_ = inflow_mass_flux();
  if (!(reference_flux_ > 0.0))  // no inflow at the start: residuals relative to 1 m/s
    reference_flux_ = params_.gas.density_kg_m3 * grid_.box_m()[0] * grid_.box_m()[1];
  const std::size_t nc = grid_.cell_count();
  state_.pressure_Pa.assign(nc, 0.0);
  state_.pressure_prev.assign(nc, 0.0);
  state_.pressure_correction.assign(nc, 0.0);
  state_.mass_imbalance.assign(nc, 0.0);
  for (int d = 0; d < 3; ++d) {
    state_.velocity[d].assign(grid_.face_count(d), 0.0);
    state_.velocity_prev[d].assign(grid_.face_count(d), 0.0);
    state_.coef[d].assign(grid_.face_count(d), 0.0);
    state_.void_fraction_face[d].assign(grid_.face_count(d), 1.0);
    state_.mass_flux[d].assign(grid_.face_count(d), 0.0);
    if (params_.transient) state_.velocity_old_step[d].assign(grid_.face_count(d), 0.0);
  }
  if (params_.transient) state_.void_fraction_old_step.assign(nc, 1.0);
}

double GasSolver::inflow_mass_flux() const {
  const Vec3 box = grid_.box_m();
  return params_.gas.density_kg_m3 * params_.superficial_velocity_m_s * box[0] * box[1];
}

void GasSolver::initialise(const Field& eps, const Field& beta) {
  const Grid& g = grid_;
  const double u0 = params_.superficial_velocity_m_s, h = g.cell_size_m;
  auto& w = state_.velocity[2];
  for (int k = 0; k <= g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) w[g.face(2, i, j, k)] = u0 / face_mean(g, 2, {i, j, k}, eps);
  for (int d = 0; d < 2; ++d) std::fill(state_.velocity[d].begin(), state_.velocity[d].end(), 0.0);
  // 1-D estimate: ε dp/dz = −β u per plane, integrated down from p = 0 at the outlet. The cells
  // of a plane are parallel channels under one gradient G: each passes ε² G / β of superficial
  // flow, so G = u0 / mean(ε²/β) (a plane with a drag-free cell has G = 0). A plane mean of β
  // instead would drive the gas around a sphere with its β_inside (runaway at 1e5 × Ergun).
  auto& p = state_.pressure_Pa;
  double p_above = 0.0;
  for (int k = g.n[2] - 1; k >= 0; --k) {
    double conductance = 0.0;  // Σ ε²/β over the plane
    bool free_channel = false;
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::size_t c = g.cell(i, j, k);
        if (beta[c] > 0.0)
          conductance += eps[c] * eps[c] / beta[c];
        else
          free_channel = true;
      }
    const double grad = free_channel ? 0.0 : u0 * double(g.n[0]) * g.n[1] / conductance;
    const double p_here = p_above + grad * (k == g.n[2] - 1 ? 0.5 * h : h);
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) p[g.cell(i, j, k)] = p_here;
    p_above = p_here;
  }
}

void GasSolver::set_fields(const std::array<Field, 3>& velocity, const Field& pressure_Pa) {
  for (int d = 0; d < 3; ++d)
    if (velocity[d].size() != grid_.face_count(d))
      throw std::invalid_argument("GasSolver::set_fields: velocity size does not match the grid");
  if (pressure_Pa.size() != grid_.cell_count())
    throw std::invalid_argument("GasSolver::set_fields: pressure size does not match the grid");
  state_.velocity = state_.velocity_prev = velocity;
  state_.pressure_Pa = state_.pressure_prev = pressure_Pa;
}

void GasSolver::restore_previous_iterate() {
  for (int d = 0; d < 3; ++d) state_.velocity[d] = state_.velocity_prev[d];
  state_.pressure_Pa = state_.pressure_prev;
}

void GasSolver::restore_time_step() {
  if (!params_.transient) return restore_previous_iterate();
  state_.velocity = state_.velocity_prev = state_.velocity_old_step;
  state_.pressure_Pa = state_.pressure_prev = state_.pressure_old_step;
}

void GasSolver::begin_time_step(const Field& eps) {
  if (!params_.transient) return;
  for (int d = 0; d < 3; ++d) state_.velocity_old_step[d] = state_.velocity[d];
  state_.void_fraction_old_step = eps;
  state_.pressure_old_step = state_.pressure_Pa;
}

Vec3 GasSolver::cell_velocity(int i, int j, int k) const {
  const auto& v = state_.velocity;
  const Grid& g = grid_;
  return {0.5 * (v[0][g.face(0, i, j, k)] + v[0][g.face(0, i + 1, j, k)]),
          0.5 * (v[1][g.face(1, i, j, k)] + v[1][g.face(1, i, j + 1, k)]),
          0.5 * (v[2][g.face(2, i, j, k)] + v[2][g.face(2, i, j, k + 1)])};
}

void GasSolver::momentum(int d, const Field& beta, const SolidVelocityField* solid) {
  const Grid& g = grid_;
  const GasParameters& pp = params_;
  const double rho = pp.gas.density_kg_m3, mu = pp.gas.viscosity_Pa_s;
  const double h = g.cell_size_m, area = g.face_area(), volume = g.cell_volume();
  const double diff = mu * area / h;  // D = μ A / h
  const double alpha = pp.velocity_relaxation;
  const auto fd = g.face_dims(d);
  auto& u = state_.velocity[d];
  const auto& uprev = state_.velocity_prev;
  const Field& p = state_.pressure_Pa;

  const auto& eps_face = state_.void_fraction_face;
  const auto& mass_flux = state_.mass_flux;
  const Field& eps_d = eps_face[d];
  const Field& flux_d = mass_flux[d];
  // strides of d-faces, e-faces and cells
  const std::size_t fs[3] = {1, std::size_t(fd[0]), std::size_t(fd[0]) * fd[1]};
  std::size_t es[3][3];
  for (int e = 0; e < 3; ++e) {
    const auto fe = g.face_dims(e);
    es[e][0] = 1, es[e][1] = std::size_t(fe[0]), es[e][2] = std::size_t(fe[0]) * fe[1];
  }
  const std::size_t cs[3] = {1, std::size_t(g.n[0]), std::size_t(g.n[0]) * g.n[1]};
  const bool no_slip = pp.walls == WallKind::NoSlip;
  const double relax_keep = (1.0 - alpha) / alpha;

  // The face's equation. Interior: every neighbour across d exists and the face is not an
  // outlet face, so the boundary tests drop out and a row of such faces vectorizes (the same
  // terms in the same order; with cv the constant 1, GCC fuses some multiply-adds otherwise).
  // The arrays' base pointers are loaded once. The lambda captures by value: it must name only
  // these pointers and scalars, never the vectors (a copy of u would turn Gauss–Seidel into
  // Jacobi).
  const double *const flux_dp = flux_d.data(), *const eps_dp = eps_d.data(), *const u_p = u.data();
  const double *const p_p = p.data(), *const beta_p = beta.data(), *const uprev_p = uprev[d].data();
  const double* const us_p = solid ? solid->u[d].data() : nullptr;
  const double* const eo_p = state_.void_fraction_old_step.data();
  const double* const uold_p = state_.velocity_old_step[d].data();
  const int across[2] = {d == 0 ? 1 : 0, d == 2 ? 1 : 2};  // the directions e ≠ d, in order
  const double* const flux_ep[2] = {mass_flux[across[0]].data(), mass_flux[across[1]].data()};
  const double m_step = pp.transient ? rho * volume / pp.dt_s : 0.0;  // ρ V / Δt
  const int nz = g.n[2];
  auto equation = [=]<bool Interior, bool Solid, bool Transient>(int i, int j, int k) {
    FaceEquation eq;
    const int f[3] = {i, j, k};
    const std::size_t fi = i + fs[1] * j + fs[2] * k;
    const bool outlet = !Interior && (d == 2 && k == nz);
    const double cv = outlet ? 0.5 : 1.0;  // the outlet face owns half a cell
    const double eps_p = eps_dp[fi];
    const std::size_t cell_hi = i + cs[1] * j + cs[2] * k;  // cell f (not valid on the outlet)
    const std::size_t cell_lo = cell_hi - cs[d];            // cell f − e_d
    double ap = 0.0, b = 0.0, sum_anb = 0.0;
    // along d: neighbours are faces of the same direction, one cell away
    {
      const std::size_t fm = fi - fs[d];
      const double f_in = 0.5 * (flux_dp[fm] + flux_dp[fi]);  // through the CV face at f − e_d
      ap += std::max(-f_in, 0.0) + diff * eps_p;
      const double a_m = std::max(f_in, 0.0) + diff * eps_dp[fm];
      sum_anb += a_m;
      b += a_m * u_p[fm];
      if (!outlet) {
        const std::size_t fp = fi + fs[d];
        const double f_out = 0.5 * (flux_dp[fi] + flux_dp[fp]);
        ap += std::max(f_out, 0.0) + diff * eps_p;
        const double a_p = std::max(-f_out, 0.0) + diff * eps_dp[fp];
        sum_anb += a_p;
        b += a_p * u_p[fp];
      } else {
        ap += std::max(flux_dp[fi], 0.0);  // zero-gradient outflow carries u_P out
      }
    }
    // across: neighbours are faces of direction d displaced along e ≠ d
    const double dcoef = diff * cv;
    for (int q = 0; q < 2; ++q) {
      const int e = across[q];
      const double* const flux_e = flux_ep[q];
      const std::size_t ef = i + es[e][1] * j + es[e][2] * k;  // e-face with f's indices
      const std::size_t ef_lo = ef - es[e][d];                 // ... of cell f − e_d
      for (int side = -1; side <= 1; side += 2) {
        // flux through this CV side: mean of the e-fluxes of the two cells sharing face f
        const std::size_t shift = side > 0 ? es[e][e] : 0;
        const double f_side = outlet ? 0.5 * flux_e[ef_lo + shift]
                                     : 0.5 * (flux_e[ef_lo + shift] + flux_e[ef + shift]);
        const double f_out = side > 0 ? f_side : -f_side;  // outward
        const int nb_index = f[e] + side;
        if (Interior || (nb_index >= 0 && nb_index < fd[e])) {
          const std::size_t nb = side > 0 ? fi + fs[e] : fi - fs[e];
          ap += std::max(f_out, 0.0) + dcoef * eps_p;
          const double a_nb = std::max(-f_out, 0.0) + dcoef * eps_dp[nb];
          sum_anb += a_nb;
          b += a_nb * u_p[nb];
        } else if (e == 2 && side < 0) {
          ap += 2.0 * dcoef * eps_p;  // inlet: tangential velocity 0, inflow carries none
        } else if (e == 2 && side > 0) {
          ap += std::max(f_out, 0.0);  // outlet: zero gradient
        } else if (no_slip) {
          ap += 2.0 * dcoef * eps_p;  // ghost value −u_P
        }
      }
    }
    // pressure [−ε ∇p], drag [β (U − u)] implicit, time derivative
    const double p_hi = outlet ? 0.0 : p_p[cell_hi];
    b += eps_p * area * (p_p[cell_lo] - p_hi);
    const double beta_f = outlet ? beta_p[cell_lo] : 0.5 * (beta_p[cell_lo] + beta_p[cell_hi]);
    ap += beta_f * volume * cv;
    if constexpr (Solid) {  // Σ_c ½V β_c U_c over the cells sharing the face: the solids'
                            // share is its negative
      b += volume * cv *
           (outlet ? beta_p[cell_lo] * us_p[cell_lo]
                   : 0.5 * (beta_p[cell_lo] * us_p[cell_lo] + beta_p[cell_hi] * us_p[cell_hi]));
    }
    if constexpr (Transient) {
      const double m = m_step * cv;
      ap += m * eps_p;
      b += m * (outlet ? eo_p[cell_lo] : 0.5 * (eo_p[cell_lo] + eo_p[cell_hi])) * uold_p[fi];
    }
    // under-relaxation
    eq.ap = ap / alpha;
    eq.rhs = b + relax_keep * ap * uprev_p[fi];
    eq.sum_anb = sum_anb;
    return eq;
  };
  // the sweep with the solid and transient terms chosen once
  auto sweeps = [&]<bool Solid, bool Transient>() {
    // faces solved: interior ones, plus the outlet faces for w
    const int first = 1, last = (d == 2) ? fd[d] - 1 : fd[d] - 2;
    int lo[3] = {0, 0, 0}, hi[3] = {fd[0] - 1, fd[1] - 1, fd[2] - 1};
    lo[d] = first, hi[d] = last;
    // a row's interior faces along x: [i0, i1] (all of them when d = 0)
    const int i0 = d == 0 ? lo[0] : 1, i1 = d == 0 ? hi[0] : fd[0] - 2;
    for (int sweep = 0; sweep < pp.momentum_sweeps; ++sweep) {
      const bool final_sweep = (sweep + 1 == pp.momentum_sweeps);
      for (int colour = 0; colour < 2; ++colour) {
        for_planes_in(lo[2], hi[2] + 1, std::size_t(fd[0]) * fd[1], [&](int k) {
          std::vector<FaceEquation> row_eq(std::size_t(std::max(i1 - i0 + 2, 0) / 2));
          for (int j = lo[1]; j <= hi[1]; ++j) {
            const int i_first = lo[0] + ((lo[0] + j + k + colour) & 1);  // this colour's first
            // whether this row's faces have their neighbours across d along y and z (the outlet
            // plane never); if so, this colour's interior faces ic, ic + 2, … ≤ i1 are formed
            // first, in one loop (it reads only the other colour, which no task writes now)
            const bool row_inner = i1 >= i0 && (d == 1 || (j >= 1 && j + 2 <= fd[1])) &&
                                   (d == 2 ? k < nz : (k >= 1 && k + 2 <= fd[2]));
            const int ic = i0 + ((i0 ^ i_first) & 1);
            if (row_inner) {
              FaceEquation* const out = row_eq.data();
              const int nq = i1 >= ic ? (i1 - ic) / 2 + 1 : 0;
#pragma GCC ivdep
              for (int q = 0; q < nq; ++q)
                out[q] = equation.template operator()<true, Solid, Transient>(ic + 2 * q, j, k);
            }
            for (int i = i_first; i <= hi[0]; i += 2) {
              const FaceEquation eq =
                  row_inner && i >= ic && i <= i1
                      ? row_eq[std::size_t(i - ic) / 2]
                      : equation.template operator()<false, Solid, Transient>(i, j, k);
              const std::size_t fi = i + fs[1] * j + fs[2] * k;
              u[fi] = eq.rhs / eq.ap;
              if (final_sweep) {
                // SIMPLEC: d_f = ε_f A / (a_P/α − Σ a_nb); stored as the pressure
                // equation's c_f = ρ ε_f A d_f (faces not solved keep c_f = 0)
                const double denom = std::max(eq.ap - eq.sum_anb, 0.05 * eq.ap);
                state_.coef[d][fi] = rho * eps_d[fi] * area * (eps_d[fi] * area / denom);
              }
            }
          }
        });
      }
    }
  };
  if (solid)
    pp.transient ? sweeps.template operator()<true, true>()
                 : sweeps.template operator()<true, false>();
  else
    pp.transient ? sweeps.template operator()<false, true>()
                 : sweeps.template operator()<false, false>();
}

void GasSolver::mass_imbalance(const Field& eps, Field& out) const {
  const Grid& g = grid_;
  const double rho_area = params_.gas.density_kg_m3 * g.face_area();
  const auto& v = state_.velocity;
  const auto& ef = state_.void_fraction_face;
  for_planes(g, [&](int k) {
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::size_t x0 = g.face(0, i, j, k), y0 = g.face(1, i, j, k), z0 = g.face(2, i, j, k);
        const std::size_t x1 = x0 + 1, y1 = y0 + g.n[0], z1 = z0 + std::size_t(g.n[0]) * g.n[1];
        double m = ef[0][x1] * v[0][x1] - ef[0][x0] * v[0][x0] + ef[1][y1] * v[1][y1] -
                   ef[1][y0] * v[1][y0] + ef[2][z1] * v[2][z1] - ef[2][z0] * v[2][z0];
        m *= rho_area;
        const std::size_t c = g.cell(i, j, k);
        if (params_.transient)
          m += params_.gas.density_kg_m3 * g.cell_volume() *
               (eps[c] - state_.void_fraction_old_step[c]) / params_.dt_s;
        out[c] = m;
      }
  });
}

double GasSolver::continuity_residual(const Field& eps) const {
  Field m(grid_.cell_count());
  mass_imbalance(eps, m);
  double s = 0.0;
  for (double x : m) s += std::abs(x);
  return s / reference_flux_;
}

void GasSolver::update_face_fields(const Field& eps) {
  const Grid& g = grid_;
  const double rho_area = params_.gas.density_kg_m3 * g.face_area();
  for (int d = 0; d < 3; ++d) {
    Field& ef = state_.void_fraction_face[d];
    Field& flux = state_.mass_flux[d];
    const Field& u = state_.velocity_prev[d];
    for_face_rows(g, d, [&](const FaceRow& row) {
      for (int i = 0; i < row.count; ++i) {
        const std::size_t fi = row.face + i, hi = row.cell + i;
        const bool has_lo = row.has_lo(i), has_hi = row.has_hi(i);
        // face_mean(): the mean of the cells sharing the face
        const double e = has_lo && has_hi ? 0.5 * (eps[hi - row.cell_stride] + eps[hi])
                                          : (has_lo ? eps[hi - row.cell_stride] : eps[hi]);
        ef[fi] = e;
        flux[fi] = rho_area * e * u[fi];
      }
    });
  }
}

GasIteration GasSolver::iterate(const Field& eps, const Field& beta,
                                const SolidVelocityField* solid) {
  const Grid& g = grid_;
  GasIteration rep;
  // inflow boundary: superficial u0, interstitial u0/ε
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i)
      state_.velocity[2][g.face(2, i, j, 0)] =
          params_.superficial_velocity_m_s / eps[g.cell(i, j, 0)];
  for (int d = 0; d < 3; ++d) state_.velocity_prev[d] = state_.velocity[d];
  state_.pressure_prev = state_.pressure_Pa;
  update_face_fields(eps);

  // the three components side by side: each reads the previous iterate and writes only its own
  // velocity and coefficients, so the result is the same, bit for bit, as one after another
  tbb::parallel_invoke([&] { momentum(0, beta, solid); }, [&] { momentum(1, beta, solid); },
                       [&] { momentum(2, beta, solid); });

  // continuity of the predicted velocities
  mass_imbalance(eps, state_.mass_imbalance);
  double sum = 0.0;
  for (double x : state_.mass_imbalance) sum += std::abs(x);
  rep.mass_residual = sum / reference_flux_;

  // the pressure equation's c_f = ρ ε_f A d_f: written by momentum(), 0 on walls and the inlet
  const double rho = params_.gas.density_kg_m3, area = g.face_area();
  // A p' = −ṁ, solved in place of ṁ (negated) to save a cell field
  Field& rhs = state_.mass_imbalance;
  for (double& m : rhs) m = -m;
  const LinearSolveReport lin =
      pressure_solver_.solve(PressureSystem{g, state_.coef}, rhs, state_.pressure_correction,
                             params_.pressure_rel_tol, params_.pressure_max_iterations, true);
  for (double& m : rhs) m = -m;
  rep.pressure_iterations = lin.iterations;

  // velocity and pressure correction: u_f += d_f (p'_lo − p'_hi), d_f = c_f / (ρ ε_f A)
  const Field& pc = state_.pressure_correction;
  for (int d = 0; d < 3; ++d) {
    const Field& c = state_.coef[d];
    const Field& ef = state_.void_fraction_face[d];
    Field& u = state_.velocity[d];
    for_face_rows(g, d, [&](const FaceRow& row) {
      for (int i = 0; i < row.count; ++i) {
        const std::size_t fi = row.face + i;
        if (c[fi] == 0.0) continue;  // a solved face: it has a cell below it along d
        const std::size_t hi = row.cell + i;
        const double p_hi = row.has_hi(i) ? pc[hi] : 0.0;
        u[fi] += c[fi] / (rho * ef[fi] * area) * (pc[hi - row.cell_stride] - p_hi);
      }
    });
  }
  const double ap = params_.pressure_relaxation;
  auto& p = state_.pressure_Pa;
  for_cells(p.size(), [&](std::size_t m) { p[m] += ap * pc[m]; });
  return rep;
}

void GasSolver::restore(GasState s, double reference_mass_flux, double superficial_velocity_m_s) {
  const std::size_t nc = grid_.cell_count();
  auto fits = [](const Field& f, std::size_t n) { return f.empty() || f.size() == n; };
  bool ok = fits(s.pressure_Pa, nc) && fits(s.void_fraction_old_step, nc) &&
            fits(s.pressure_old_step, nc) && fits(s.pressure_prev, nc) &&
            fits(s.pressure_correction, nc) && fits(s.mass_imbalance, nc) &&
            s.pressure_Pa.size() == nc;
  for (int d = 0; d < 3; ++d) {
    const std::size_t nf = grid_.face_count(d);
    ok = ok && s.velocity[d].size() == nf && fits(s.velocity_prev[d], nf) &&
         fits(s.velocity_old_step[d], nf) && fits(s.coef[d], nf) &&
         fits(s.void_fraction_face[d], nf) && fits(s.mass_flux[d], nf);
  }
  if (!ok) throw std::invalid_argument("gas state: a field's size is not the grid's");
  state_ = std::move(s);
  reference_flux_ = reference_mass_flux;
  params_.superficial_velocity_m_s = superficial_velocity_m_s;
}

}  // namespace fictio
