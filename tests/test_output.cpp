// VTK output read back with VTK's own XML readers (what ParaView 5.11 uses): arrays, units'
// sizes, the .pvd index, and the ε = 0.8 isosurface at the bed's free surface.
#include <doctest/doctest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/step/simulation.hpp"
#include "io/scene.hpp"
#include "io/vtk_writer.hpp"
#include "tests/relative.hpp"

using namespace fictio;
using fictio::test::relative;

TEST_CASE("regression: fields and isosurface files read back with VTK's XML readers") {
  const std::string src = FICTIO_SOURCE_DIR;
  const io::Scene scene = io::load_scene(src + "/cases/fixed_sphere_ideal.toml",
                                         {"grid.box=[0.1, 0.1, 0.3]", "grid.cell_size=0.01",
                                          "sphere.position=[0.05, 0.05, 0.08]", "bed.height=0.15"});
  const auto dir = std::filesystem::temp_directory_path() / "fictio_output_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  io::PvdSeries series(dir.string(), "fields");
  Simulation sim(scene.config);
  const RunResult r = sim.run([&](const Simulation& s, int step, double, const std::string& label) {
    const auto files = io::write_gas_output(s, dir.string(), label, 0.8);
    series.add(step, files.fields);
  });
  REQUIRE(r.converged);

  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName((dir / "fields_final.vti").c_str());
  reader->Update();
  vtkImageData* image = reader->GetOutput();
  REQUIRE(image->GetNumberOfCells() == vtkIdType(scene.config.grid.cell_count()));
  // a gas run's arrays, in this order, and no others (the coupled ones: test_force_output.cpp)
  vtkCellData* cells = image->GetCellData();
  const std::vector<std::string> names{"void_fraction", "sphere_fraction",      "particle_fraction",
                                       "pressure",      "exchange_coefficient", "gas_velocity"};
  REQUIRE(cells->GetNumberOfArrays() == int(names.size()));
  for (int a = 0; a < int(names.size()); ++a) {
    CHECK(cells->GetArrayName(a) == names[std::size_t(a)]);
    CHECK(cells->GetArray(a)->GetNumberOfComponents() == (a == 5 ? 3 : 1));
  }
  vtkDataArray* eps = cells->GetArray("void_fraction");
  for (vtkIdType c = 0; c < eps->GetNumberOfTuples(); c += 97)
    CHECK(eps->GetTuple1(c) == doctest::Approx(sim.void_fraction()[std::size_t(c)]));
  vtkDataArray* p = cells->GetArray("pressure");
  for (vtkIdType c = 0; c < p->GetNumberOfTuples(); c += 97)
    CHECK(p->GetTuple1(c) == sim.gas().state().pressure_Pa[std::size_t(c)]);

  std::ifstream pvd(dir / "fields.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  CHECK(text.str().find("file=\"fields_final.vti\"") != std::string::npos);

  // ε = 0.8 isosurface: the bed top at z = 0.15 m (ε jumps 0.4 → 1 across it)
  vtkNew<vtkXMLPolyDataReader> iso;
  iso->SetFileName((dir / "void_iso_final.vtp").c_str());
  iso->Update();
  vtkPolyData* surface = iso->GetOutput();
  REQUIRE(surface->GetNumberOfPoints() > 0);
  double bounds[6];
  surface->GetBounds(bounds);
  CHECK(bounds[4] == relative(0.15, 0.05));
  CHECK(bounds[5] == relative(0.15, 0.05));
}
