// The DEM's energies (a diagnostic: the energy tests and summaries), apart from the step.
#include <cmath>

#include "core/dem/dem_solver.hpp"

namespace fictio::dem {

Energies DemSolver::energies() const {
  Energies e;
  e.kinetic_J = kinetic_energy();
  const Domain& dm = params_.domain;
  const ContactLaw& lpp = params_.laws(BodyKind::Particle, BodyKind::Particle);
  const ContactLaw& lps = params_.laws(BodyKind::Particle, BodyKind::Sphere);
  for (std::size_t i = 0; i < p_.size(); ++i) {
    if (p_.inv_mass[i] > 0.0)
      e.potential_J -= dot(params_.gravity, p_.position[i]) / p_.inv_mass[i];
    for (std::uint32_t k = list_.offset[i]; k < list_.offset[i + 1]; ++k) {
      const std::uint32_t j = list_.other[k];
      double delta = 0.0;
      const ContactLaw* law = &lpp;
      if (is_particle(j)) {
        delta = p_.radius[i] + p_.radius[j] - norm(dm.separation(p_.position[i], p_.position[j]));
        law = &params_.laws.particle_pair(p_.type[i], p_.type[j]);
      } else if (is_wall(j)) {
        delta = p_.radius[i] - wall_gap(p_.position[i], dm.box, int(j - kWallTag));
        law = &params_.walls[j - kWallTag].particle_law;
      } else {
        const SphereBody& b = spheres_[j - kSphereTag];
        delta = p_.radius[i] + b.radius - norm(dm.separation(p_.position[i], b.position));
        law = &lps;
      }
      if (delta > 0.0)
        e.elastic_J += 0.5 * law->kn * delta * delta + 0.5 * law->kt * norm2(list_.history[k].v());
    }
  }
  const std::size_t S = spheres_.size();
  for (std::size_t a = 0; a < S; ++a) {
    const SphereBody& A = spheres_[a];
    if (!A.fixed) e.potential_J -= A.mass * dot(params_.gravity, A.position);
    const ContactLaw& lss = params_.laws(BodyKind::Sphere, BodyKind::Sphere);
    for (std::size_t b = a + 1; b < S; ++b) {
      const double delta =
          A.radius + spheres_[b].radius - norm(dm.separation(A.position, spheres_[b].position));
      if (delta > 0.0)
        e.elastic_J +=
            0.5 * lss.kn * delta * delta + 0.5 * lss.kt * norm2(ss_history_[a * S + b].v());
    }
    for (int wl = 0; wl < kWalls; ++wl) {
      const double delta = A.radius - wall_gap(A.position, dm.box, wl);
      const ContactLaw& l = params_.walls[wl].sphere_law;
      if (dm.walls[wl] && !A.fixed && delta > 0.0)
        e.elastic_J +=
            0.5 * l.kn * delta * delta + 0.5 * l.kt * norm2(sw_history_[a * kWalls + wl].v());
    }
  }
  return e;
}

}  // namespace fictio::dem
