// VTK output: gas fields as ImageData (.vti, inline binary so that VTK 9.1 / ParaView 5.11
// read them with Debian 12's libexpat) indexed by a ParaView collection (.pvd).
#pragma once
#include <array>
#include <string>
#include <vector>

#include "core/step/simulation.hpp"
#include "io/vtk_file.hpp"

namespace fictio::io {

// Writes DIR/fields_<label>.vti with cell arrays (docs/output.md, "A gas run")
//   void_fraction ε [-], sphere_fraction α_s [-], particle_fraction ε_p [-],
//   gas_velocity interstitial u [m/s] (float32), pressure gauge p [Pa],
//   exchange_coefficient β_FPM [kg m^-3 s^-1],
// a coupled run's also: solids_velocity U_FPM [Eq. 15] [m/s] (float32), drag_force_density
// β (U_FPM − ũ), the force per volume the solids hand the gas [Eq. 9] [N/m^3];
// and, when iso_level > 0, DIR/void_iso_<label>.vtp: the ε = iso_level isosurface (VTK's
// flying edges on ε averaged to the grid points; bubbles and the bed's free surface).
// Returns the file names (relative; isosurface "" when not written).
struct GasOutputFiles {
  std::string fields, isosurface;
};
GasOutputFiles write_gas_output(const Simulation& sim, const std::string& dir,
                                const std::string& label, double iso_level);
// The same from the fields themselves (the coupled solver's); particle_fraction may be null,
// solids_velocity and drag_force_density are written when given. prepare_gas_output copies
// them into the file's data for write_prepared (io/vtk_file.hpp), now or on the output thread.
struct GasFieldsView {
  const Grid& grid;
  const GasSolver& gas;
  const Field& void_fraction;
  const Field& sphere_fraction;
  const Field* particle_fraction;
  const Field& beta;
  const std::array<Field, 3>* solids_velocity = nullptr;     // U_FPM [m/s]
  const std::array<Field, 3>* drag_force_density = nullptr;  // on the gas [N/m^3]
};
PreparedVtk prepare_gas_output(const GasFieldsView& view, const std::string& dir,
                               const std::string& label, double iso_level);
GasOutputFiles write_gas_output(const GasFieldsView& view, const std::string& dir,
                                const std::string& label, double iso_level);

// A .pvd collection rewritten (atomically) after each entry.
class PvdSeries {
 public:
  PvdSeries(std::string dir, std::string name) : dir_(std::move(dir)), name_(std::move(name)) {}
  void add(double time_s, const std::string& file);
  const std::vector<std::pair<double, std::string>>& entries() const { return entries_; }
  // A restarted run's collection: these entries, the file rewritten (none: the file removed).
  void reset(std::vector<std::pair<double, std::string>> entries);

 private:
  std::string dir_, name_;
  std::vector<std::pair<double, std::string>> entries_;
};

// Writes text to path through a temporary file and a rename: never half-written.
void write_file_atomically(const std::string& path, const std::string& text);

}  // namespace fictio::io
