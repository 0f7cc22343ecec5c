// The coupled DEM–CFD–FPM step (core/step/coupled): terminal velocity of one particle, exact
// momentum exchange and constant solids mass, a free sphere against the fixed-sphere case.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "core/step/coupled.hpp"
#include "core/step/simulation.hpp"

using namespace fictio;

namespace {

constexpr double kPi = 3.14159265358979323846;

CoupledConfig base_config(std::array<int, 3> n, double h, double u0) {
  CoupledConfig c;
  c.grid.n = n;
  c.grid.cell_size_m = h;
  c.gas.superficial_velocity_m_s = u0;
  c.gas.velocity_relaxation = 0.9;
  c.dem.domain.box = dem::V3(c.grid.box_m());
  c.dem.domain.walls = dem::parse_walls("x0 x1 y0 y1 z0");
  for (auto& w : c.dem.walls) w.particle_law = w.sphere_law = dem::ContactLaw::from(800, 200, 0.9, 0.5);
  c.phases.fluidize_s = 1e9;  // no phases: the tests step by hand
  c.phases.settle_s = 0.0;
  return c;
}

// Terminal velocity of a sphere by Schiller–Naumann [Eq. 12]: m g = ½ ρ u² C_D π d²/4 (no
// buoyancy: the gas momentum equation of FPM.md §2 carries no gravity, so ∇p has no hydrostatic part).
double schiller_naumann_terminal(double d, double rho_p, double rho_f, double mu, double g) {
  const double m = rho_p * kPi / 6 * d * d * d;
  auto excess = [&](double u) {
    const double re = rho_f * u * d / mu;
    const double cd = 24.0 / re * (1.0 + 0.15 * std::pow(re, 0.687));
    return 0.5 * rho_f * u * u * cd * kPi / 4 * d * d - m * g;
  };
  double lo = 1e-6, hi = 100.0;
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (excess(mid) > 0 ? hi : lo) = mid;
  }
  return 0.5 * (lo + hi);
}

// Momentum the gas equations received, recomputed from the faces: each solved face f gets
// ½ V β_c (U_c − u_f) from each cell c it borders (the outlet face from its one cell).
dem::V3 gas_received(const CoupledSimulation& sim) {
  const Grid& g = sim.grid();
  const auto& u = sim.gas().state().velocity;
  const Field& beta = sim.beta();
  const auto& us = sim.solid_velocity().u;
  const double half_v = 0.5 * g.cell_volume();
  dem::V3 total;
  for (int d = 0; d < 3; ++d) {
    const auto fd = g.face_dims(d);
    for (int k = 0; k < fd[2]; ++k)
      for (int j = 0; j < fd[1]; ++j)
        for (int i = 0; i < fd[0]; ++i) {
          int idx[3] = {i, j, k};
          const bool solved = idx[d] >= 1 && (idx[d] <= g.n[d] - 1 || d == 2);
          if (!solved) continue;
          const double uf = u[d][g.face(d, i, j, k)];
          int lo[3] = {i, j, k};
          lo[d] -= 1;
          const std::size_t c_lo = g.cell(lo[0], lo[1], lo[2]);
          total[d] += half_v * beta[c_lo] * (us[d][c_lo] - uf);
          if (idx[d] < g.n[d]) {
            const std::size_t c_hi = g.cell(i, j, k);
            total[d] += half_v * beta[c_hi] * (us[d][c_hi] - uf);
          }
        }
  }
  return total;
}

}  // namespace

