// Small coupled beds shared by the tests of core/step.
#pragma once
#include <array>
#include <random>
#include <vector>

#include "core/step/coupled.hpp"

namespace fictio::test {

inline CoupledConfig base_config(std::array<int, 3> n, double h, double u0) {
  CoupledConfig c;
  c.grid.n = n;
  c.grid.cell_size_m = h;
  c.gas.superficial_velocity_m_s = u0;
  c.gas.velocity_relaxation = 0.9;
  c.dem.domain.box = dem::V3(c.grid.box_m());
  c.dem.domain.walls = dem::parse_walls("x0 x1 y0 y1 z0");
  for (auto& w : c.dem.walls)
    w.particle_law = w.sphere_law = dem::ContactLaw::from(800, 200, 0.9, 0.5);
  c.phases.fluidize_s = 1e9;  // no phases: the tests step by hand
  c.phases.settle_s = 0.0;
  return c;
}

// A short 3 × 3 × 10 column of 5 mm cells for particles of diameter dp: fluidized 0.01 s with u0
// ramped 0.2 → 1.2 m/s, 4 DEM sub-steps of 5e-5 s per gas step (the phase tests).
inline CoupledConfig ramp_column(double dp) {
  CoupledConfig c = base_config({3, 3, 10}, 0.005, 0.2);
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = dp / 2;
  c.dem.dt_s = 5e-5;
  c.dem_substeps = 4;
  c.phases.fluidize_s = 0.01;
  c.phases.ramp_to_m_s = 1.2;
  return c;
}

// The small beds' configuration: 5.56 mm cells, u0 = 1.4 m/s, 2.3 mm particles (d_fic = d_p/2),
// β_inside = beta_factor × β_Ergun, 4 DEM sub-steps of 7e-5 s, a skin of d_p/2.
inline CoupledConfig small_bed_config(double beta_factor, std::array<int, 3> cells, bool overlap,
                                      bool overlap_correction) {
  const double h = 5.56e-3, dp = 2.3e-3;
  CoupledConfig c = base_config(cells, h, 1.4);
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = dp / 2;
  c.fpm.beta_inside = beta_inside_from_factor(beta_factor, dp, 1.4, c.gas.gas);
  c.dem.dt_s = 7e-5;
  c.dem.skin_m = 0.5 * dp;
  c.dem_substeps = 4;
  c.overlap_dem_with_gas = overlap;
  c.overlap_correction = overlap_correction;
  return c;
}

// A small fluidized bed: particles on a jittered lattice moving at random, and a free sphere.
inline CoupledSimulation small_bed(double beta_factor, std::size_t& count, bool overlap = false,
                                   double rs = 0.008, std::array<int, 3> cells = {6, 6, 14},
                                   bool fixed_sphere = false, Schedule schedule = Schedule::Graph,
                                   bool overlap_correction = true) {
  const double dp = 2.3e-3;
  CoupledConfig c = small_bed_config(beta_factor, cells, overlap, overlap_correction);
  c.schedule = schedule;
  // particles on a jittered lattice in the lower half, moving at random, and a free sphere
  dem::ParticleStore p;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> jitter(-0.1 * dp, 0.1 * dp), speed(-0.2, 0.2);
  const dem::V3 box = c.dem.domain.box;
  const dem::V3 centre{box.x / 2, box.y / 2, 0.045};
  for (double z = 0.6 * dp; z < 0.035; z += 1.05 * dp)
    for (double y = 0.6 * dp; y < box.y - 0.6 * dp; y += 1.05 * dp)
      for (double x = 0.6 * dp; x < box.x - 0.6 * dp; x += 1.05 * dp) {
        const dem::V3 at{x + jitter(rng), y + jitter(rng), z + jitter(rng)};
        if (dem::norm(at - centre) < rs + dp) continue;
        p.add(at, dp / 2, 2500.0, {speed(rng), speed(rng), speed(rng)});
      }
  count = p.size();
  std::vector<dem::SphereBody> spheres{dem::SphereBody::make(centre, rs, 1530.0, fixed_sphere)};
  if (!fixed_sphere) {
    spheres[0].velocity = {0.05, -0.02, -0.1};
    spheres[0].omega = {0.0, 3.0, 1.0};
  }
  return CoupledSimulation(c, std::move(p), spheres);
}

}  // namespace fictio::test
