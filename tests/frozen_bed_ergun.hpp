// A converged gas run through a frozen packed bed against Ergun [Eq. 30] (Ergun 1952): the
// pressure drop between 20 % and 70 % of the bed height (away from the floor and the surface)
// and Ergun's gradient integrated over the plane means of ε there (trapezoidal), for particles
// of diameter d (a mixture: its Sauter mean) at superficial velocity u0.
#pragma once
#include <doctest/doctest.h>

#include <cmath>

#include "core/step/simulation.hpp"

namespace fictio::test {

struct ErgunComparison {
  double measured_Pa = 0.0, expected_Pa = 0.0, mid_void_fraction = 0.0;
};

inline ErgunComparison ergun_between(const Simulation& sim, double bed_height, double d, double u0,
                                     int min_layers) {
  const Grid& g = sim.config().grid;
  auto plane_mean = [&](const Field& f, int k) {
    double s = 0.0;
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) s += f[g.cell(i, j, k)];
    return s / (g.n[0] * g.n[1]);
  };
  const int k1 = int(std::ceil(0.2 * bed_height / g.cell_size_m));
  const int k2 = int(std::floor(0.7 * bed_height / g.cell_size_m));
  REQUIRE(k2 > k1 + min_layers - 1);
  const double mu = 1.81e-5, rho = 1.205;
  auto ergun = [&](double eps) {  // [Eq. 30] as a pressure gradient
    return 150.0 * mu * (1 - eps) * (1 - eps) * u0 / (eps * eps * eps * d * d) +
           1.75 * rho * (1 - eps) * u0 * u0 / (eps * eps * eps * d);
  };
  ErgunComparison c;
  for (int k = k1; k < k2; ++k)
    c.expected_Pa += 0.5 *
                     (ergun(plane_mean(sim.void_fraction(), k)) +
                      ergun(plane_mean(sim.void_fraction(), k + 1))) *
                     g.cell_size_m;
  c.measured_Pa =
      plane_mean(sim.gas().state().pressure_Pa, k1) - plane_mean(sim.gas().state().pressure_Pa, k2);
  c.mid_void_fraction = plane_mean(sim.void_fraction(), (k1 + k2) / 2);
  return c;
}

}  // namespace fictio::test