TEST_CASE("physics: one particle held in an upward gas stream reaches the Schiller-Naumann terminal velocity") {
  // d = 1 mm glass in air; cells of 16 d so that ε ≈ 1 − 1.3e-4 (Wen–Yu's ε^-2.7 → 1) and the
  // particle's own wake changes the gas in its cell by only ~0.5 %
  const double d = 1e-3, rho_p = 2500.0;
  const GasProperties gas;
  const double ut = schiller_naumann_terminal(d, rho_p, gas.density_kg_m3, gas.viscosity_Pa_s, 9.81);
  CoupledConfig c = base_config({3, 3, 40}, 16 * d, ut);  // gas rises at u_t: the particle should hover
  c.fpm.particle_diameter_m = d;
  c.fpm.fictitious_diameter_m = d / 2;
  c.dem.dt_s = 1e-4;
  c.dem_substeps = 5;
  dem::ParticleStore p;
  const double h = c.grid.cell_size_m;
  p.add({1.5 * h, 1.5 * h, 20.5 * h}, d / 2, rho_p);  // released at rest
  CoupledSimulation sim(c, std::move(p), {});
  // it drifts to the model's own terminal slip within a few relaxation times u_t/(1.6 g) ≈ 0.4 s
  while (sim.time_s() < 2.0) sim.step();
  REQUIRE(sim.trouble().empty());
  const dem::V3 v = sim.dem().particles().velocity[0];
  // slip = u0/ε − U_p with the undisturbed gas; at terminal state it is u_t: so U_p → 0
  const double slip = ut - v.z;
  MESSAGE("Schiller-Naumann u_t = " << ut << " m/s, measured slip " << slip << " m/s (U_p,z = " << v.z
                                       << " m/s at z = " << sim.dem().particles().position[0].z << " m)");
  CHECK(std::abs(slip - ut) / ut < 0.02);
  CHECK(std::abs(v.x) < 1e-6);
}

namespace {
// A small fluidized bed: particles on a jittered lattice moving at random, and a free sphere.
CoupledSimulation small_bed(double beta_factor, std::size_t& count, bool overlap = false) {
  const double h = 5.56e-3, dp = 2.3e-3;
  CoupledConfig c = base_config({6, 6, 14}, h, 1.4);
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = dp / 2;
  c.fpm.beta_inside = beta_inside_from_factor(beta_factor, dp, 1.4, c.gas.gas);
  c.dem.dt_s = 7e-5;
  c.dem.skin_m = 0.5 * dp;
  c.dem_substeps = 4;
  c.overlap_dem_with_gas = overlap;
  // particles on a jittered lattice in the lower half, moving at random, and a free sphere
  dem::ParticleStore p;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.1 * dp, 0.1 * dp), speed(-0.2, 0.2);
  const dem::V3 box = c.dem.domain.box;
  const dem::V3 centre{box.x / 2, box.y / 2, 0.045};
  const double rs = 0.008;
  for (double z = 0.6 * dp; z < 0.035; z += 1.05 * dp)
    for (double y = 0.6 * dp; y < box.y - 0.6 * dp; y += 1.05 * dp)
      for (double x = 0.6 * dp; x < box.x - 0.6 * dp; x += 1.05 * dp) {
        const dem::V3 at{x + jitter(rng), y + jitter(rng), z + jitter(rng)};
        if (dem::norm(at - centre) < rs + dp) continue;
        p.add(at, dp / 2, 2500.0, {speed(rng), speed(rng), speed(rng)});
      }
  count = p.size();
  std::vector<dem::SphereBody> spheres{dem::SphereBody::make(centre, rs, 1530.0, false)};
  spheres[0].velocity = {0.05, -0.02, -0.1};
  spheres[0].omega = {0.0, 3.0, 1.0};
  return CoupledSimulation(c, std::move(p), spheres);
}
}  // namespace

TEST_CASE("physics: coupled bed, the momentum exchanged sums to zero and the solids mass is constant") {
  for (const bool overlap : {false, true}) {  // DEM after the gas, or beside it (forces lagged)
  CAPTURE(overlap);
  std::size_t n = 0;
  CoupledSimulation sim = small_bed(1000.0, n, overlap);
  REQUIRE(n > 500);
  const CoupledConfig& c = sim.config();
  const double volume0 = sim.particle_volume_m3();
  for (int s = 0; s < 25; ++s) {
    sim.step();
    REQUIRE(sim.trouble().empty());
    const ExchangeBalance& ex = sim.exchange();
    const dem::V3 faces = gas_received(sim);
    double scale = 0.0;
    for (int d = 0; d < 3; ++d) scale = std::max(scale, std::abs(faces[d]));
    REQUIRE(scale > 1e-3);  // a real exchange (N)
    for (int d = 0; d < 3; ++d) {
      CHECK(std::abs(ex.gas_gain[d] - faces[d]) <= 1e-12 * scale);   // the gas side, from the faces
      CHECK(std::abs(faces[d] + ex.solids_gain[d]) <= 1e-12 * scale);  // what the solids were given
    }
  }
  CHECK(sim.dem().particles().size() == n);
  CHECK(sim.particle_volume_m3() == doctest::Approx(volume0).epsilon(1e-14));
  // ε_p of the deposit holds all the particle volume outside sphere cells (CIC is conservative)
  double deposited = 0.0;
  for (double e : sim.particle_fraction()) deposited += e * c.grid.cell_volume();
  CHECK(deposited <= volume0 * (1 + 1e-12));
  CHECK(deposited > 0.97 * volume0);
  }
}

