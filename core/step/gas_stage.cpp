#include "core/step/gas_stage.hpp"

namespace fictio {

GasAdvance advance_gas(GasSolver& gas, const DragLaw& law, const FpmParameters& fpm,
                       const Field& particle_fraction, const Field& sphere_fraction,
                       const SolidVelocityField* solid, const Field& void_fraction, Field& beta,
                       int max_outer, double tolerance) {
  GasAdvance a;
  for (int n = 0; n < max_outer; ++n) {
    if (n > 0) update_beta(gas, law, fpm, particle_fraction, sphere_fraction, solid, beta);
    a.last = gas.iterate(void_fraction, beta, solid);
    a.outer_iterations = n + 1;
    if (n + 1 >= 2 && a.last.mass_residual < tolerance) break;
  }
  return a;
}

}  // namespace fictio
