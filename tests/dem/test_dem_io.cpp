// DEM I/O: scene keys, packed-bed files, .vtp output.
#include <doctest/doctest.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkXMLPolyDataReader.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <string>

#include "core/dem/dem_solver.hpp"
#include "helpers.hpp"
#include "io/dem/bed_file.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/dem/particle_vtp.hpp"
#include "tests/relative.hpp"

using namespace fictio;
using fictio::test::relative;

namespace {
std::string tmp_dir(const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / ("fictio_dem_" + name);
  std::filesystem::create_directories(d);
  return d.string();
}
const std::string kSmallBed = std::string(FICTIO_SOURCE_DIR) + "/cases/dem_small_bed.toml";

// The small-bed scene with `extra` TOML appended.
std::string small_bed_with(const std::string& name, const std::string& extra) {
  std::ifstream in(kSmallBed);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string path = tmp_dir("scenes") + "/" + name;
  std::ofstream(path) << text << "\n" << extra;
  return path;
}
std::string scene_error(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    io::dem_scene(io::load_scene(path, sets));
  } catch (const io::SceneError& e) {
    return e.what();
  }
  return "";
}

// Histories keyed by pair (a < b for particle pairs; ξ turned to be seen from a).
std::map<std::pair<std::uint32_t, std::uint32_t>, dem::F3> by_pair(
    const std::vector<dem::ContactHistory>& h) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, dem::F3> out;
  for (const auto& r : h)
    if (dem::is_particle(r.b) && r.b < r.a)
      out[{r.b, r.a}] = dem::F3{-r.xi.x, -r.xi.y, -r.xi.z};
    else
      out[{r.a, r.b}] = r.xi;
  return out;
}
}  // namespace

