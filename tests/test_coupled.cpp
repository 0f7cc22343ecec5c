// The coupled DEM–CFD–FPM step (core/step/coupled): terminal velocity of one particle, exact
// momentum exchange and constant solids mass, a free sphere against the fixed-sphere case.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "core/fractions/sphere_fraction.hpp"
#include "core/step/coupled.hpp"
#include "core/step/simulation.hpp"
#include "tests/coupled_beds.hpp"
#include "tests/relative.hpp"

using namespace fictio;
using fictio::test::base_config;
using fictio::test::relative;
using fictio::test::small_bed;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Terminal velocity of a sphere by Schiller–Naumann [Eq. 12]: m g = ½ ρ u² C_D π d²/4 (no
// buoyancy: the gas momentum equation of docs/model.md §2 carries no gravity, so ∇p has no
// hydrostatic part).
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
// ½ V β_c (U_c − u_f) from each cell c it borders (the outlet face from its one cell); and the
// same sum over the unsolved faces (inlet, walls): what the boundaries took.
struct FaceSums {
  dem::V3 solved, boundary;
};
FaceSums gas_received(const CoupledSimulation& sim) {
  const Grid& g = sim.grid();
  const auto& u = sim.gas().state().velocity;
  const Field& beta = sim.beta();
  const auto& us = sim.solid_velocity().u;
  const double half_v = 0.5 * g.cell_volume();
  dem::V3 total, boundary;
  for (int d = 0; d < 3; ++d) {
    const auto fd = g.face_dims(d);
    for (int k = 0; k < fd[2]; ++k)
      for (int j = 0; j < fd[1]; ++j)
        for (int i = 0; i < fd[0]; ++i) {
          int idx[3] = {i, j, k};
          const bool solved = idx[d] >= 1 && (idx[d] <= g.n[d] - 1 || d == 2);
          const double uf = u[d][g.face(d, i, j, k)];
          if (!solved) {  // a boundary face: its one cell is above it (index 0) or below it
            int in[3] = {i, j, k};
            if (idx[d] > 0) in[d] -= 1;
            const std::size_t c = g.cell(in[0], in[1], in[2]);
            boundary[d] += half_v * beta[c] * (us[d][c] - uf);
            continue;
          }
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
  return {total, boundary};
}

}  // namespace

TEST_CASE(
    "physics: one particle held in an upward gas stream reaches the Schiller-Naumann terminal "
    "velocity") {
  // d = 1 mm glass in air; cells of 16 d so that ε ≈ 1 − 1.3e-4 (Wen–Yu's ε^-2.7 → 1) and
  // the particle's own wake changes the gas in its cell by only ~0.5 %
  const double d = 1e-3, rho_p = 2500.0;
  const GasProperties gas;
  const double ut =
      schiller_naumann_terminal(d, rho_p, gas.density_kg_m3, gas.viscosity_Pa_s, 9.81);
  CoupledConfig c =
      base_config({3, 3, 40}, 16 * d, ut);  // gas rises at u_t: the particle should hover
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
  MESSAGE("Schiller-Naumann u_t = " << ut << " m/s, measured slip " << slip << " m/s (U_p,z = "
                                    << v.z << " m/s at z = " << sim.dem().particles().position[0].z
                                    << " m)");
  CHECK(std::abs(slip - ut) / ut < 0.02);
  CHECK(std::abs(v.x) < 1e-6);
}

TEST_CASE(
    "physics: coupled bed, the momentum exchanged sums to zero and the solids mass is constant") {
  for (const bool overlap : {false, true}) {  // DEM after the gas, or beside it (forces lagged)
    CAPTURE(overlap);
    std::size_t n = 0;
    CoupledSimulation sim = small_bed(1000.0, n, overlap);
    REQUIRE(n > 500);
    const CoupledConfig& c = sim.config();
    const double volume0 = sim.particle_volume_m3();
    for (int s = 0; s < 25; ++s) {
      const StepRecord r = sim.step();
      REQUIRE(sim.trouble().empty());
      // the step's record (trajectory, spheres .vtp) holds the load of this step's gas [Eq. 28],
      // the one that drives the sphere, from the first step on
      const dem::SphereBody& sphere = sim.dem().spheres()[0];
      REQUIRE(r.spheres.size() == 1);
      CHECK(dem::norm(r.spheres[0].fluid_force) > 0.0);
      for (int d = 0; d < 3; ++d) {
        CHECK(r.spheres[0].fluid_force[d] == sphere.external_force[d]);
        CHECK(r.spheres[0].fluid_torque[d] == sphere.external_torque[d]);
      }
      const ExchangeBalance& ex = sim.exchange();
      const FaceSums faces = gas_received(sim);
      double scale = 0.0;
      for (int d = 0; d < 3; ++d) scale = std::max(scale, std::abs(faces.solved[d]));
      REQUIRE(scale > 1e-3);  // a real exchange (N)
      for (int d = 0; d < 3; ++d) {
        CHECK(std::abs(ex.gas_gain[d] - faces.solved[d]) <=
              1e-12 * scale);  // the gas side, from the faces
        CHECK(std::abs(ex.boundary_gain[d] - faces.boundary[d]) <= 1e-12 * scale);
        // what the solids were given
        CHECK(std::abs(faces.solved[d] + faces.boundary[d] + ex.solids_gain[d]) <= 1e-12 * scale);
      }
    }
    CHECK(sim.dem().particles().size() == n);
    CHECK(sim.particle_volume_m3() == relative(volume0, 1e-14));
    // ε_p of the deposit holds all the particle volume outside sphere cells (CIC is conservative)
    double deposited = 0.0;
    for (double e : sim.particle_fraction()) deposited += e * c.grid.cell_volume();
    CHECK(deposited <= volume0 * (1 + 1e-12));
    CHECK(deposited > 0.97 * volume0);
  }
}

TEST_CASE(
    "physics: a free and a fixed sphere in the coupled plan, in an ideal bed at Re_s = 10, feel "
    "the "
    "fixed-sphere drag") {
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
  // free (but heavy) and fixed: the coupled plan with the sphere subdivided each step, and with
  // it subdivided once at set-up
  for (const bool held : {false, true}) {
    CAPTURE(held);
    std::vector<dem::SphereBody> spheres{
        dem::SphereBody::make({0.075, 0.075, 0.2}, 0.02, 1e9, held)};
    CoupledSimulation sim(c, dem::ParticleStore{}, spheres);
    CHECK(sim.plan().in_step(stage::subdivision) == !held);
    StepRecord last;
    while (sim.time_s() < 0.02) last = sim.step();
    REQUIRE(sim.trouble().empty());
    const double fd = last.spheres[0].fluid_force.z;
    MESSAGE("fixed-sphere F_D = " << fd_fixed << " N, coupled plan " << fd << " N");
    CHECK(fd == relative(fd_fixed, 0.01));
    CHECK(std::abs(sim.dem().spheres()[0].velocity.z) < 1e-9);  // heavy or held: at rest
  }
}

namespace {
// Largest gas speed relative to the solids velocity U_FPM the gas step saw (in a cell the sphere
// fills completely, the sphere's V + ω × r at its start), over the cells with α_s = 1; their
// count.
std::pair<double, int> slip_inside(const CoupledSimulation& sim) {
  const Grid& g = sim.grid();
  const auto& us = sim.solid_velocity().u;
  double worst = 0.0;
  int full = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::size_t c = g.cell(i, j, k);
        if (sim.sphere_fraction()[c] < 1.0) continue;
        const dem::V3 u(sim.gas().cell_velocity(i, j, k));
        worst = std::max(worst, dem::norm(u - dem::V3{us[0][c], us[1][c], us[2][c]}));
        ++full;
      }
  return {worst, full};
}
}  // namespace

TEST_CASE(
    "stability: coupled bed with beta at alpha_s = 1 up to 1e5 x Ergun stays finite and "
    "conservative") {
  // docs/model.md §6: the paper's explicit scheme went unstable at large factors; the implicit
  // drag and the exact exchange keep a moving sphere's load bounded (|F| within 10 weights). The
  // sphere (d_s = 25 mm, 4.5 cells across) has cells with α_s = 1, where β = β_inside. Held
  // still in the same moving bed, the gas speed through those cells falls with the factor as
  // Darcy's law says (∝ 1/β; at least 20× per 100× here), as the fixed-sphere series does
  // (test_gas.cpp). (Moving, the sphere's subdivision fractions change in steps of one sub-cell,
  // and the gas inside takes up that ∂ε/∂t at any β: ~1.6e-3 m/s, 0.1 % of u0, here.)
  double previous_slip = 1e30;
  for (double factor : {10.0, 1e3, 1e5}) {
    CAPTURE(factor);
    std::size_t n = 0;
    CoupledSimulation sim = small_bed(factor, n, false, 0.0125, {8, 8, 16});
    const double weight = sim.dem().spheres()[0].mass * 9.81;
    double worst = 0.0;
    for (int s = 0; s < 30; ++s) {
      const StepRecord r = sim.step();
      INFO(sim.trouble());
      REQUIRE(sim.trouble().empty());
      worst = std::max(worst, dem::norm(r.spheres[0].fluid_force));
      const ExchangeBalance& ex = sim.exchange();
      for (int d = 0; d < 3; ++d)
        CHECK(std::abs(ex.gas_gain[d] + ex.boundary_gain[d] + ex.solids_gain[d]) <=
              1e-11 * (1 + std::abs(ex.gas_gain[d])));
    }
    CHECK(std::isfinite(worst));
    CHECK(worst < 10 * weight);

    CoupledSimulation held = small_bed(factor, n, false, 0.0125, {8, 8, 16}, true);
    for (int s = 0; s < 10; ++s) {
      held.step();
      INFO(held.trouble());
      REQUIRE(held.trouble().empty());
    }
    const auto [slip, full] = slip_inside(held);
    MESSAGE("factor " << factor << ": free sphere max |F_fluid| = " << worst << " N, weight "
                      << weight << " N; held: " << full
                      << " cells with alpha_s = 1, max gas speed there " << slip << " m/s");
    REQUIRE(full >= 8);
    CHECK(slip < previous_slip / 20.0);
    previous_slip = slip;
  }
  CHECK(previous_slip < 1e-3 * 1.4);  // at 10⁵ the gas barely moves through the sphere
}

namespace {
// A heavy free sphere (it keeps its motion) in a prescribed bed of particles at rest (ε_p = 0.6
// below 0.3 m), no DEM particles, no gravity; gas rising at u0.
CoupledSimulation spinning_sphere(const dem::V3& omega, double u0 = 1e-3) {
  const double h = 0.01, dp = 2e-3;
  CoupledConfig c = base_config({10, 10, 12}, h, u0);
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = dp / 2;
  c.fpm.beta_inside = beta_inside_from_factor(1000.0, dp, 1.127, c.gas.gas);
  c.ideal_bed_fraction = 0.6;
  c.dem.gravity = {0, 0, 0};
  c.dem.dt_s = 1e-4;
  c.outer_iterations = 30;
  c.tolerance = 1e-8;
  std::vector<dem::SphereBody> spheres{dem::SphereBody::make({0.05, 0.05, 0.06}, 0.02, 1e9, false)};
  spheres[0].omega = omega;
  return CoupledSimulation(c, dem::ParticleStore{}, spheres);
}
}  // namespace

TEST_CASE(
    "physics: U_FPM in a spinning sphere's cells is V + omega x r, mixed with the particles at "
    "rest [Eqs. 15, 17]") {
  const dem::V3 omega{0.0, 0.0, 20.0};
  CoupledSimulation sim = spinning_sphere(omega);
  const Grid& g = sim.grid();
  const dem::SphereBody& b = sim.dem().spheres()[0];
  const double eps_fic = sim.config().fpm.fictitious_fraction;
  int full = 0, cut = 0;
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::size_t c = g.cell(i, j, k);
        const double alpha = sim.sphere_fraction()[c], ep = sim.particle_fraction()[c];
        if (alpha <= 0.0) continue;
        // brute force: the sphere's velocity at the cell centre, weighted with the particles' (0)
        const dem::V3 us = cross(omega, dem::V3(g.cell_centre(i, j, k)) - b.position);
        const double share = alpha * eps_fic / (alpha * eps_fic + ep);
        for (int d = 0; d < 3; ++d)
          CHECK(sim.solid_velocity().u[d][c] == relative(share * us[d], 1e-12));
        (alpha >= 1.0 ? full : cut) += 1;
      }
  CHECK(full > 0);
  CHECK(cut > 0);
}

