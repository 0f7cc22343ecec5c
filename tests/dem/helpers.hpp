// Small set-ups shared by the DEM tests.
#pragma once
#include "core/dem/dem_solver.hpp"
#include "core/dem/packing.hpp"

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

// N particles rained loosely (φ_0 0.35) into the box, to be stepped into a bed.
inline ParticleStore rain_loose(const V3& box, std::size_t count, std::uint64_t seed,
                                double speed_m_s = 0.05) {
  RainSpec rs;
  rs.count = count;
  rs.box = box;
  rs.loose_fraction = 0.35;
  rs.speed_m_s = speed_m_s;
  rs.seed = seed;
  return rain(rs);
}

// Particle i made 0.8 d at the same density (a second size).
inline void shrink(ParticleStore& p, std::size_t i) {
  p.radius[i] *= 0.8;
  p.inv_mass[i] /= 0.512;
  p.inv_inertia[i] /= 0.512 * 0.64;
}

// The particles that do not overlap the sphere (a sphere carved free of the bed).
inline ParticleStore carved(const ParticleStore& p, const SphereBody& s) {
  ParticleStore q;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (norm(p.position[i] - s.position) > s.radius + p.radius[i])
      q.add_copy(p, i, p.position[i], p.velocity[i]);
  return q;
}

}  // namespace fictio::dem::test
