// Gas solver (SIMPLEC on a MAC grid) against Ergun, continuity, and the β_inside stability series.
#include <doctest/doctest.h>
#include <tbb/global_control.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <string>
#include <thread>
#include <vector>

#include "core/gas/pressure_solver.hpp"
#include "core/grid/plane_loop.hpp"
#include "core/step/simulation.hpp"
#include "io/scene.hpp"
#include "tests/relative.hpp"

using namespace fictio;
using fictio::test::relative;

namespace {
const std::string kCase = std::string(FICTIO_SOURCE_DIR) + "/cases/fixed_sphere_ideal.toml";

RunResult run_case(std::vector<std::string> sets) {
  sets.push_back("output.fields=false");
  const io::Scene scene = io::load_scene(kCase, sets);
  Simulation sim(scene.config);
  return sim.run();
}

// Ergun [Eq. 30] for a bed of void ε, written out independently of the solver.
double ergun_dpdz(double u0, double eps, double d, double rho = 1.205, double mu = 1.81e-5) {
  return 150.0 * mu * (1 - eps) * (1 - eps) * u0 / (eps * eps * eps * d * d) +
         1.75 * rho * (1 - eps) * u0 * u0 / (eps * eps * eps * d);
}
}  // namespace

TEST_CASE("physics: bed without sphere, pressure drop per length equals Ergun within 1%") {
  // Re_s = u0 d_s / ν with d_s = 40 mm: 10 and 3000 (docs/model.md §8.2: u0 = 3.76e-3, 1.13 m/s).
  // Started with the gas at rest and p = 0, not from the 1-D Ergun estimate (which is the answer).
  for (double u0 : {3.76e-3, 1.127}) {
    CAPTURE(u0);
    const RunResult r =
        run_case({"sphere.enabled=false", "grid.box=[0.05, 0.05, 0.2]", "grid.cell_size=0.01",
                  "run.initial_state=\"rest\"", "gas.superficial_velocity=" + std::to_string(u0)});
    CHECK(r.converged);
    CHECK(r.trouble.empty());
    const double ref = ergun_dpdz(u0, 0.4, 2e-3);
    CHECK(r.bed_dpdz_Pa_m == relative(ref, 0.01));
  }
}

TEST_CASE(
    "physics: ideal bed without sphere, uniform beta and the Ergun gradient down to the inlet "
    "layer") {
  // plug flow u0/ε through a uniform bed: β is the same in every cell, the bottom layer included
  // (to 1e-4: the run converges to a continuity residual of 1e-5), and the pressure falls at the
  // Ergun rate between the two bottom planes as everywhere (1 %)
  const io::Scene scene =
      io::load_scene(kCase, {"sphere.enabled=false", "grid.box=[0.05, 0.05, 0.2]",
                             "grid.cell_size=0.01", "output.fields=false"});
  Simulation sim(scene.config);
  const RunResult r = sim.run();
  REQUIRE(r.converged);
  const Field& beta = sim.beta();
  const double b0 = beta[0];
  for (double b : beta) CHECK(b == relative(b0, 1e-4));
  const Grid& g = scene.config.grid;
  auto plane = [&](int k) {
    double s = 0.0;
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) s += sim.gas().state().pressure_Pa[g.cell(i, j, k)];
    return s / (g.n[0] * g.n[1]);
  };
  CHECK((plane(0) - plane(1)) / g.cell_size_m == relative(ergun_dpdz(1.127, 0.4, 2e-3), 0.01));
}

TEST_CASE("physics: converged fixed-sphere field satisfies continuity") {
  // Stated tolerance: Σ|ṁ_P| / ṁ_in < 1e-5 (the scene's run.tolerance) after convergence.
  const RunResult r = run_case(
      {"grid.box=[0.1, 0.1, 0.3]", "grid.cell_size=0.01", "sphere.position=[0.05, 0.05, 0.1]"});
  CHECK(r.converged);
  CHECK(r.continuity_residual < 1e-5);
  REQUIRE(r.spheres.size() == 1);
  CHECK(r.spheres[0].fluid_force_N[2] > 0.0);  // drag along the flow
  // symmetric set-up: no side force beyond round-off
  CHECK(std::abs(r.spheres[0].fluid_force_N[0]) < 1e-6 * r.spheres[0].fluid_force_N[2]);
  // ... and no torque: |T| ≪ F R
  for (int d = 0; d < 3; ++d)
    CHECK(std::abs(r.spheres[0].fluid_torque_Nm[d]) < 1e-6 * r.spheres[0].fluid_force_N[2] * 0.02);
}