TEST_CASE(
    "physics: the fluid torque on a spinning sphere opposes the spin and is linear in it (Darcy "
    "regime)") {
  // gas and particles at rest around it resist the rotation: T · ω < 0, about the spin axis only
  // (symmetric set-up: the other components are round-off of |T|), and in the viscous (Darcy)
  // regime T ∝ ω: doubling ω doubles T within 0.5 % (at ω r ≤ 0.04 m/s Ergun's inertial term
  // in the cut cells adds ~0.1 %; at 10 → 20 rad/s it adds 1.4 %).
  std::vector<dem::V3> torques;
  for (double w : {1.0, 2.0}) {
    CoupledSimulation sim = spinning_sphere({0.0, 0.0, w});
    const StepRecord r = sim.step();
    REQUIRE(sim.trouble().empty());
    const dem::V3 t = r.spheres[0].fluid_torque;
    MESSAGE("omega_z = " << w << " rad/s: fluid torque (" << t.x << ", " << t.y << ", " << t.z
                         << ") N m");
    CHECK(t.z < 0.0);
    CHECK(std::abs(t.x) < 1e-6 * std::abs(t.z));
    CHECK(std::abs(t.y) < 1e-6 * std::abs(t.z));
    torques.push_back(t);
  }
  CHECK(torques[1].z == relative(2.0 * torques[0].z, 0.005));
}

