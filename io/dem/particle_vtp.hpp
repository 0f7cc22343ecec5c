// Particles and spheres as VTK PolyData (.vtp, inline binary + zlib: readable by ParaView
// 5.11 / VTK 9.1 on Debian 12), one vertex per body, with point arrays
//   radius [m], diameter [m], velocity [m/s], angular_velocity [rad/s], kind (0 particle, 1
//   sphere), id;
// with `forces` also, single precision (float32, a viewing copy):
//   fluid_force [N]: the gas force the DEM holds over its sub-steps (ParticleStore::
//     external_force [Eq. 25]; a sphere's SphereBody::external_force [Eq. 28], 0 when fixed),
//   contact_force [N]: the sum of the body's contact forces of the last DEM sub-step.
// Show them in ParaView with the Point Gaussian representation, scale array "radius".
#pragma once
#include <string>

#include "core/dem/dem_solver.hpp"
#include "io/vtk_file.hpp"

namespace fictio::io {

// Writes DIR/particles_<label>.vtp; returns the file name (relative to DIR). prepare_…
// copies the bodies into the file's data, for write_prepared now or on the output thread.
PreparedVtk prepare_particles_vtp(const dem::DemSolver& solver, const std::string& dir,
                                  const std::string& label, bool forces = false);
std::string write_particles_vtp(const dem::DemSolver& solver, const std::string& dir,
                                const std::string& label, bool forces = false);

}  // namespace fictio::io
