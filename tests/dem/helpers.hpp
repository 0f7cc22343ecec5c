// Small set-ups shared by the DEM tests.
#pragma once
#include "core/dem/dem_solver.hpp"

namespace fictio::dem::test {

inline constexpr double kD = 2.3e-3, kR = 1.15e-3, kRho = 2500.0;  // the §8.3 glass particle

inline double particle_mass(double r = kR) {
  return kRho * 4.0 / 3.0 * 3.14159265358979323846 * r * r * r;
}

inline DemParameters free_space(const ContactLaw& law, double dt, V3 box = {0.05, 0.05, 0.05}) {
  DemParameters p;
  p.domain.box = box;
  p.gravity = {0, 0, 0};
  p.dt_s = dt;
  p.skin_m = 0.5 * kD;
  for (int a = 0; a < kBodyKinds; ++a)
    for (int b = 0; b < kBodyKinds; ++b) p.laws.set(BodyKind(a), BodyKind(b), law);
  for (auto& w : p.walls) w.particle_law = w.sphere_law = law;
  return p;
}

}  // namespace fictio::dem::test
