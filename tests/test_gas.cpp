// Gas solver (SIMPLEC on a MAC grid) against Ergun, continuity, and the β_inside stability series.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "core/step/simulation.hpp"
#include "io/scene.hpp"

using namespace fictio;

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
  // Re_s = u0 d_s / ν with d_s = 40 mm: 10 and 3000 (FPM.md §8.2: u0 = 3.76e-3, 1.13 m/s)
  for (double u0 : {3.76e-3, 1.127}) {
    CAPTURE(u0);
    const RunResult r = run_case({"sphere.enabled=false", "grid.box=[0.05, 0.05, 0.2]",
                                  "grid.cell_size=0.01",
                                  "gas.superficial_velocity=" + std::to_string(u0)});
    CHECK(r.converged);
    CHECK(r.trouble.empty());
    const double ref = ergun_dpdz(u0, 0.4, 2e-3);
    CHECK(r.bed_dpdz_Pa_m == doctest::Approx(ref).epsilon(0.01));
  }
}

TEST_CASE("physics: converged fixed-sphere field satisfies continuity") {
  // Stated tolerance: Σ|ṁ_P| / ṁ_in < 1e-5 (the scene's run.tolerance) after convergence.
  const RunResult r = run_case({"grid.box=[0.1, 0.1, 0.3]", "grid.cell_size=0.01",
                                "sphere.position=[0.05, 0.05, 0.1]"});
  CHECK(r.converged);
  CHECK(r.continuity_residual < 1e-5);
  REQUIRE(r.spheres.size() == 1);
  CHECK(r.spheres[0].fluid_force_N[2] > 0.0);  // drag along the flow
  // symmetric set-up: no side force beyond round-off
  CHECK(std::abs(r.spheres[0].fluid_force_N[0]) < 1e-6 * r.spheres[0].fluid_force_N[2]);
  // ... and no torque: |T| ≪ F R
  for (int d = 0; d < 3; ++d) CHECK(std::abs(r.spheres[0].fluid_torque_Nm[d]) < 1e-6 * r.spheres[0].fluid_force_N[2] * 0.02);
}

TEST_CASE("stability: beta_inside_factor 10..1e5, max u_z inside falls monotonically, runs stay finite") {
  // FPM.md §8.1 conditions on the ideal bed (bed 0.15 m deep, sphere at z = 0.075 m,
  // d_fic = d_p/3), d_s/Δx = 4 and a 0.3 m tall box to keep the test short.
  double previous_uz = 1e30, previous_force = 0.0;
  for (const char* factor : {"10", "100", "1000", "10000", "100000"}) {
    CAPTURE(factor);
    const RunResult r = run_case({"grid.box=[0.15, 0.15, 0.3]", "grid.cell_size=0.01",
                                  "bed.height=0.15", "sphere.position=[0.075, 0.075, 0.075]",
                                  "fpm.d_fic_over_dp=0.3333333333",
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
  // Implicit Euler: starting from the 1-D estimate, a few steps at Δt = 1e-3 s settle.
  const RunResult r = run_case({"sphere.enabled=false", "grid.box=[0.05, 0.05, 0.2]",
                                "grid.cell_size=0.01", "gas.mode=\"transient\"", "run.dt=1e-3",
                                "run.end_time=0.02"});
  CHECK(r.trouble.empty());
  CHECK(r.steps == 20);
  CHECK(r.simulated_time_s == doctest::Approx(0.02));
  CHECK(r.bed_dpdz_Pa_m == doctest::Approx(ergun_dpdz(1.127, 0.4, 2e-3)).epsilon(0.01));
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
  CHECK(forces[1] == doctest::Approx(forces[0]).epsilon(2e-3));
  CHECK(forces[2] == doctest::Approx(forces[0]).epsilon(2e-3));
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
  CHECK(numerical_trouble(g, st, 100.0, 9).find("pressure is not a number in cell 3") != std::string::npos);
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
    const RunResult r = run_case({"sphere.enabled=false", "bed.kind=none", "gas.walls=no-slip",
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
  CHECK(extrapolated == doctest::Approx(analytic).epsilon(0.005));
}