TEST_CASE(
    "stability: beta_inside_factor 10..1e5, max u_z inside falls monotonically, runs stay finite") {
  // docs/model.md §8.1 conditions on the ideal bed (bed 0.15 m deep, sphere at z = 0.075 m,
  // d_fic = d_p/3), d_s/Δx = 4 and a 0.3 m tall box to keep the test short.
  double previous_uz = 1e30, previous_force = 0.0;
  for (const char* factor : {"10", "100", "1000", "10000", "100000"}) {
    CAPTURE(factor);
    const RunResult r =
        run_case({"grid.box=[0.15, 0.15, 0.3]", "grid.cell_size=0.01", "bed.height=0.15",
                  "sphere.position=[0.075, 0.075, 0.075]", "fpm.d_fic_over_dp=0.3333333333",
                  std::string("fpm.beta_inside_factor=") + factor});
    CHECK(r.trouble.empty());
    CHECK(r.converged);
    const double uz = r.spheres[0].max_uz_inside_over_u0, fz = r.spheres[0].fluid_force_N[2];
    CHECK(std::isfinite(uz));
    CHECK(std::isfinite(fz));
    CHECK(uz < previous_uz);
    CHECK(fz > previous_force);  // drag rises towards a limit as the sphere closes
    previous_uz = uz;
    previous_force = fz;
  }
  CHECK(previous_uz < 1e-3);  // at 10⁵ the gas barely enters the sphere
}

TEST_CASE("physics: transient mode reaches the steady Ergun gradient") {
  // Implicit Euler: started with the gas at rest and p = 0, 20 steps at Δt = 1e-3 s settle.
  const RunResult r = run_case({"sphere.enabled=false", "grid.box=[0.05, 0.05, 0.2]",
                                "grid.cell_size=0.01", "gas.mode=\"transient\"", "run.dt=1e-3",
                                "run.end_time=0.02", "run.initial_state=\"rest\""});
  CHECK(r.trouble.empty());
  CHECK(r.steps == 20);
  CHECK(r.simulated_time_s == relative(0.02, 1e-12));
  CHECK(r.bed_dpdz_Pa_m == relative(ergun_dpdz(1.127, 0.4, 2e-3), 0.01));
}

TEST_CASE("unit: pressure solvers agree") {
  // The same fixed-sphere case with the three pressure-correction backends.
  std::vector<double> forces;
  for (const char* solver : {"mg-pcg", "pcg", "eigen-cg"}) {
    const RunResult r = run_case({"grid.box=[0.1, 0.1, 0.3]", "grid.cell_size=0.01",
                                  "sphere.position=[0.05, 0.05, 0.1]",
                                  std::string("gas.pressure_solver=") + solver});
    CHECK(r.converged);
    forces.push_back(r.spheres[0].fluid_force_N[2]);
  }
  // converged to run.force_tolerance = 1e-3: answers agree to that
  CHECK(forces[1] == relative(forces[0], 2e-3));
  CHECK(forces[2] == relative(forces[0], 2e-3));
}

TEST_CASE("stability: NaN and runaway velocity are reported with where and why") {
  Grid g;
  g.n = {4, 3, 5};
  g.cell_size_m = 0.01;
  GasParameters params;
  GasSolver solver(g, params);
  GasState st = solver.state();
  CHECK(numerical_trouble(g, st, 100.0, 7).empty());
  st.velocity[1][g.face(1, 2, 3, 4)] = std::nan("");
  const std::string nan = numerical_trouble(g, st, 100.0, 7);
  CHECK(nan.find("iteration 7") != std::string::npos);
  CHECK(nan.find("component y") != std::string::npos);
  CHECK(nan.find("face (2, 3, 4)") != std::string::npos);
  CHECK(nan.find("Not a number") != std::string::npos);
  st.velocity[1][g.face(1, 2, 3, 4)] = 0.0;
  st.velocity[2][g.face(2, 0, 0, 5)] = 1e4;
  CHECK(numerical_trouble(g, st, 100.0, 8).find("Runaway velocity") != std::string::npos);
  st.velocity[2][g.face(2, 0, 0, 5)] = 0.0;
  st.pressure_Pa[3] = std::numeric_limits<double>::infinity();
  CHECK(numerical_trouble(g, st, 100.0, 9).find("pressure is not a number in cell 3") !=
        std::string::npos);
}

