// The numerical guard of the coupled step (CoupledConfig::velocity_limit_m_s,
// min_void_fraction, max_kinetic_energy_per_particle_J; scene keys guard.*): each check trips on
// a state made to trip it, names its key, where (the body or the cell) and a cause, and stays
// quiet a little below its bound.
#include <doctest/doctest.h>

#include <string>

#include "core/step/coupled.hpp"
#include "tests/coupled_beds.hpp"

using namespace fictio;
using fictio::test::base_config;

namespace {
constexpr double dp = 2e-3, h = 5e-3;

CoupledConfig slow_gas() {
  CoupledConfig c = base_config({6, 6, 20}, h, 0.01);
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = dp / 2;
  c.dem.dt_s = 1e-5;
  c.dem.gravity = {0, 0, 0};
  return c;
}

// One particle in the middle of the box moving up at v; the trouble after one gas step.
std::string one_particle(const CoupledConfig& c, double v) {
  dem::ParticleStore p;
  p.add({3 * h, 3 * h, 10 * h}, dp / 2, 2500.0, {0.0, 0.0, v});
  CoupledSimulation sim(c, std::move(p), {});
  sim.step();
  return sim.trouble();
}
}  // namespace

TEST_CASE("unit: guard.max_speed trips on a particle and on a sphere faster than it") {
  CoupledConfig c = slow_gas();
  const std::string t = one_particle(c, 60.0);  // above the default 50 m/s
  CHECK(t.find("particle 0 at (") != std::string::npos);
  CHECK(t.find("guard.max_speed = 50") != std::string::npos);
  CHECK(t.find("dem.dt") != std::string::npos);  // the likely cause
  c.velocity_limit_m_s = 70.0;
  c.max_kinetic_energy_per_particle_J = 1.0;  // (its 0.019 J trips the default 0.01 J)
  CHECK(one_particle(c, 60.0).empty());

  CoupledConfig s = slow_gas();
  std::vector<dem::SphereBody> spheres{
      dem::SphereBody::make({3 * h, 3 * h, 10 * h}, 0.006, 1500, false)};
  spheres[0].velocity = {0.0, 60.0, 0.0};
  CoupledSimulation sim(s, dem::ParticleStore{}, spheres);
  sim.step();
  CHECK(sim.trouble().find("sphere 0 at (") != std::string::npos);
  CHECK(sim.trouble().find("guard.max_speed") != std::string::npos);
}

TEST_CASE("unit: guard.min_void_fraction trips on a cell below it and names the cell") {
  CoupledConfig c = slow_gas();
  c.ideal_bed_fraction = 0.6;  // ε = 0.4 everywhere
  c.min_void_fraction = 0.5;
  {
    CoupledSimulation sim(c, dem::ParticleStore{}, {});
    sim.step();
    const std::string& t = sim.trouble();
    CHECK(t.find("void fraction 0.4 in cell (0, 0, 0)") != std::string::npos);
    CHECK(t.find("guard.min_void_fraction = 0.5") != std::string::npos);
    CHECK(t.find("overlap") != std::string::npos);  // no sphere there: the contacts
  }
  c.min_void_fraction = 0.35;
  CoupledSimulation sim(c, dem::ParticleStore{}, {});
  sim.step();
  CHECK(sim.trouble().empty());
}

TEST_CASE("unit: guard.max_kinetic_energy_per_particle trips above it") {
  CoupledConfig c = slow_gas();
  // a 2 mm glass bead at 1 m/s: m = 1.05e-5 kg, KE = 5.2e-6 J
  c.max_kinetic_energy_per_particle_J = 1e-6;
  const std::string t = one_particle(c, 1.0);
  CHECK(t.find("kinetic energy per particle") != std::string::npos);
  CHECK(t.find("guard.max_kinetic_energy_per_particle = 1e-06") != std::string::npos);
  c.max_kinetic_energy_per_particle_J = 1e-5;
  CHECK(one_particle(c, 1.0).empty());
}

TEST_CASE("unit: guard.max_overlap trips on a pair and on a wall contact deeper than it") {
  CHECK(CoupledConfig{}.max_overlap == 1.0);  // the default: a particle's whole radius
  CoupledConfig c = slow_gas();
  c.max_kinetic_energy_per_particle_J = 1.0;  // the pushed pair's own energy is not the check
  c.max_overlap = 0.5;
  auto pair = [&](double overlap, const CoupledConfig& config) {
    dem::ParticleStore p;
    const double r = dp / 2, gap = 2 * r - overlap * r;  // centre distance
    p.add({3 * h, 3 * h, 10 * h}, r, 2500.0);
    p.add({3 * h + gap, 3 * h, 10 * h}, r, 2500.0);
    CoupledSimulation sim(config, std::move(p), {});
    sim.step();
    return sim.trouble();
  };
  const std::string t = pair(0.6, c);  // above 0.5
  CHECK(t.find("overlaps particle ") != std::string::npos);
  CHECK(t.find("guard.max_overlap = 0.5 ") != std::string::npos);
  CHECK(t.find("stiffness_normal") != std::string::npos);  // the likely cause
  CHECK(pair(0.4, c).empty());
  CoupledConfig loose = c;
  loose.max_overlap = 0.7;
  CHECK(pair(0.6, loose).empty());

  dem::ParticleStore on_floor;  // pressed 0.6 r into the floor (wall z0 = 4)
  on_floor.add({3 * h, 3 * h, 0.4 * dp / 2}, dp / 2, 2500.0);
  CoupledSimulation sim(c, std::move(on_floor), {});
  sim.step();
  CHECK(sim.trouble().find("overlaps wall 4 by ") != std::string::npos);
}
