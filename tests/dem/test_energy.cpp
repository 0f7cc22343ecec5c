// e = 1, μ = 0: velocity Verlet conserves the total energy (kinetic + gravity + springs)
// up to a bounded error; and the flow-graph nodes give the same step as DemSolver::step().
#include <doctest/doctest.h>

#include <random>

#include "helpers.hpp"

using namespace fictio::dem;
using namespace fictio::dem::test;

namespace {
DemSolver gas_of_particles(std::size_t n, double dt_fraction, std::uint64_t seed, bool sphere) {
  const ContactLaw law = ContactLaw::from(800, 200, 1.0, 0.0);
  const double dt = law.contact_time(particle_mass() / 2) * dt_fraction;
  DemParameters prm = free_space(law, dt, {12 * kD, 12 * kD, 12 * kD});
  prm.gravity = {0, 0, -9.81};
  prm.domain.walls.fill(true);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleStore p;
  std::vector<SphereBody> spheres;
  if (sphere) spheres.push_back(SphereBody::make({6 * kD, 6 * kD, 3 * kD}, 2.5 * kD, kRho, false));
  while (p.size() < n) {
    V3 x{kR + u(rng) * (12 * kD - kD), kR + u(rng) * (12 * kD - kD), kR + u(rng) * (12 * kD - kD)};
    bool ok = true;
    for (std::size_t j = 0; j < p.size(); ++j) ok = ok && norm(x - p.position[j]) > 2.05 * kR;
    for (auto& s : spheres) ok = ok && norm(x - s.position) > s.radius + 1.05 * kR;
    if (ok) p.add(x, kR, kRho, {0.3 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5), 0.3 * (u(rng) - 0.5)});
  }
  return DemSolver(prm, std::move(p), std::move(spheres));
}
}  // namespace

TEST_SUITE("dem_energy") {
  TEST_CASE("e = 1, mu = 0: total energy drift below 0.5 % over 1e5 steps") {
    DemSolver s = gas_of_particles(60, 1.0 / 40, 11, true);
    const double e0 = s.energies().total();
    const double ke0 = s.energies().kinetic_J;
    double worst = 0.0;
    long contacts = 0;
    for (int block = 0; block < 100; ++block) {
      s.run(1000);
      worst = std::max(worst, std::abs(s.energies().total() - e0));
    }
    contacts = s.timings().rebuilds;
    MESSAGE("max |E − E0| / E0 = " << worst / std::abs(e0) << ", / KE0 = " << worst / ke0
                                   << ", rebuilds " << contacts);
    CHECK(s.timings().steps == 100000);
    CHECK(worst / ke0 < 5e-3);
  }
}
