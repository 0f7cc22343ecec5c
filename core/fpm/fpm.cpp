#include "core/fpm/fpm.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cmath>

namespace fictio {

double beta_inside_from_factor(double factor, double particle_diameter_m,
                               double superficial_velocity_m_s, const GasProperties& gas) {
  const double re =
      gas.density_kg_m3 * superficial_velocity_m_s * particle_diameter_m / gas.viscosity_Pa_s;
  return factor * beta_ergun(0.4, particle_diameter_m, re, gas);
}

double fpm_mean_diameter(double particle_fraction, double sphere_fraction,
                         const FpmParameters& fpm) {
  const double fic = sphere_fraction * fpm.fictitious_fraction;
  const double solid = particle_fraction + fic;
  assert(solid > 0.0);
  return solid / (particle_fraction / fpm.particle_diameter_m + fic / fpm.fictitious_diameter_m);
}

double fpm_beta(const DragLaw& law, const FpmParameters& fpm, const GasProperties& gas,
                double particle_fraction, double sphere_fraction, double slip_m_s) {
  if (sphere_fraction >= 1.0) return fpm.beta_inside;                  // α_s = 1
  if (particle_fraction <= 0.0 && sphere_fraction <= 0.0) return 0.0;  // gas only
  const double eps = fpm_void_fraction(particle_fraction, sphere_fraction, fpm.fictitious_fraction);
  const double d = fpm_mean_diameter(particle_fraction, sphere_fraction, fpm);
  return drag_beta(law, eps, d, slip_m_s, gas);
}

void update_void_fraction(const Field& particle_fraction, const Field& sphere_fraction,
                          double fictitious_fraction, Field& void_fraction) {
  tbb::parallel_for(std::size_t(0), void_fraction.size(), [&](std::size_t c) {
    void_fraction[c] = fpm_void_fraction(particle_fraction.empty() ? 0.0 : particle_fraction[c],
                                         sphere_fraction[c], fictitious_fraction);
  });
}

void update_beta(const GasSolver& gas_solver, const DragLaw& law, const FpmParameters& fpm,
                 const Field& particle_fraction, const Field& sphere_fraction,
                 const SolidVelocityField* solid, Field& beta) {
  const Grid& g = gas_solver.grid();
  const GasProperties& gas = gas_solver.params().gas;
  tbb::parallel_for(tbb::blocked_range<int>(0, g.n[2]), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k < r.end(); ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          const std::size_t c = g.cell(i, j, k);
          Vec3 slip = gas_solver.cell_velocity(i, j, k);
          if (solid)
            for (int d = 0; d < 3; ++d) slip[d] -= solid->u[d][c];
          const double speed = std::sqrt(slip[0] * slip[0] + slip[1] * slip[1] + slip[2] * slip[2]);
          const double ep = particle_fraction.empty() ? 0.0 : particle_fraction[c];
          if (fpm.local_diameter && (*fpm.local_diameter)[c] > 0.0) {  // [Eq. 22], local d_32
            FpmParameters here = fpm;
            here.particle_diameter_m = (*fpm.local_diameter)[c];
            beta[c] = fpm_beta(law, here, gas, ep, sphere_fraction[c], speed);
          } else {
            beta[c] = fpm_beta(law, fpm, gas, ep, sphere_fraction[c], speed);
          }
        }
  });
}

double max_uz_fully_inside(const GasSolver& gas_solver, const SphereCells& cells) {
  const Grid& g = gas_solver.grid();
  double best = 0.0;
  bool any = false;
  for (std::size_t m = 0; m < cells.size(); ++m) {
    if (cells.fraction[m] < 1.0) continue;
    const std::size_t c = cells.cell[m];
    const double uz = gas_solver.cell_velocity(int(c % g.n[0]), int((c / g.n[0]) % g.n[1]),
                                               int(c / (std::size_t(g.n[0]) * g.n[1])))[2];
    best = any ? std::max(best, uz) : uz;
    any = true;
  }
  return best;
}

}  // namespace fictio
