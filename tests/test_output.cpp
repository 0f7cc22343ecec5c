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
#include <stdexcept>
#include <string>
#include <vector>

#include "core/step/simulation.hpp"
#include "io/output_thread.hpp"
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

TEST_CASE("regression: a snapshot written on the output thread holds the state it was taken of") {
  const std::string src = FICTIO_SOURCE_DIR;
  const io::Scene scene = io::load_scene(
      src + "/cases/fixed_sphere_ideal.toml",
      {"grid.box=[0.1, 0.1, 0.3]", "grid.cell_size=0.01", "sphere.position=[0.05, 0.05, 0.08]",
       "bed.height=0.15", "run.max_iterations=20"});
  const auto dir = std::filesystem::temp_directory_path() / "fictio_output_thread_test";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  Simulation sim(scene.config);
  sim.run();
  // the fields as the step left them, prepared (copied), then changed before the write: the
  // next steps move on while the output thread writes
  Field eps = sim.void_fraction(), alpha = sim.sphere_fraction(), beta = sim.beta();
  const Field eps_taken = eps;
  const io::PreparedVtk file = io::prepare_gas_output(
      io::GasFieldsView{scene.config.grid, sim.gas(), eps, alpha, nullptr, beta}, dir.string(),
      "taken", 0.8);
  for (double& e : eps) e = 0.5;
  io::OutputThread writer;
  writer.submit([&] { io::write_prepared(file); });
  writer.wait();
  vtkNew<vtkXMLImageDataReader> reader;
  reader->SetFileName((dir / "fields_taken.vti").c_str());
  reader->Update();
  vtkDataArray* read = reader->GetOutput()->GetCellData()->GetArray("void_fraction");
  REQUIRE(read != nullptr);
  REQUIRE(read->GetNumberOfTuples() == vtkIdType(eps_taken.size()));
  bool same = true;
  for (vtkIdType c = 0; c < read->GetNumberOfTuples(); ++c)
    same &= read->GetTuple1(c) == eps_taken[std::size_t(c)];
  CHECK(same);
  CHECK(std::filesystem::exists(dir / "void_iso_taken.vtp"));
}

TEST_CASE("unit: the output thread runs jobs in order and throws a failure at the next wait") {
  io::OutputThread writer;
  std::vector<int> order;
  for (int j = 0; j < 5; ++j) writer.submit([&order, j] { order.push_back(j); });
  writer.wait();
  CHECK(order == std::vector<int>{0, 1, 2, 3, 4});
  // a failed write (a full disk): the jobs after it still run, the failure comes at wait()
  writer.submit([] { throw std::runtime_error("cannot write DIR/fields_0003.vti"); });
  writer.submit([&order] { order.push_back(5); });
  CHECK_THROWS_WITH_AS(writer.wait(), "cannot write DIR/fields_0003.vti", std::runtime_error);
  CHECK(order.back() == 5);
  CHECK_NOTHROW(writer.wait());  // thrown once
  // a file that cannot be written names itself, and leaves no temporary file behind
  const auto dir = std::filesystem::temp_directory_path() / "fictio_output_thread_missing";
  std::filesystem::remove_all(dir);
  Grid g;
  g.n = {2, 2, 2};
  g.cell_size_m = 0.01;
  const GasSolver gas(g, GasParameters{});
  const Field half(g.cell_count(), 0.5), zero(g.cell_count(), 0.0);
  const io::PreparedVtk bad = io::prepare_gas_output(
      io::GasFieldsView{g, gas, half, zero, nullptr, zero}, dir.string(), "x", 0.0);
  CHECK_THROWS_WITH_AS(io::write_prepared(bad), doctest::Contains("cannot write"),
                       std::runtime_error);
  CHECK_FALSE(std::filesystem::exists(dir));
}
