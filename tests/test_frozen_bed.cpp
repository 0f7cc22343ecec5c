// Gas through a frozen DEM bed: the pressure drop matches Ergun evaluated with the bed's own
// measured void fraction (plane by plane) within 5% (issue 4's frozen-bed test).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "core/dem/packing.hpp"
#include "core/step/simulation.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/scene.hpp"
#include "tests/frozen_bed_ergun.hpp"
#include "tests/relative.hpp"

using namespace fictio;
using fictio::test::relative;

TEST_CASE(
    "physics: frozen DEM bed, pressure drop equals Ergun at the bed's measured void fraction") {
  // pack 4000 glass particles (d = 2.3 mm) in a 35 mm square box, as `fictio pack` does
  const std::string src = FICTIO_SOURCE_DIR;
  const io::Scene dem_scene = io::load_scene(src + "/cases/dem_small_bed.toml", {});
  const io::DemScene d = io::dem_scene(dem_scene);
  dem::DemSolver solver(d.params, dem::rain(d.rain), d.spheres);
  const dem::PackResult packed = dem::pack(solver, d.pack);
  REQUIRE(packed.settled);
  const double bed_height = packed.metrics.bed_height_m;

  // the same box for the gas, the bed frozen and deposited onto 5 mm cells
  const double u0 = 0.5;  // m/s, below minimum fluidization of 2.3 mm glass (~1 m/s)
  io::Scene gas =
      io::load_scene(src + "/cases/fixed_sphere_ideal.toml",
                     {"sphere.enabled=false", "grid.box=[0.035, 0.035, 0.12]",
                      "grid.cell_size=0.005", "bed.particle_diameter=2.3e-3",
                      "gas.superficial_velocity=" + std::to_string(u0), "output.fields=false"});
  SimulationConfig config = gas.config;
  config.bed.kind = BedKind::Frozen;
  config.bed.file = "(in memory)";
  for (std::size_t i = 0; i < solver.particles().size(); ++i) {
    config.bed.frozen_centres_m.push_back(solver.particles().position[i].array());
    config.bed.frozen_radii_m.push_back(solver.particles().radius[i]);
  }
  Simulation sim(config);
  const RunResult r = sim.run();
  REQUIRE(r.converged);

  const fictio::test::ErgunComparison c =
      fictio::test::ergun_between(sim, bed_height, 2.3e-3, u0, 1);
  CAPTURE(c.expected_Pa);
  CAPTURE(c.mid_void_fraction);
  CHECK(c.measured_Pa == relative(c.expected_Pa, 0.05));
}

TEST_CASE("physics: frozen bed, ε_p in sphere cells capped at the packing limit 0.64 (1 - α_s)") {
  // particles on a cubic lattice (ε_p = π/6 = 0.52) through a 30 mm sphere; those overlapping it
  // are carved out, the kernel spreads the rest into the cut cells, where the cap is the packing
  // limit of the part of the cell outside the sphere (bed.max_particle_fraction = 0.64), the cap
  // of the coupled bed too. The old frozen cap (1 − ε_fic)(1 − α_s) = 0.26 (1 − α_s) took
  // away particles from cells that had room for them.
  const std::string src = FICTIO_SOURCE_DIR;
  io::Scene gas = io::load_scene(
      src + "/cases/fixed_sphere_ideal.toml",
      {"grid.box=[0.06, 0.06, 0.06]", "grid.cell_size=0.005", "bed.particle_diameter=2e-3",
       "sphere.diameter=0.03", "sphere.position=[0.03, 0.03, 0.03]", "output.fields=false"});
  SimulationConfig config = gas.config;
  REQUIRE(config.bed.max_particle_fraction == 0.64);
  config.bed.kind = BedKind::Frozen;
  config.bed.file = "(in memory)";
  const double d = 2e-3;
  for (double z = d / 2; z < 0.06; z += d)
    for (double y = d / 2; y < 0.06; y += d)
      for (double x = d / 2; x < 0.06; x += d) {
        config.bed.frozen_centres_m.push_back({x, y, z});
        config.bed.frozen_radii_m.push_back(d / 2);
      }
  auto highest_share = [](const Simulation& sim) {  // ε_p / (1 − α_s) in cells the sphere cuts
    double highest = 0.0;
    for (std::size_t c = 0; c < sim.sphere_fraction().size(); ++c) {
      const double a = sim.sphere_fraction()[c];
      if (a > 0.0 && a < 1.0) highest = std::max(highest, sim.particle_fraction()[c] / (1.0 - a));
    }
    return highest;
  };
  const double highest = highest_share(Simulation(config));
  MESSAGE("largest ε_p / (1 − α_s) in cut cells: " << highest);
  CHECK(highest > 0.4);  // above the old cap of 0.26: the lattice's 0.52 spread by the kernel
  CHECK(highest <= 0.64 * (1.0 + 1e-12));
  // a cap below what the kernel spreads binds exactly
  config.bed.max_particle_fraction = 0.3;
  CHECK(highest_share(Simulation(config)) == relative(0.3, 1e-12));
}