TEST_SUITE("dem_io") {
  TEST_CASE("DEM scene keys resolve; a gas scene is not a DEM scene") {
    const io::Scene s =
        io::load_scene(kSmallBed, {"contact.particle_wall.friction=0.3", "dem.periodic=xy"});
    REQUIRE(io::is_dem_scene(s));
    const io::DemScene d = io::dem_scene(s);
    CHECK(d.rain.count == 4000);
    CHECK(d.params.walls[0].particle_law.friction == doctest::Approx(0.3));
    CHECK(d.params.laws(dem::BodyKind::Particle, dem::BodyKind::Particle).friction ==
          doctest::Approx(0.5));
    CHECK(d.params.domain.periodic[0]);
    CHECK(d.params.skin_m == doctest::Approx(1.15e-3));
    const io::Scene gas =
        io::load_scene(std::string(FICTIO_SOURCE_DIR) + "/cases/fixed_sphere_ideal.toml");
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
    // a per-wall law too stiff for the step: t_c ≈ π sqrt(m / k_n) = 4.0e-5 s < 3 dt
    // at k_n = 1e5
    const std::string stiff = message({"contact.wall_z0.stiffness_normal=1e5"});
    CHECK(stiff.find("dem.dt") != std::string::npos);
    CHECK(stiff.find("contact.wall_z0") != std::string::npos);
    CHECK(message({"contact.wall_z1.stiffness_normal=1e5", "dem.walls=x0 x1 y0 y1 z0"})
              .empty());  // z1 off
    CHECK(message({"bed.particle_count=100000000"}).find("bed.particle_count") !=
          std::string::npos);
    CHECK_THROWS_AS(io::load_scene(kSmallBed, {"contact.particle_particle.restitution=0"}),
                    io::SceneError);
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
    CHECK(b.particles.mass(1) == relative(p.mass(1), 1e-12));
    CHECK(b.box.z == 0.6);
    CHECK(b.info.at(0).second == "7");
    std::ofstream(path, std::ios::trunc) << "fictio-bed 1\nparticles 5\ndata\n";
    CHECK_THROWS(io::read_bed_file(path));
  }
  TEST_CASE("per-wall contact laws: [contact.wall_z0] overrides, key by key; the rest inherits") {
    const std::string path = small_bed_with("wall_z0.toml",
                                            "[contact.wall_z0]\nfriction = 0.1\n\n"
                                            "[contact.wall_x1]\nsphere_restitution = 0.5\n"
                                            "sphere_stiffness_normal = 1500.0\n");
    const io::Scene s = io::load_scene(path, {"contact.particle_wall.stiffness_tangential=250"});
    const io::DemScene d = io::dem_scene(s);
    const auto& w = d.params.walls;
    CHECK(w[4].particle_law.friction == doctest::Approx(0.1));
    for (int k : {0, 1, 2, 3, 5}) CHECK(w[k].particle_law.friction == doctest::Approx(0.5));
    CHECK(w[4].particle_law.kn == 800.0);  // inherited from contact.particle_wall
    CHECK(w[4].particle_law.kt == 250.0);  // inherits the general key's resolved value
    CHECK(w[4].particle_law.restitution == doctest::Approx(0.9));
    CHECK(w[4].sphere_law.friction ==
          doctest::Approx(0.5));  // particle keys leave sphere_wall alone
    CHECK(w[1].sphere_law.restitution == doctest::Approx(0.5));
    CHECK(w[1].sphere_law.kn == 1500.0);
    CHECK(w[1].sphere_law.kt == 200.0);
    CHECK(w[1].particle_law.restitution == doctest::Approx(0.9));
    CHECK(w[0].sphere_law.restitution == doctest::Approx(0.9));
    CHECK(w[1].sphere_law.damping_factor <
          w[0].sphere_law.damping_factor * 10);  // derived values set
    CHECK(w[1].sphere_law.damping_factor > w[0].sphere_law.damping_factor);
    CHECK(d.pack.settle_walls[4].particle_law.kt == 250.0);  // packing keeps the wall's springs
    CHECK(s.entries.at("contact.wall_z0.friction").origin.find("wall_z0.toml") !=
          std::string::npos);
    CHECK(s.entries.at("contact.wall_z0.stiffness_tangential").origin ==
          "inherited from contact.particle_wall.stiffness_tangential");
    // the coupled scene takes the DEM parameters, walls included
    const io::Scene c = io::load_scene(path, {"coupling.enabled=true"});
    CHECK(io::dem_scene(c).params.walls[4].particle_law.friction == doctest::Approx(0.1));
  }
  TEST_CASE("bad per-wall keys name the file, line and key") {
    const std::string bad =
        small_bed_with("wall_bad.toml", "[contact.wall_y0]\nstiffness_normal = -5.0\n");
    const std::string e = scene_error(bad);
    CHECK(e.find("wall_bad.toml:") != std::string::npos);
    CHECK(e.find("'contact.wall_y0.stiffness_normal'") != std::string::npos);
    CHECK(e.find("expected a value > 0") != std::string::npos);
    const std::string e2 = scene_error(kSmallBed, {"contact.wall_z0.sphere_restitution=1.5"});
    CHECK(e2.find("'contact.wall_z0.sphere_restitution'") != std::string::npos);
    CHECK(e2.find("(0, 1]") != std::string::npos);
    const std::string typo =
        scene_error(small_bed_with("wall_typo.toml", "[contact.wall_z0]\nfricton = 0.1\n"));
    CHECK(typo.find("did you mean 'contact.wall_z0.friction'") != std::string::npos);
    const std::string sec =
        scene_error(small_bed_with("wall_sec.toml", "[contact.wall_z9]\nfriction = 0.1\n"));
    CHECK(sec.find("unknown section") != std::string::npos);
    CHECK(sec.find("did you mean 'contact.wall_z0'") != std::string::npos);
  }
  TEST_CASE("packed-bed file: contact histories round trip into a new solver") {
    // a little pile settled on z0 under friction: tangential springs on pairs and walls
    using namespace dem::test;
    const dem::ContactLaw law = dem::ContactLaw::from(800, 200, 0.5, 0.5);
    dem::DemParameters prm = free_space(law, 5e-5, {0.012, 0.012, 0.03});
    prm.gravity = {0, 0, -9.81};
    for (int w = 0; w < 5; ++w) prm.domain.walls[w] = true;
    dem::ParticleStore p;
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.3, 0.3);
    for (int k = 0; k < 60; ++k)
      p.add({(1.5 + k % 4 + u(rng)) * kD, (1.5 + (k / 4) % 4 + u(rng)) * kD,
             (1.0 + k / 16) * 1.2 * kD},
            kR, kRho);
    dem::DemSolver a(prm, std::move(p));
    a.run(3000);
    const std::vector<dem::ContactHistory> recs = a.contact_histories();
    REQUIRE(recs.size() > 60);
    // reversed store order on file (ids kept): other owners of the pairs in the new solver
    dem::ParticleStore q = a.particles();
    std::vector<std::uint32_t> reverse(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) reverse[i] = std::uint32_t(q.size() - 1 - i);
    q.permute(reverse);
    const std::string path = tmp_dir("bed") + "/histories.fbed";
    io::write_bed_file(path, q, prm.domain.box, {{"seed", "3"}}, recs);
    io::BedFile b = io::read_bed_file(path);
    REQUIRE(b.histories.size() == recs.size());
    CHECK(b.info.size() == 1);  // the histories line is not an info line
    // expected: a's records with ids renamed to record numbers
    std::vector<std::uint32_t> record(q.size());
    for (std::size_t i = 0; i < q.size(); ++i) record[q.id[i]] = std::uint32_t(i);
    std::vector<dem::ContactHistory> expected = recs;
    io::renumber_histories(expected, record);
    dem::DemSolver fresh(prm, std::move(b.particles));
    CHECK(fresh.set_contact_histories(b.histories) == recs.size());
    const std::vector<dem::ContactHistory> got = fresh.contact_histories();
    CHECK(got.size() == recs.size());
    const auto want = by_pair(expected), have = by_pair(got);
    REQUIRE(have.size() == want.size());
    std::size_t equal = 0, walls = 0, swapped = 0;
    for (const auto& [key, xi] : want) {
      const auto it = have.find(key);
      if (it != have.end() && it->second.x == xi.x && it->second.y == xi.y && it->second.z == xi.z)
        ++equal;
      walls += dem::is_wall(key.second);
    }
    for (const auto& r : expected)
      for (const auto& g : got) swapped += dem::is_particle(r.b) && g.a == r.b && g.b == r.a;
    MESSAGE(recs.size() << " histories (" << walls << " on walls, " << swapped
                        << " pairs with the other owner)");
    CHECK(equal == want.size());
    CHECK(walls > 0);
    CHECK(swapped > 0);
    // the same elastic energy, and the initial forces include the springs
    CHECK(fresh.energies().elastic_J == relative(a.energies().elastic_J, 1e-9));
    dem::ParticleStore bare = io::read_bed_file(path).particles;
    dem::DemSolver without(prm, std::move(bare));
    double df = 0.0;
    for (std::size_t i = 0; i < fresh.particles().size(); ++i)
      df = std::max(df, dem::norm(fresh.particles().force[i] - without.particles().force[i]));
    CHECK(df > 0.0);
    // records naming particles or bodies not in the list are dropped
    const std::vector<dem::ContactHistory> odd = {expected.front(),
                                                  {999, 0, {1e-6f, 0.f, 0.f}},
                                                  {0, 998, {1e-6f, 0.f, 0.f}},
                                                  {0, dem::kSphereTag + 3, {1e-6f, 0.f, 0.f}}};
    dem::DemSolver other(prm, io::read_bed_file(path).particles);
    CHECK(other.set_contact_histories(odd) == 1);
  }
  TEST_CASE("packed-bed file: an old file (no histories) loads; bad sections are refused") {
    const std::string path = tmp_dir("bed") + "/old.fbed";
    {
      std::ofstream f(path, std::ios::binary);
      f << "fictio-bed 1\nparticles 2\nbox 0.15 0.15 0.6\nseed 7\ndata\n";
      const double rec[10] = {0.01, 0.02, 0.03, 1.15e-3, 2500.0, 0.04, 0.05, 0.06, 1.0e-3, 1500.0};
      f.write(reinterpret_cast<const char*>(rec), sizeof rec);
    }
    const io::BedFile b = io::read_bed_file(path);
    CHECK(b.particles.size() == 2);
    CHECK(b.histories.empty());
    CHECK(b.info.size() == 1);
    dem::DemParameters prm;
    dem::DemSolver s(prm, b.particles);
    CHECK(s.set_contact_histories(b.histories) == 0);
    // written without histories: no section (the old layout)
    const std::string again = tmp_dir("bed") + "/again.fbed";
    io::write_bed_file(again, b.particles, b.box, b.info);
    std::ifstream f1(path, std::ios::binary), f2(again, std::ios::binary);
    const std::string t1((std::istreambuf_iterator<char>(f1)), {}),
        t2((std::istreambuf_iterator<char>(f2)), {});
    CHECK(t2.find("histories") == std::string::npos);
    CHECK(t2.size() == t2.find("data\n") + 5 + 10 * sizeof(double) + 2);  // + 2 species bytes
    // a history section shorter than announced, or naming a particle past the end
    std::ofstream(path, std::ios::app | std::ios::binary) << "x";
    std::string t = t1;
    t.insert(t.find("data\n"), "histories 1\n");
    std::ofstream(path, std::ios::trunc | std::ios::binary) << t;
    CHECK_THROWS(io::read_bed_file(path));
    const dem::ContactHistory bad{0, 7, {0.f, 0.f, 0.f}};
    std::ofstream(path, std::ios::app | std::ios::binary)
        .write(reinterpret_cast<const char*>(&bad), sizeof bad);
    CHECK_THROWS(io::read_bed_file(path));
    // renaming: removed particles drop their records, walls keep their tags
    std::vector<dem::ContactHistory> h = {
        {0, 1, {}}, {1, 2, {}}, {2, dem::kWallTag + 4, {}}, {2, 0, {}}};
    io::renumber_histories(h, {0, io::kRemoved, 1});
    REQUIRE(h.size() == 2);
    CHECK(h[0].a == 1);
    CHECK(h[0].b == dem::kWallTag + 4);
    CHECK((h[1].a == 1 && h[1].b == 0));
  }
  TEST_CASE(".vtp output: inline binary, one point per body with the arrays") {
    dem::DemParameters prm;
    prm.domain.box = {0.05, 0.05, 0.05};
    dem::ParticleStore p;
    p.add({0.01, 0.01, 0.01}, 1e-3, 2500, {1, 2, 3});
    p.add({0.02, 0.01, 0.01}, 1e-3, 2500);
    dem::DemSolver s(prm, std::move(p),
                     {dem::SphereBody::make({0.03, 0.03, 0.03}, 0.01, 1000, true)});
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