TEST_CASE("physics: a free sphere in a fixed ideal bed at Re_s = 10 feels the fixed-sphere drag") {
  // §8.2 at Re_s = 10 on the coarse grid (d_s/Δx = 4): the steady fixed-sphere F_D against the
  // coupled solver's transient, free (but heavy, so at rest) sphere in the same prescribed bed
  const double u0 = 3.76e-3, h = 0.01, dp = 2e-3;
  SimulationConfig f;
  f.grid.n = {15, 15, 60};
  f.grid.cell_size_m = h;
  f.gas.superficial_velocity_m_s = u0;
  f.bed.kind = BedKind::Ideal;
  f.bed.particle_diameter_m = dp;
  f.bed.particle_fraction = 0.6;
  f.spheres.push_back(SphereConfig{0.04, 1530.0, {0.075, 0.075, 0.2}, true});
  f.output.fields = false;
  Simulation fixed(f);
  const RunResult rf = fixed.run();
  REQUIRE(rf.converged);
  const double fd_fixed = rf.spheres[0].fluid_force_N[2];

  CoupledConfig c = base_config({15, 15, 60}, h, u0);
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = dp / 2;
  c.fpm.beta_inside = beta_inside_from_factor(1000.0, dp, u0, c.gas.gas);
  c.ideal_bed_fraction = 0.6;
  c.dem.gravity = {0, 0, 0};
  c.dem.dt_s = 2.5e-4;
  c.dem_substeps = 2;
  c.outer_iterations = 20;
  c.tolerance = 1e-6;
  std::vector<dem::SphereBody> spheres{dem::SphereBody::make({0.075, 0.075, 0.2}, 0.02, 1e9, false)};
  CoupledSimulation sim(c, dem::ParticleStore{}, spheres);
  StepRecord last;
  while (sim.time_s() < 0.02) last = sim.step();
  REQUIRE(sim.trouble().empty());
  const double fd_free = last.spheres[0].fluid_force.z;
  MESSAGE("fixed-sphere F_D = " << fd_fixed << " N, free sphere " << fd_free << " N");
  CHECK(fd_free == doctest::Approx(fd_fixed).epsilon(0.01));
  CHECK(std::abs(sim.dem().spheres()[0].velocity.z) < 1e-9);  // heavy: still at rest
}

TEST_CASE("stability: coupled bed with beta at alpha_s = 1 up to 1e5 x Ergun stays finite and conservative") {
  // FPM.md §6: the paper's explicit scheme went unstable at large factors; the implicit drag
  // and the exact exchange keep the moving sphere's load bounded (|F| within 10 weights).
  for (double factor : {1e3, 1e5}) {
    std::size_t n = 0;
    CoupledSimulation sim = small_bed(factor, n);
    const double weight = sim.dem().spheres()[0].mass * 9.81;
    double worst = 0.0;
    for (int s = 0; s < 40; ++s) {
      const StepRecord r = sim.step();
      REQUIRE(sim.trouble().empty());
      worst = std::max(worst, dem::norm(r.spheres[0].fluid_force));
      const ExchangeBalance& ex = sim.exchange();
      for (int d = 0; d < 3; ++d) CHECK(std::abs(ex.gas_gain[d] + ex.solids_gain[d]) <= 1e-11 * (1 + std::abs(ex.gas_gain[d])));
    }
    MESSAGE("factor " << factor << ": max |F_fluid| = " << worst << " N, weight " << weight << " N");
    CHECK(worst < 10 * weight);
  }
}
