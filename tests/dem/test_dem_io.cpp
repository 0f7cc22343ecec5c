// DEM I/O: scene keys, packed-bed files, .vtp output.
#include <doctest/doctest.h>

#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "core/dem/dem_solver.hpp"
#include "io/dem/bed_file.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/dem/particle_vtp.hpp"

using namespace fictio;

namespace {
std::string tmp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("fictio_dem_" + name);
  std::filesystem::create_directories(d);
  return d.string();
}
const std::string kSmallBed = std::string(FICTIO_SOURCE_DIR) + "/cases/dem_small_bed.toml";
}  // namespace

TEST_SUITE("dem_io") {
  TEST_CASE("DEM scene keys resolve; a gas scene is not a DEM scene") {
    const io::Scene s = io::load_scene(kSmallBed, {"contact.particle_wall.friction=0.3", "dem.periodic=xy"});
    REQUIRE(io::is_dem_scene(s));
    const io::DemScene d = io::dem_scene(s);
    CHECK(d.rain.count == 4000);
    CHECK(d.params.walls[0].particle_law.friction == doctest::Approx(0.3));
    CHECK(d.params.laws(dem::BodyKind::Particle, dem::BodyKind::Particle).friction == doctest::Approx(0.5));
    CHECK(d.params.domain.periodic[0]);
    CHECK(d.params.skin_m == doctest::Approx(1.15e-3));
    const io::Scene gas = io::load_scene(std::string(FICTIO_SOURCE_DIR) + "/cases/fixed_sphere_ideal.toml");
    CHECK_FALSE(io::is_dem_scene(gas));  // no DEM storage is ever made for it
  }
  TEST_CASE("bad DEM keys name the key") {
    auto message = [](std::vector<std::string> sets) {
      try {
        io::dem_scene(io::load_scene(kSmallBed, sets));
      } catch (const io::SceneError& e) {
        return std::string(e.what());
      }
      return std::string();
    };
    CHECK(message({"dem.walls=x0 q1"}).find("dem.walls") != std::string::npos);
    CHECK(message({"dem.dt=1e-3"}).find("dem.dt") != std::string::npos);
    CHECK(message({"bed.particle_count=100000000"}).find("bed.particle_count") != std::string::npos);
    CHECK_THROWS_AS(io::load_scene(kSmallBed, {"contact.particle_particle.restitution=0"}), io::SceneError);
  }
  TEST_CASE("packed-bed file round trip") {
    dem::ParticleStore p;
    p.add({0.01, 0.02, 0.03}, 1.15e-3, 2500.0);
    p.add({0.04, 0.05, 0.06}, 1.0e-3, 1500.0);
    const std::string path = tmp_dir("bed") + "/bed.fbed";
    io::write_bed_file(path, p, {0.15, 0.15, 0.6}, {{"seed", "7"}});
    const io::BedFile b = io::read_bed_file(path);
    REQUIRE(b.particles.size() == 2);
    CHECK(b.particles.position[1].y == 0.05);
    CHECK(b.particles.radius[1] == 1.0e-3);
    CHECK(b.particles.mass(1) == doctest::Approx(p.mass(1)).epsilon(1e-12));
    CHECK(b.box.z == 0.6);
    CHECK(b.info.at(0).second == "7");
    std::ofstream(path, std::ios::trunc) << "fictio-bed 1\nparticles 5\ndata\n";
    CHECK_THROWS(io::read_bed_file(path));
  }
  TEST_CASE(".vtp output: inline binary, one point per body with the arrays") {
    dem::DemParameters prm;
    prm.domain.box = {0.05, 0.05, 0.05};
    dem::ParticleStore p;
    p.add({0.01, 0.01, 0.01}, 1e-3, 2500, {1, 2, 3});
    p.add({0.02, 0.01, 0.01}, 1e-3, 2500);
    dem::DemSolver s(prm, std::move(p), {dem::SphereBody::make({0.03, 0.03, 0.03}, 0.01, 1000, true)});
    const std::string dir = tmp_dir("vtp");
    const std::string name = io::write_particles_vtp(s, dir, "t");
    std::ifstream f(dir + "/" + name);
    const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    CHECK(text.find("format=\"binary\"") != std::string::npos);
    CHECK(text.find("AppendedData") == std::string::npos);
    vtkNew<vtkXMLPolyDataReader> r;
    r->SetFileName((dir + "/" + name).c_str());
    r->Update();
    vtkPolyData* poly = r->GetOutput();
    REQUIRE(poly->GetNumberOfPoints() == 3);
    CHECK(poly->GetPointData()->GetArray("radius")->GetTuple1(2) == doctest::Approx(0.01));
    CHECK(poly->GetPointData()->GetArray("kind")->GetTuple1(2) == 1);
    const int i = int(poly->GetPointData()->GetArray("id")->GetTuple1(0)) == 0 ? 0 : 1;
    CHECK(poly->GetPointData()->GetArray("velocity")->GetComponent(i, 1) == doctest::Approx(2.0));
    CHECK(poly->GetPointData()->GetArray("angular_velocity") != nullptr);
  }
}