TEST_CASE(
    "regression: phases ramp the inflow, stop the gas, and end settling on the kinetic energy or "
    "the cap") {
  // a few particles dropped in a short column: fluidize 0.01 s with u0 ramped 0.2 → 1.2 m/s
  // (linear in the time at the start of each gas step), then the gas stops (inflow 0) and the run
  // settles: done at the first step with t − t_settle ≥ settle_min and KE/N < the threshold
  auto column = [](double ke_threshold) {
    const double dp = 2e-3;
    CoupledConfig c = fictio::test::ramp_column(dp);
    c.phases.settle_s = 0.2;
    c.phases.settle_min_s = 0.02;
    c.phases.settle_ke_per_particle_J = ke_threshold;
    dem::ParticleStore p;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        p.add({0.003 + 0.0045 * i, 0.003 + 0.0045 * j, 0.004}, dp / 2, 2500.0);
    return std::make_unique<CoupledSimulation>(c, std::move(p), std::vector<dem::SphereBody>{});
  };
  for (const double threshold : {1e-9, 0.0}) {  // 0: never settled, the cap ends it
    CAPTURE(threshold);
    auto sim = column(threshold);
    const PhaseConfig ph = sim->config().phases;
    const double dt = sim->config().gas.dt_s;
    std::vector<StepRecord> rows;
    while (!sim->done()) {
      const double t0 = sim->time_s();
      rows.push_back(sim->step());
      REQUIRE(sim->trouble().empty());
      const StepRecord& r = rows.back();
      if (t0 < ph.fluidize_s - 1e-12) {
        CHECK(r.superficial_velocity_m_s == relative(0.2 + 1.0 * t0 / ph.fluidize_s, 1e-12));
      } else {
        CHECK(r.superficial_velocity_m_s == 0.0);
      }
      REQUIRE(rows.size() < 10000);
    }
    // where the run should have stopped, from the records
    double settle_start = -1.0;
    std::size_t expected = rows.size() - 1;
    for (std::size_t s = 0; s < rows.size(); ++s) {
      if (rows[s].phase == "fluidize") continue;
      if (settle_start < 0.0) settle_start = rows[s].time_s;  // the gas is off from here
      if (rows[s].time_s - settle_start >= ph.settle_min_s - 1e-12 &&
          rows[s].kinetic_energy_J / 9.0 < threshold) {
        expected = s;
        break;
      }
    }
    CHECK(settle_start == relative(ph.fluidize_s, 1e-9));
    CHECK(rows.size() - 1 == expected);
    if (threshold == 0.0)
      CHECK(sim->time_s() == relative(ph.fluidize_s + ph.settle_s, 1e-9));
    else
      CHECK(sim->time_s() < ph.fluidize_s + ph.settle_s - dt);  // settled before the cap
  }
}

