// The forces in a coupled run's snapshots, read back with VTK's XML readers: particles.vtp's
// opt-in fluid_force and contact_force (float32) as the DEM holds them, the gas fields'
// solids_velocity and drag_force_density as the exchange sums it, and the run unchanged by them.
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
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "io/coupled_output.hpp"
#include "io/dem/particle_vtp.hpp"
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
    "regression: particles.vtp's fluid_force and contact_force are the DEM's external_force and "
    "contact forces in float32; without output.particle_forces the arrays are as before") {
  for (const bool overlap : {false, true}) {
    CAPTURE(overlap);
    std::size_t count = 0;
    CoupledSimulation sim = small_bed(1000.0, count, overlap);
    for (int s = 0; s < 3; ++s) sim.step();
    REQUIRE(sim.trouble().empty());
    const auto dir = fresh_dir("fictio_force_output");
    io::write_particles_vtp(sim.dem(), dir.string(), "on", true);
    io::write_particles_vtp(sim.dem(), dir.string(), "off", false);

    const dem::ParticleStore& p = sim.dem().particles();
    const auto& spheres = sim.dem().spheres();
    const vtkIdType n = vtkIdType(p.size()), total = n + vtkIdType(spheres.size());
    REQUIRE(n == vtkIdType(count));
    vtkNew<vtkXMLPolyDataReader> on;
    on->SetFileName((dir / "particles_on.vtp").c_str());
    on->Update();
    vtkPointData* pd = on->GetOutput()->GetPointData();
    REQUIRE(on->GetOutput()->GetNumberOfPoints() == total);
    auto body = [&](vtkIdType i, auto of_particle, auto of_sphere) {
      return i < n ? of_particle(std::size_t(i)) : of_sphere(spheres[std::size_t(i - n)]);
    };
    check_float_vectors(pd->GetArray("fluid_force"), total, [&](vtkIdType i) {
      return body(
          i, [&](std::size_t k) { return p.external_force[k]; },
          [](const dem::SphereBody& b) { return b.external_force; });
    });
    check_float_vectors(pd->GetArray("contact_force"), total, [&](vtkIdType i) {
      return body(
          i, [&](std::size_t k) { return p.force[k]; },
          [](const dem::SphereBody& b) { return b.force; });
    });
    // not vacuous: the gas pushes every particle, most particles touch another
    std::size_t pushed = 0, touching = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      pushed += dem::norm(p.external_force[i]) > 0.0;
      touching += dem::norm(p.force[i]) > 0.0;
    }
    CHECK(pushed == p.size());
    CHECK(touching > p.size() / 2);
    CHECK(dem::norm(spheres[0].external_force) > 0.0);  // the free sphere's load [Eq. 28]

    const std::vector<std::string> before{"radius",           "diameter", "velocity",
                                          "angular_velocity", "kind",     "id"};
    auto with = before;
    with.insert(with.end(), {"fluid_force", "contact_force"});
    CHECK(array_names(pd) == with);
    vtkNew<vtkXMLPolyDataReader> off;
    off->SetFileName((dir / "particles_off.vtp").c_str());
    off->Update();
    CHECK(array_names(off->GetOutput()->GetPointData()) == before);
    CHECK(std::filesystem::file_size(dir / "particles_off.vtp") <
          std::filesystem::file_size(dir / "particles_on.vtp"));
  }
}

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

TEST_CASE("regression: a run writing every array at every step keeps the same bits") {
  auto run = [](bool write) {
    std::size_t count = 0;
    CoupledSimulation sim = small_bed(1000.0, count, false);
    const auto dir = fresh_dir("fictio_force_bits");
    int written = 0;
    if (write)
      sim.set_output(
          [&](const StepRecord&) {
            const std::string label = std::to_string(written++);
            io::write_coupled_fields(sim, dir.string(), label, 0.8);
            io::write_particles_vtp(sim.dem(), dir.string(), label, true);
          },
          true);
    std::vector<double> out;
    for (int s = 0; s < 4; ++s) {
      const StepRecord r = sim.step();
      REQUIRE(sim.trouble().empty());
      out.push_back(r.kinetic_energy_J);
      for (int d = 0; d < 3; ++d)
        out.push_back(r.spheres[0].position[d]), out.push_back(r.spheres[0].fluid_force[d]),
            out.push_back(r.spheres[0].contact_force[d]);
    }
    const auto& p = sim.dem().particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int d = 0; d < 3; ++d) out.push_back(p.position[i][d]), out.push_back(p.velocity[i][d]);
    for (double x : sim.gas().state().pressure_Pa) out.push_back(x);
    CHECK(written == (write ? 4 : 0));
    return out;
  };
  const auto quiet = run(false), writing = run(true);
  REQUIRE(quiet.size() > 1000);
  CHECK(quiet.size() == writing.size());
  CHECK(std::memcmp(quiet.data(), writing.data(), quiet.size() * sizeof(double)) == 0);
}
