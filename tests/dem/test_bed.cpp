// A settled small bed: rained, packed; KE below the threshold, random packing, nobody lost.
#include <doctest/doctest.h>

#include "core/dem/packing.hpp"
#include "helpers.hpp"

using namespace fictio::dem;
using namespace fictio::dem::test;

TEST_SUITE("dem_bed") {
  TEST_CASE("a small bed settles into a random packing") {
    const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
    DemParameters prm = free_space(law, 7e-5, {0.035, 0.035, 0.12});
    prm.gravity = {0, 0, -9.81};
    prm.domain.walls = {true, true, true, true, true, false};
    RainSpec rs;
    rs.count = 4000;
    rs.box = prm.domain.box;
    rs.seed = 42;
    ParticleStore p = rain(rs);
    CHECK(p.size() == 4000);
    DemSolver s(prm, std::move(p));
    PackSpec ps;
    ps.ke_per_particle_J = 1e-10;
    ps.max_steps = 12000;
    ps.final_steps = 600;
    const ContactLaw settle = ContactLaw::from(800, 200, 0.9, 0.2);  // the pack default: e = 0.9, μ = 0.2
    for (int a = 0; a < kBodyKinds; ++a)
      for (int b = 0; b < kBodyKinds; ++b) ps.settle_laws.set(BodyKind(a), BodyKind(b), settle);
    for (auto& w : ps.settle_walls) w.particle_law = w.sphere_law = settle;
    const PackResult r = pack(s, ps);
    const BedMetrics m = measure_bed(s, kD);
    MESSAGE("steps A " << r.steps_a << " B " << r.steps_b << ", KE " << m.kinetic_energy_J << " J, height "
                       << m.bed_height_m << " m, packing " << m.packing_fraction << ", rebuilds " << s.timings().rebuilds);
    CHECK(r.settled);
    CHECK(m.kinetic_energy_J / 4000 < 1e-10);
    CHECK(m.packing_fraction > 0.58);
    CHECK(m.packing_fraction < 0.64);
    CHECK(m.outside_box == 0);
    // same seed, same bed
    ParticleStore q = rain(rs);
    CHECK(q.position[1234].z == rain(rs).position[1234].z);
  }
}