TEST_CASE("physics: no-slip square duct, laminar pressure gradient converges to Shah-London") {
  // Fully developed laminar flow in a square duct: f_D Re = 56.91 (Shah & London 1978), i.e.
  // dp/dz = 28.45 μ U / D_h². No bed, four no-slip walls, Re = ρ U D_h / μ ≈ 1.
  // Second-order central diffusion: the error must fall ~4× from 8 to 16 cells across, and the
  // Richardson extrapolation must land within 0.5% of the analytic value.
  const double side = 0.016, u = 1e-3, mu = 1.81e-5;
  const double analytic = 56.91 / 2.0 * mu * u / (side * side);
  std::vector<double> grad;
  for (const char* h : {"0.002", "0.001"}) {
    const RunResult r =
        run_case({"sphere.enabled=false", "bed.kind=none", "gas.walls=no-slip",
                  "grid.box=[0.016, 0.016, 0.12]", std::string("grid.cell_size=") + h,
                  "gas.superficial_velocity=1e-3", "run.max_iterations=5000"});
    CHECK(r.converged);
    grad.push_back(r.bed_dpdz_Pa_m);
  }
  const double e8 = std::abs(grad[0] - analytic), e16 = std::abs(grad[1] - analytic);
  CAPTURE(grad[0]);
  CAPTURE(grad[1]);
  CHECK(e16 < e8 / 3.0);
  CHECK(e16 / analytic < 0.02);
  const double extrapolated = grad[1] + (grad[1] - grad[0]) / 3.0;
  CHECK(extrapolated == relative(analytic, 0.005));
}

namespace {
// Amplitude after `steps` implicit-Euler steps of Δt of a horizontal vortex decaying in a uniform
// bed (ε, β constant), measured in the middle z layers; the initial amplitude is 1e-3 m/s.
double vortex_amplitude_ratio(int steps, double dt) {
  Grid g;
  g.n = {16, 16, 8};
  g.cell_size_m = 0.005;
  GasParameters params;
  params.transient = true;
  params.dt_s = dt;
  params.superficial_velocity_m_s = 0.01;
  params.velocity_relaxation = 0.9;
  GasSolver solver(g, params);
  const double eps0 = 0.4, beta0 = 600.0, a0 = 1e-3, L = g.n[0] * g.cell_size_m;
  const Field eps(g.cell_count(), eps0), beta(g.cell_count(), beta0);
  // ψ = a0 (L/π) sin(πx/L) sin(πy/L): u = ∂ψ/∂y, v = −∂ψ/∂x (discretely
  // divergence-free on the MAC grid, and a slip-wall eigenmode of the Laplacian); w = u0/ε
  // through the bed
  std::array<Field, 3> vel;
  for (int d = 0; d < 3; ++d) vel[d].assign(g.face_count(d), 0.0);
  const double h = g.cell_size_m, pi = 3.14159265358979323846;
  auto mode_u = [&](int i, int j) {
    return std::sin(pi * i * h / L) * std::cos(pi * (j + 0.5) * h / L);
  };
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j <= g.n[1]; ++j)
      for (int i = 0; i <= g.n[0]; ++i) {
        if (j < g.n[1]) vel[0][g.face(0, i, j, k)] = a0 * mode_u(i, j);
        if (i < g.n[0])
          vel[1][g.face(1, i, j, k)] =
              -a0 * std::cos(pi * (i + 0.5) * h / L) * std::sin(pi * j * h / L);
      }
  for (int k = 0; k <= g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i)
        vel[2][g.face(2, i, j, k)] = params.superficial_velocity_m_s / eps0;
  solver.set_fields(vel, Field(g.cell_count(), 0.0));  // p = 0: not the answer
  for (int n = 0; n < steps; ++n) {
    solver.begin_time_step(eps);
    for (int it = 0; it < 20; ++it) solver.iterate(eps, beta, nullptr);
  }
  // least-squares projection of u onto the mode over layers 2..5 (away from the inlet)
  double num = 0.0, den = 0.0;
  const auto& u = solver.state().velocity[0];
  for (int k = 2; k < 6; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i <= g.n[0]; ++i) {
        num += u[g.face(0, i, j, k)] * mode_u(i, j);
        den += mode_u(i, j) * mode_u(i, j);
      }
  return num / den / a0;
}
}  // namespace

