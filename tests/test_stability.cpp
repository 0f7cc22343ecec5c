// Hard cases decided below the coupled scenes of cases/stability/ (tests/cli_stability.sh;
// docs/stability.md): the time step at the contact-stability limit the validator allows,
// dem.dt = t_c / 3 of the particle–particle contacts (io/dem/dem_scene.cpp), and a particle
// thrown above the outlet.
// Velocity Verlet on a linear spring is stable for ω Δt < 2 (ω = sqrt(k_n / m_eff); Hairer,
// Lubich & Wanner, Geometric Numerical Integration, 2nd ed., §I.1.4, Störmer–Verlet on the
// harmonic oscillator); t_c / 3 is ω Δt ≈ π/3 ≈ 1.05, inside it. What must hold there: a bed
// of dissipative particles (e = 0.9, μ = 0.5, the §8.3 law) never gains total energy, and no
// single contact gives back more energy than it took (measured restitution below 1).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/dem/dem_solver.hpp"
#include "core/fractions/particle_deposit.hpp"
#include "core/step/coupled.hpp"
#include "tests/coupled_beds.hpp"
#include "tests/dem/helpers.hpp"

using namespace fictio::dem;
using namespace fictio::dem::test;

namespace {
// A head-on collision at ±v0 (or onto the wall x0) at Δt = t_c / steps_per_contact of the
// particle–particle law, the bodies `clear` apart at the start: the contact's phase against
// the steps. Returns the measured restitution |v_after| / |v_before| of the relative velocity.
double restitution(double e, double steps_per_contact, double clear, bool wall) {
  const ContactLaw law = ContactLaw::from(800, 200, e, 0.5);
  const double m = particle_mass(), v0 = 0.5;
  const double dt = law.contact_time(m / 2) / steps_per_contact;
  DemParameters prm = free_space(law, dt, {0.1, 0.1, 0.1});
  ParticleStore p;
  if (wall) {
    prm.domain.walls[0] = true;
    p.add({kR + clear, 0.05, 0.05}, kR, kRho, {-v0, 0, 0});
  } else {
    p.add({0.05 - kR - clear, 0.05, 0.05}, kR, kRho, {v0, 0, 0});
    p.add({0.05 + kR + clear, 0.05, 0.05}, kR, kRho, {-v0, 0, 0});
  }
  DemSolver s(prm, std::move(p));
  auto rel = [&] {
    const auto& q = s.particles();
    return wall ? q.velocity[0].x : q.velocity[1].x - q.velocity[0].x;
  };
  const double before = std::abs(rel());
  for (int k = 0; k < 400; ++k) s.step();  // the contact is over within a few steps
  return std::abs(rel()) / before;
}

// The largest measured restitution (e = 0.9) over 200 phases of the contact against the steps
double worst_restitution(double steps_per_contact, bool wall) {
  const double step = 2 * 0.5 * 3.136e-4 / steps_per_contact;  // the gap closed per step
  double hi = 0.0;
  for (int k = 0; k < 200; ++k)
    hi = std::max(hi, restitution(0.9, steps_per_contact, 1e-6 + k * step / 200, wall));
  return hi;
}
}  // namespace

TEST_CASE("stability: a dissipative bed at dem.dt = t_c/3 never gains energy") {
  // 200 particles dropped into a closed 12 d_p box with the §8.3 law (e = 0.9, μ = 0.5) at the
  // validator's limit: kinetic + gravity + spring energy can only fall (no source)
  const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
  const double dt = law.contact_time(particle_mass() / 2) / 3;
  DemParameters prm = free_space(law, dt, {12 * kD, 12 * kD, 12 * kD});
  prm.gravity = {0, 0, -9.81};
  prm.domain.walls.fill(true);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleStore p;
  while (p.size() < 200) {
    const V3 x{kR + u(rng) * 11 * kD, kR + u(rng) * 11 * kD, kR + u(rng) * 11 * kD};
    bool ok = true;
    for (std::size_t j = 0; j < p.size() && ok; ++j) ok = norm(x - p.position[j]) > 2.05 * kR;
    if (ok) p.add(x, kR, kRho, {0.3 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5)});
  }
  DemSolver s(prm, std::move(p));
  const double e0 = s.energies().total();
  double highest = -1e300;
  for (int block = 0; block < 100; ++block) {
    s.run(200);
    highest = std::max(highest, s.energies().total() - e0);
  }
  const double lost = e0 - s.energies().total();
  MESSAGE("dt = t_c/3, e = 0.9: highest E - E0 = " << highest << " J, lost " << lost << " J of "
                                                   << e0 << " J");
  CHECK(std::isfinite(lost));
  CHECK(highest <= 1e-12 * std::abs(e0));
  CHECK(lost > 0.0);
}