TEST_CASE("regression: phases.ramp_down ramps the inflow back down before the gas stops") {
  // fluidize 0.01 s with u0 ramped 0.2 → 1.2 m/s, then ramp_down 0.01 s back to 0.2 m/s
  // ("defluidize", linear in the time at the start of each gas step), then inflow 0; no settle
  // phase: the run is done when the falling ramp ends
  const double dp = 2e-3;
  CoupledConfig c = fictio::test::ramp_column(dp);
  c.phases.ramp_down_s = 0.01;
  c.phases.settle_s = 0.0;
  dem::ParticleStore p;
  for (int i = 0; i < 3; ++i) p.add({0.003 + 0.0045 * i, 0.007, 0.004}, dp / 2, 2500.0);
  CoupledSimulation sim(c, std::move(p), std::vector<dem::SphereBody>{});
  const PhaseConfig& ph = sim.config().phases;
  int rising = 0, falling = 0;
  while (!sim.done()) {
    const double t0 = sim.time_s();
    const StepRecord r = sim.step();
    REQUIRE(sim.trouble().empty());
    REQUIRE(rising + falling < 10000);
    if (t0 < ph.fluidize_s - 1e-12) {
      CHECK(r.superficial_velocity_m_s == relative(0.2 + 1.0 * t0 / ph.fluidize_s, 1e-12));
      ++rising;
    } else {
      CHECK(r.superficial_velocity_m_s ==
            relative(1.2 - 1.0 * (t0 - ph.fluidize_s) / ph.ramp_down_s, 1e-12));
      CHECK(t0 < ph.fluidize_s + ph.ramp_down_s - 1e-12);  // the gas stops when the ramp ends
      ++falling;
    }
    // the record's phase is the one the step ended in
    const double t1 = sim.time_s();
    CHECK(r.phase == (t1 < ph.fluidize_s - 1e-12                    ? "fluidize"
                      : t1 < ph.fluidize_s + ph.ramp_down_s - 1e-12 ? "defluidize"
                                                                    : "done"));
  }
  const double dt = sim.config().gas.dt_s;
  CHECK(rising == int(std::lround(ph.fluidize_s / dt)));
  CHECK(falling == int(std::lround(ph.ramp_down_s / dt)));
  CHECK(sim.time_s() == relative(ph.fluidize_s + ph.ramp_down_s, 1e-9));
}

