// Gas through a frozen DEM bed: the pressure drop matches Ergun evaluated with the bed's own
// measured void fraction (plane by plane) within 5% (issue 4's frozen-bed test).
#include <doctest/doctest.h>

#include <cmath>
#include <string>

#include "core/dem/packing.hpp"
#include "core/step/simulation.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/scene.hpp"
#include "tests/relative.hpp"

using namespace fictio;
using fictio::test::relative;

TEST_CASE("physics: frozen DEM bed, pressure drop equals Ergun at the bed's measured void fraction") {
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
  io::Scene gas = io::load_scene(src + "/cases/fixed_sphere_ideal.toml",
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

  // plane means of ε and p between 20% and 70% of the bed height (away from floor and surface)
  const Grid& g = config.grid;
  auto plane_mean = [&](const Field& f, int k) {
    double s = 0.0;
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) s += f[g.cell(i, j, k)];
    return s / (g.n[0] * g.n[1]);
  };
  const int k1 = int(std::ceil(0.2 * bed_height / g.cell_size_m));
  const int k2 = int(std::floor(0.7 * bed_height / g.cell_size_m));
  REQUIRE(k2 > k1);
  const double mu = 1.81e-5, rho = 1.205, dp = 2.3e-3;
  auto ergun = [&](double eps) {  // [Eq. 30] as a pressure gradient, superficial velocity u0
    return 150.0 * mu * (1 - eps) * (1 - eps) * u0 / (eps * eps * eps * dp * dp) +
           1.75 * rho * (1 - eps) * u0 * u0 / (eps * eps * eps * dp);
  };
  double expected = 0.0;
  for (int k = k1; k < k2; ++k)
    expected += 0.5 * (ergun(plane_mean(sim.void_fraction(), k)) + ergun(plane_mean(sim.void_fraction(), k + 1))) *
                g.cell_size_m;
  const double measured =
      plane_mean(sim.gas().state().pressure_Pa, k1) - plane_mean(sim.gas().state().pressure_Pa, k2);
  CAPTURE(expected);
  CAPTURE(plane_mean(sim.void_fraction(), (k1 + k2) / 2));
  CHECK(measured == relative(expected, 0.05));
}