TEST_CASE("stability: a contact (e = 0.9) gives back no energy at the §8.3 step and at t_c/4") {
  // dem.dt = 7e-5 s of §8.3 is t_c / 4.48 of the particle–particle law
  for (double n : {4.48, 4.0})
    for (bool wall : {false, true}) {
      CAPTURE(n);
      CAPTURE(wall);
      const double e = worst_restitution(n, wall);
      MESSAGE("t_c/" << n << std::string(wall ? " particle-wall" : " particle-particle")
                     << ": largest e_eff " << e);
      CHECK(e < 1.0);
    }
}

// Finding (docs/stability.md): at the validator's limit t_c/3 a particle–particle contact of
// e = 0.9 can give back more energy than it took, e_eff up to 1.06 depending on where in a
// step it begins (t_c/3.5: 1.017; t_c/4: 0.988). Marked should_fail: it reports when a change
// of the limit or of the step makes it pass, and then the mark goes.
TEST_CASE("stability: a contact (e = 0.9) gives back no energy at dem.dt = t_c/3" *
          doctest::should_fail()) {
  const double pp = worst_restitution(3.0, false), pw = worst_restitution(3.0, true);
  MESSAGE("t_c/3: largest e_eff particle-particle " << pp << ", particle-wall " << pw);
  CHECK(pw < 1.0);
  CHECK(pp < 1.0);
}

TEST_CASE("stability: a particle above the outlet is outside the gas: no volume, no gas force") {
  // before the fix, cic_stencil clamped it into the top cell layer: particles thrown out of
  // an open-topped bed at u0 = 4 m/s piled there in the gas's view until ε fell below
  // guard.min_void_fraction (cases/stability/high_inflow.toml, open: trouble at gas step 228)
  const double h = 5e-3, dp = 2e-3;
  fictio::CoupledConfig c = fictio::test::base_config({4, 4, 6}, h, 1.0);
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = dp / 2;
  c.dem.dt_s = 1e-5;
  const double top = 6 * h;
  ParticleStore p;
  p.add({2 * h, 2 * h, top + 0.6 * dp}, dp / 2, 2500.0, {0.0, 0.0, 1.0});  // above the outlet
  p.add({2 * h, 2 * h, top - 0.6 * dp}, dp / 2, 2500.0, {0.0, 0.0, 1.0});  // just below it
  fictio::CoupledSimulation sim(c, std::move(p), {});
  const double vp = 4.0 / 3.0 * 3.14159265358979323846 * std::pow(dp / 2, 3);
  double solids = 0.0;
  for (double e : sim.particle_fraction()) solids += e * sim.grid().cell_volume();
  CHECK(solids == doctest::Approx(vp).epsilon(1e-12));  // the one inside, all of it
  sim.step();
  REQUIRE(sim.trouble().empty());
  const auto& q = sim.dem().particles();
  for (std::size_t i = 0; i < q.size(); ++i) {
    CAPTURE(q.position[i].z);
    if (q.position[i].z > top)
      CHECK(norm(q.external_force[i]) == 0.0);  // ballistic: only gravity and contacts
    else
      CHECK(norm(q.external_force[i]) > 0.0);  // drag and pressure of its cells
  }
}