TEST_CASE(
    "physics: transient vortex decays under drag as implicit Euler predicts, first order in dt") {
  // Linearised momentum in a uniform bed: ρ ε ∂u/∂t = μ ε ∇²u − β u [Eqs. 2, 7, 9],
  // so a divergence-free horizontal mode decays as exp(−λt), λ = β/(ρε) + ν k² with the
  // discrete slip-wall eigenvalue k² = 2 · (4/h²) sin²(πh/2L). Implicit Euler gives
  // (1 + λΔt)^−n exactly (to the outer-iteration and convection residue: measured 2e-6
  // relative); its error against exp(−λT) halves with Δt (order 1). Reference: the analytic
  // decay; tolerances: 1e-4 relative on the discrete product, order 1 ± 0.1.
  const double rho = 1.205, mu = 1.81e-5, eps0 = 0.4, beta0 = 600.0, h = 0.005, L = 0.08;
  const double pi = 3.14159265358979323846, s = std::sin(pi * h / (2 * L));
  const double lambda = beta0 / (rho * eps0) + mu / rho * 8.0 / (h * h) * s * s;
  const double T = 2e-3;
  std::vector<double> errors;
  for (int n : {10, 20, 40}) {
    CAPTURE(n);
    const double dt = T / n;
    const double measured = vortex_amplitude_ratio(n, dt);
    const double euler = std::pow(1.0 + lambda * dt, -n), exact = std::exp(-lambda * T);
    MESSAGE("n = " << n << ": amplitude " << measured << ", implicit Euler " << euler << ", exact "
                   << exact);
    CHECK(measured == relative(euler, 1e-4));
    errors.push_back(std::abs(measured - exact));
  }
  for (std::size_t i = 1; i < errors.size(); ++i) {
    const double order = std::log2(errors[i - 1] / errors[i]);
    CAPTURE(order);
    CHECK(order == relative(1.0, 0.1));
  }
}

namespace {
// A 9 × 7 × 20 pressure system: c_f = 1 (± 10 % by position) in the gas, 1e-4 across faces
// touching a block of cells (a sphere's α_s = 1 cells); walls and the inlet 0, the outlet
// coupled to p' = 0: SPD. And a right-hand side without symmetry.
struct TestPressureSystem {
  Grid grid;
  std::array<Field, 3> coef;
  Field rhs;
};
TestPressureSystem pressure_system_with_block() {
  TestPressureSystem t;
  Grid& g = t.grid;
  g.n = {9, 7, 20};
  g.cell_size_m = 0.01;
  auto in_block = [](int i, int j, int k) {
    return i >= 3 && i <= 5 && j >= 2 && j <= 4 && k >= 6 && k <= 9;
  };
  for (int d = 0; d < 3; ++d) {
    const auto fd = g.face_dims(d);
    t.coef[d].assign(g.face_count(d), 0.0);
    for (int k = 0; k < fd[2]; ++k)
      for (int j = 0; j < fd[1]; ++j)
        for (int i = 0; i < fd[0]; ++i) {
          const int f[3] = {i, j, k};
          if (f[d] == 0 || (d < 2 && f[d] == g.n[d])) continue;  // walls, inlet
          int lo[3] = {i, j, k};
          --lo[d];
          const bool block = in_block(lo[0], lo[1], lo[2]) || in_block(i, j, k);
          t.coef[d][g.face(d, i, j, k)] =
              (block ? 1e-4 : 1.0) * (1.0 + 0.1 * ((i + 2 * j + k) % 3));
        }
  }
  t.rhs.resize(g.cell_count());
  for (std::size_t c = 0; c < t.rhs.size(); ++c) t.rhs[c] = std::sin(0.37 * double(c)) + 0.2;
  return t;
}
}  // namespace

TEST_CASE("unit: multigrid-preconditioned CG solves a pressure system with 1e4 jumps") {
  // the system of pressure_system_with_block. The scaled coarse correction (1.8) must keep the
  // V-cycle a usable preconditioner: convergence to 1e-10, and far faster than Jacobi.
  const TestPressureSystem t = pressure_system_with_block();
  const Grid& g = t.grid;
  const PressureSystem sys{g, t.coef};
  const Field& b = t.rhs;
  int iterations[2];
  PressureSolverKind kinds[2] = {PressureSolverKind::MgPcg, PressureSolverKind::Pcg};
  for (int s = 0; s < 2; ++s) {
    PressureSolver solver(kinds[s], g.cell_count());
    Field x(g.cell_count(), 0.0), ax(g.cell_count());
    const LinearSolveReport rep = solver.solve(sys, b, x, 1e-10, 5000);
    iterations[s] = rep.iterations;
    apply_pressure_operator(sys, x, ax);
    double rr = 0.0, bb = 0.0;
    for (std::size_t c = 0; c < b.size(); ++c)
      rr += (b[c] - ax[c]) * (b[c] - ax[c]), bb += b[c] * b[c];
    CHECK(std::sqrt(rr / bb) < 1e-9);
  }
  // 10 against Jacobi's 108 (2026-12-24), so the bound is 108 / 7 = 15; the V-cycle's smoothing
  // alone, its coarse correction lost, takes 31
  CHECK(iterations[0] <= iterations[1] / 7);
}

