#include "io/vtk_writer.hpp"

#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "io/vtk_file.hpp"

namespace fictio::io {

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write " + path);
    f << text;
    if (!f) throw std::runtime_error("cannot write " + path);
  }
  std::filesystem::rename(tmp, path);
}

GasOutputFiles write_gas_output(const Simulation& sim, const std::string& dir,
                                const std::string& label, double iso_level) {
  return write_gas_output(
      GasFieldsView{sim.config().grid, sim.gas(), sim.void_fraction(), sim.sphere_fraction(),
                    sim.particle_fraction().empty() ? nullptr : &sim.particle_fraction(),
                    sim.beta()},
      dir, label, iso_level);
}

PreparedVtk prepare_gas_output(const GasFieldsView& sim, const std::string& dir,
                               const std::string& label, double iso_level) {
  const Grid& g = sim.grid;
  vtkNew<vtkImageData> image;
  image->SetDimensions(g.n[0] + 1, g.n[1] + 1, g.n[2] + 1);
  image->SetSpacing(g.cell_size_m, g.cell_size_m, g.cell_size_m);
  image->SetOrigin(g.origin_m[0], g.origin_m[1], g.origin_m[2]);
  const vtkIdType nc = vtkIdType(g.cell_count());

  // scalar cell fields copied (the file may be written while the next step computes)
  auto scalar = [&](const char* name, const Field* f) {
    vtkNew<vtkDoubleArray> a;
    a->SetName(name);
    a->SetNumberOfTuples(nc);
    for (vtkIdType c = 0; c < nc; ++c) a->SetValue(c, f ? (*f)[std::size_t(c)] : 0.0);
    image->GetCellData()->AddArray(a);
  };
  scalar("void_fraction", &sim.void_fraction);
  scalar("sphere_fraction", &sim.sphere_fraction);
  scalar("particle_fraction", sim.particle_fraction);
  scalar("pressure", &sim.gas.state().pressure_Pa);
  scalar("exchange_coefficient", &sim.beta);
  vtkNew<vtkFloatArray> u;  // single precision: a viewing copy, 12 bytes per cell
  u->SetName("gas_velocity");
  u->SetNumberOfComponents(3);
  u->SetNumberOfTuples(nc);
  for (int k = 0; k < g.n[2]; ++k)
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const Vec3 v = sim.gas.cell_velocity(i, j, k);
        u->SetTuple3(vtkIdType(g.cell(i, j, k)), v[0], v[1], v[2]);
      }
  image->GetCellData()->AddArray(u);
  // the coupled run's per-direction fields as one 3-vector array each
  auto vectors = [&](const char* name, const std::array<Field, 3>& f, auto array) {
    array->SetName(name);
    array->SetNumberOfComponents(3);
    array->SetNumberOfTuples(nc);
    for (vtkIdType c = 0; c < nc; ++c)
      array->SetTuple3(c, f[0][std::size_t(c)], f[1][std::size_t(c)], f[2][std::size_t(c)]);
    image->GetCellData()->AddArray(array);
  };
  if (sim.solids_velocity) {
    vtkNew<vtkFloatArray> a;  // single precision, as gas_velocity
    vectors("solids_velocity", *sim.solids_velocity, a.Get());
  }
  if (sim.drag_force_density) {
    vtkNew<vtkDoubleArray> a;  // double: Σ × V is the exchange's balance to round-off
    vectors("drag_force_density", *sim.drag_force_density, a.Get());
  }

  PreparedVtk file;
  file.data = image.Get();
  file.dir = dir;
  file.name = "fields_" + label + ".vti";
  if (iso_level > 0.0) file.iso_level = iso_level, file.iso_name = "void_iso_" + label + ".vtp";
  return file;
}

GasOutputFiles write_gas_output(const GasFieldsView& view, const std::string& dir,
                                const std::string& label, double iso_level) {
  const PreparedVtk file = prepare_gas_output(view, dir, label, iso_level);
  write_prepared(file);
  return {file.name, file.iso_name};
}

void PvdSeries::reset(std::vector<std::pair<double, std::string>> entries) {
  entries_ = std::move(entries);
  if (entries_.empty()) {
    std::filesystem::remove(dir_ + "/" + name_ + ".pvd");
    return;
  }
  const auto last = entries_.back();
  entries_.pop_back();
  add(last.first, last.second);
}

void PvdSeries::add(double time_s, const std::string& file) {
  entries_.emplace_back(time_s, file);
  std::ostringstream o;
  o.precision(12);
  o << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (const auto& [t, f] : entries_)
    o << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << f << "\"/>\n";
  o << "  </Collection>\n</VTKFile>\n";
  write_file_atomically(dir_ + "/" + name_ + ".pvd", o.str());
}

}  // namespace fictio::io
