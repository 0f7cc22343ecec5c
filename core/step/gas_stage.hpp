// The transient gas stage of one time step, the same for every plan that has one.
#pragma once
#include "core/drag/drag_law.hpp"
#include "core/fpm/fpm.hpp"
#include "core/gas/simple.hpp"

namespace fictio {

struct GasAdvance {
  GasIteration last;         // the last outer iteration
  int outer_iterations = 0;  // how many ran
};

// SIMPLEC outer iterations of one time step (after GasSolver::begin_time_step), β_FPM updated
// from the latest gas velocity before each but the first [Eqs. 10-14], until the continuity
// residual falls below `tolerance` (after at least two: the first starts from the old time
// level's fluxes) or `max_outer` ran.
GasAdvance advance_gas(GasSolver& gas, const DragLaw& law, const FpmParameters& fpm,
                       const Field& particle_fraction, const Field& sphere_fraction,
                       const SolidVelocityField* solid, const Field& void_fraction, Field& beta,
                       int max_outer, double tolerance);

}  // namespace fictio
