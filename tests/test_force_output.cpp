// The forces in a coupled run's snapshots, read back with VTK's XML readers: the gas fields'
// solids_velocity and drag_force_density as the exchange sums it.
#include <doctest/doctest.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPolyDataReader.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "io/coupled_output.hpp"
#include "tests/coupled_beds.hpp"

using namespace fictio;
using fictio::test::small_bed;

namespace {

std::filesystem::path fresh_dir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::vector<std::string> array_names(vtkFieldData* data) {
  std::vector<std::string> names;
  for (int a = 0; a < data->GetNumberOfArrays(); ++a) names.push_back(data->GetArrayName(a));
  return names;
}

// Every tuple of a float32 3-vector array equal to the float of want(i), bit for bit.
template <class Want>
void check_float_vectors(vtkDataArray* a, vtkIdType n, Want want) {
  REQUIRE(a != nullptr);
  CHECK(a->GetDataType() == VTK_FLOAT);
  REQUIRE(a->GetNumberOfComponents() == 3);
  REQUIRE(a->GetNumberOfTuples() == n);
  vtkIdType differ = 0;
  for (vtkIdType i = 0; i < n; ++i) {
    const dem::V3 w = want(i);
    for (int d = 0; d < 3; ++d)
      if (float(a->GetComponent(i, d)) != float(w[d])) ++differ;
  }
  CHECK_MESSAGE(differ == 0, a->GetName() << ": " << differ << " components differ");
}

}  // namespace

TEST_CASE(
    "physics: the gas fields' drag_force_density summed over the cells times V is the momentum the "
    "exchange hands the gas; solids_velocity is U_FPM") {
  for (const bool overlap : {false, true}) {
    CAPTURE(overlap);
    std::size_t count = 0;
    CoupledSimulation sim = small_bed(1000.0, count, overlap);
    for (int s = 0; s < 3; ++s) sim.step();
    REQUIRE(sim.trouble().empty());
    const auto dir = fresh_dir("fictio_force_fields");
    const io::GasOutputFiles files = io::write_coupled_fields(sim, dir.string(), "f", 0.0);
    vtkNew<vtkXMLImageDataReader> reader;
    reader->SetFileName((dir / files.fields).c_str());
    reader->Update();
    vtkCellData* cells = reader->GetOutput()->GetCellData();
    const vtkIdType nc = vtkIdType(sim.grid().cell_count());
    CHECK(array_names(cells) == std::vector<std::string>{"void_fraction", "sphere_fraction",
                                                         "particle_fraction", "pressure",
                                                         "exchange_coefficient", "gas_velocity",
                                                         "solids_velocity", "drag_force_density"});
    check_float_vectors(cells->GetArray("solids_velocity"), nc, [&](vtkIdType c) {
      const auto& u = sim.solid_velocity().u;
      return dem::V3{u[0][std::size_t(c)], u[1][std::size_t(c)], u[2][std::size_t(c)]};
    });
    vtkDataArray* f = cells->GetArray("drag_force_density");
    REQUIRE(f != nullptr);
    CHECK(f->GetDataType() == VTK_DOUBLE);
    REQUIRE(f->GetNumberOfComponents() == 3);
    REQUIRE(f->GetNumberOfTuples() == nc);
    const double V = sim.grid().cell_volume();
    const ExchangeBalance& ex = sim.exchange();
    for (int d = 0; d < 3; ++d) {
      CAPTURE(d);
      double sum = 0.0, magnitude = 0.0;
      for (vtkIdType c = 0; c < nc; ++c) {
        sum += f->GetComponent(c, d) * V;
        magnitude += std::abs(f->GetComponent(c, d)) * V;
      }
      const double gained = ex.gas_gain[d] + ex.boundary_gain[d];  // whole cells [Eq. 9]
      MESSAGE("d " << d << ": sum f V " << sum << " N, gas + boundary gain " << gained
                   << " N (differ by " << sum - gained << " N), solids gain " << ex.solids_gain[d]
                   << " N");
      CHECK(std::abs(sum - gained) <= 1e-12 * magnitude);
      CHECK(std::abs(sum + ex.solids_gain[d]) <= 1e-10 * magnitude);  // what the solids lost
    }
    CHECK(std::abs(ex.gas_gain[2]) > 1e-4);  // not vacuous: the gas holds the bed up
  }
}