TEST_CASE("unit: a pressure solve from zero equals one started from a zeroed guess, bit for bit") {
  // solve(…, from_zero): x is zeroed by the solver and the first residual is b itself (no
  // operator pass); the same iterates as a solve handed a guess of 0, for all three solvers
  const TestPressureSystem t = pressure_system_with_block();
  const Grid& g = t.grid;
  const PressureSystem sys{g, t.coef};
  const Field& b = t.rhs;
  for (const PressureSolverKind kind :
       {PressureSolverKind::MgPcg, PressureSolverKind::Pcg, PressureSolverKind::EigenCg}) {
    CAPTURE(int(kind));
    PressureSolver a(kind, g.cell_count()), z(kind, g.cell_count());
    Field xa(g.cell_count(), 0.0), xz(g.cell_count());
    for (std::size_t c = 0; c < xz.size(); ++c) xz[c] = 1e3 * std::cos(double(c));  // garbage
    const LinearSolveReport ra = a.solve(sys, b, xa, 1e-8, 500);
    const LinearSolveReport rz = z.solve(sys, b, xz, 1e-8, 500, true);
    CHECK(ra.iterations == rz.iterations);
    CHECK(ra.iterations > 0);
    CHECK(xa == xz);
  }
}

TEST_CASE("unit: the gas loops visit every plane and cell once; small ones stay on this thread") {
  // core/grid/plane_loop.hpp on 2 threads: planes of 196 cells (the quick scene's), 729 (the
  // full case's) and 5000; a range of at most 2 × kMinCellsPerTask cells runs on the caller
  tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
  const auto caller = std::this_thread::get_id();
  for (const std::size_t per_plane : {std::size_t(196), std::size_t(729), std::size_t(5000)})
    for (const int planes : {1, 5, 40, 108}) {
      CAPTURE(per_plane);
      CAPTURE(planes);
      std::vector<std::atomic<int>> visits(std::size_t(planes) + 3);
      std::atomic<int> elsewhere{0};
      for_planes_in(3, planes + 3, per_plane, [&](int k) {
        visits[std::size_t(k)]++;
        if (std::this_thread::get_id() != caller) ++elsewhere;
      });
      int wrong = 0;
      for (int k = 0; k < planes + 3; ++k) wrong += visits[std::size_t(k)].load() != (k >= 3);
      CHECK(wrong == 0);
      if (std::size_t(planes) * per_plane <= 2 * kMinCellsPerTask) CHECK(elsewhere.load() == 0);
    }
  // the pieces' grain: its half (the shortest piece) holds ≥ kMinCellsPerTask cells, and is
  // the fewest planes that do
  for (const std::size_t per_plane : {0, 1, 196, 729, 1023, 1024, 1025, 5000}) {
    CAPTURE(per_plane);
    const std::size_t cells = std::max<std::size_t>(per_plane, 1);
    const int half = plane_grain(per_plane) / 2;
    CHECK(std::size_t(half) * cells >= kMinCellsPerTask);
    CHECK((half == 1 || std::size_t(half - 1) * cells < kMinCellsPerTask));
  }
  // an empty range visits nothing
  int calls = 0;
  for_planes_in(5, 5, 196, [&](int) { ++calls; });
  for_planes_in(5, 2, 196, [&](int) { ++calls; });
  CHECK(calls == 0);
  for (const std::size_t n : {std::size_t(1), std::size_t(2048), std::size_t(78732)}) {
    std::vector<std::atomic<int>> visits(n);
    std::atomic<int> elsewhere{0};
    for_cells(n, [&](std::size_t m) {
      visits[m]++;
      if (std::this_thread::get_id() != caller) ++elsewhere;
    });
    int wrong = 0;
    for (auto& v : visits) wrong += v.load() != 1;
    CHECK(wrong == 0);
    if (n <= 2 * kMinCellsPerTask) CHECK(elsewhere.load() == 0);
  }
}