TEST_CASE(
    "physics: a bed at rest below u_mf, the gas pushes its solids with the pressure drop times the "
    "area") {
  // Steady gas through a resting bed: the gas momentum balance gives the total fluid force on the
  // solids (drag + pressure gradient [Eq. 25]) = (p_inlet − p_outlet) A + the momentum flux the
  // gas loses from the inlet (interstitial u0/ε_inlet) to the outlet (u0), ρ u0² (1/ε_in −
  // 1) A (1.6 % of Δp A here). The force is less than the bed weight (u0 below u_mf), and the
  // bed stays at rest. Tolerance 0.5 % (measured 0.03 %): the cell-face averages of ε and the
  // inlet pressure, extrapolated from the two bottom cell layers. (With half the drag in the
  // bottom cell layer, as before the inlet faces' halves were counted, the force was 7.5 % low.)
  const double h = 5.56e-3, dp = 2.3e-3, u0 = 1.0;
  CoupledConfig c = base_config({6, 6, 14}, h, u0);
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = dp / 2;
  c.dem.dt_s = 5e-5;
  c.dem_substeps = 4;
  c.outer_iterations = 30;
  c.tolerance = 1e-8;
  // a simple cubic stack of touching particles (ε = 1 − π/6 inside), 10 layers on the floor
  dem::ParticleStore p;
  const double margin = 0.5 * (c.grid.box_m()[0] - 14 * dp);
  for (int k = 0; k < 10; ++k)
    for (int j = 0; j < 14; ++j)
      for (int i = 0; i < 14; ++i)
        p.add({margin + (i + 0.5) * dp, margin + (j + 0.5) * dp, (k + 0.5) * dp}, dp / 2, 2500.0);
  const std::size_t n = p.size();
  CoupledSimulation sim(c, std::move(p), {});
  double weight = 0.0;
  for (std::size_t i = 0; i < n; ++i) weight += sim.dem().particles().mass(i) * 9.81;
  StepRecord r;
  for (int s = 0; s < 20; ++s) {
    r = sim.step();
    REQUIRE(sim.trouble().empty());
  }
  double fluid = 0.0;
  for (const dem::V3& f : sim.dem().particles().external_force) fluid += f.z;
  const Grid& g = sim.grid();
  auto layer_pressure = [&](int k) {
    double s = 0.0;
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) s += sim.gas().state().pressure_Pa[g.cell(i, j, k)];
    return s / (g.n[0] * g.n[1]);
  };
  const double p_inlet = 1.5 * layer_pressure(0) - 0.5 * layer_pressure(1);
  const double area = g.box_m()[0] * g.box_m()[1];
  double inlet_flux = 0.0;  // Σ ρ u0 (u0/ε) over the inlet faces
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i)
      inlet_flux += c.gas.gas.density_kg_m3 * u0 * u0 / sim.void_fraction()[g.cell(i, j, 0)] *
                    g.cell_size_m * g.cell_size_m;
  const double expected = p_inlet * area + inlet_flux - c.gas.gas.density_kg_m3 * u0 * u0 * area;
  MESSAGE("fluid force " << fluid << " N, dp A = " << p_inlet * area
                         << " N, with the momentum flux " << expected << " N, weight " << weight
                         << " N, KE " << r.kinetic_energy_J << " J");
  CHECK(fluid == relative(expected, 0.005));
  CHECK(fluid > 0.2 * weight);  // a real load: Ergun at ε = 0.476 gives ~0.45 W here
  CHECK(fluid < weight);
  CHECK(r.kinetic_energy_J / double(n) < 1e-9);  // the bed stays at rest
}
