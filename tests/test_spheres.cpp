// Several large spheres (issue 12): cells two spheres share get α_s = Σ_j ε_sj capped at 1
// [Eq. 18], U_s the fraction-weighted rigid-body velocity [Eq. 17] and <d_FPM> the Sauter mean
// of the real and fictitious particles [Eqs. 19–22], recomputed by hand from each sphere's own
// subdivision; two free spheres of a [[sphere]] scene colliding head-on rebound with the
// scene's sphere–sphere restitution; a [[sphere]] scene resolves each sphere's keys, and bad
// per-sphere input names its file, line and key.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "core/dem/dem_solver.hpp"
#include "core/fractions/sphere_fraction.hpp"
#include "core/step/coupled.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/scene.hpp"
#include "tests/coupled_beds.hpp"
#include "tests/relative.hpp"
#include "tests/scene_files.hpp"

using namespace fictio;
using fictio::test::base_config;
using fictio::test::error_of;
using fictio::test::relative;

namespace {

constexpr double kPi = 3.14159265358979323846;

std::string write_scene(const std::string& name, const std::string& text) {
  return fictio::test::write_scene("fictio_sphere_tests", name, text);
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// A DEM scene of two free spheres in empty space heading for each other along x.
const std::string kTwoSpheres = R"([grid]
box = [0.2, 0.05, 0.05]
cell_size = 0.01

[bed]
kind = "particles"
particle_count = 1

[dem]
gravity = [0.0, 0.0, 0.0]
walls = "none"

[[sphere]]
diameter = 0.04
density = 1148.0
position = [0.05, 0.025, 0.025]
velocity = [0.1, 0.0, 0.0]
fixed = false

[[sphere]]
diameter = 0.03
density = 2463.0
position = [0.15, 0.025, 0.025]
velocity = [-0.05, 0.0, 0.0]
fixed = false
)";

}  // namespace

TEST_CASE(
    "physics: two spheres sharing cells: alpha_s = sum of eps_sj capped at 1, U_s [Eq. 17] and "
    "<d_FPM> [Eq. 22] by hand") {
  // two free spheres overlapping by 40 % of their radii' sum (a cell may hold both wholly: the
  // cap), in a bed of particles at rest around them; the state as the run starts
  const double h = 0.005, dp = 2.3e-3, r1 = 0.009, r2 = 0.007;
  CoupledConfig c = base_config({10, 6, 8}, h, 1.4);
  c.fpm.particle_diameter_m = dp;
  c.fpm.fictitious_diameter_m = dp / 2;
  c.fpm.beta_inside = beta_inside_from_factor(1000, dp, 1.4, c.gas.gas);
  c.dem.dt_s = 5e-5;
  c.dem.skin_m = 0.5 * dp;
  const dem::V3 x1{0.020, 0.015, 0.020}, x2{x1.x + 0.6 * (r1 + r2), 0.015, 0.020};
  std::vector<dem::SphereBody> spheres{dem::SphereBody::make(x1, r1, 1148.0, false),
                                       dem::SphereBody::make(x2, r2, 2463.0, false)};
  spheres[0].velocity = {0.1, -0.05, 0.2}, spheres[0].omega = {0.0, 4.0, -2.0};
  spheres[1].velocity = {-0.3, 0.0, 0.1}, spheres[1].omega = {1.0, 0.0, 3.0};
  dem::ParticleStore p;
  const dem::V3 box = c.dem.domain.box;
  for (double z = 0.6 * dp; z < box.z - 0.6 * dp; z += 1.1 * dp)
    for (double y = 0.6 * dp; y < box.y - 0.6 * dp; y += 1.1 * dp)
      for (double x = 0.6 * dp; x < box.x - 0.6 * dp; x += 1.1 * dp) {
        const dem::V3 at{x, y, z};
        if (dem::norm(at - x1) < r1 + dp / 2 || dem::norm(at - x2) < r2 + dp / 2) continue;
        p.add(at, dp / 2, 2500.0);
      }
  const CoupledSimulation sim(c, std::move(p), spheres);
  const Grid& g = sim.grid();

  // each sphere's ε_sj on its own (core/fractions, the same subdivision n)
  std::map<std::size_t, std::vector<double>> eps;  // cell → ε_s1, ε_s2
  for (std::size_t j = 0; j < 2; ++j) {
    const SphereCells sc = sphere_cells(
        g, SphereShape{spheres[j].position.array(), spheres[j].radius}, c.subdivisions);
    for (std::size_t m = 0; m < sc.size(); ++m) {
      auto& e = eps[sc.cell[m]];
      e.resize(2, 0.0);
      e[j] = sc.fraction[m];
    }
  }
  const double eps_fic = c.fpm.fictitious_fraction, d_fic = c.fpm.fictitious_diameter_m;
  const double v_p = kPi / 6 * dp * dp * dp, v_fic = kPi / 6 * d_fic * d_fic * d_fic;
  int shared = 0, capped = 0, mixed = 0;
  for (const auto& [cell, e] : eps) {
    CAPTURE(cell);
    const double sum = e[0] + e[1];
    const double alpha = sim.sphere_fraction()[cell];
    CHECK(alpha == std::min(sum, 1.0));  // [Eq. 18], capped where the spheres overlap
    if (e[0] == 0.0 || e[1] == 0.0) continue;
    ++shared;
    if (sum >= 1.0) {
      ++capped;
      CHECK(alpha == 1.0);
      CHECK(sim.beta()[cell] == c.fpm.beta_inside);  // α_s = 1: β set directly [§6]
      continue;
    }
    // [Eq. 17] U_s = Σ_j ε_sj (V_j + ω_j × (x_c − X_j)) / Σ_j ε_sj; particles at rest:
    // U_p = 0, so U_FPM = α_s ε_fic U_s / (ε_p + α_s ε_fic) [Eq. 15]
    const std::size_t i = cell % g.n[0], jy = (cell / g.n[0]) % g.n[1],
                      k = cell / (std::size_t(g.n[0]) * g.n[1]);
    const dem::V3 xc(g.cell_centre(int(i), int(jy), int(k)));
    dem::V3 us;
    for (std::size_t j = 0; j < 2; ++j)
      us += e[j] * (spheres[j].velocity + cross(spheres[j].omega, xc - spheres[j].position));
    us = (1.0 / sum) * us;
    const double ep = sim.particle_fraction()[cell];
    const double fic = sum * eps_fic;
    for (int d = 0; d < 3; ++d)
      CHECK(sim.solid_velocity().u[d][cell] ==
            doctest::Approx(fic * us[d] / (ep + fic)).epsilon(1e-13));  // m/s, ~0.1
    const double eps_gas = 1.0 - ep - fic;                              // [Eq. 8]
    CHECK(sim.void_fraction()[cell] == relative(eps_gas, 1e-12));
    if (ep <= 0.0) continue;
    ++mixed;
    // [Eqs. 19–21] the Sauter mean over the particle counts the fractions imply
    const double n_p = ep * g.cell_volume() / v_p, n_fic = fic * g.cell_volume() / v_fic;
    const double d_mean = (n_p * dp * dp * dp + n_fic * d_fic * d_fic * d_fic) /
                          (n_p * dp * dp + n_fic * d_fic * d_fic);
    CHECK(fpm_mean_diameter(ep, sum, c.fpm) == relative(d_mean, 1e-12));  // [Eq. 22]
    // β of the cell is the drag law at that ε and <d_FPM>, at the cell's slip
    const Vec3 u = sim.gas().cell_velocity(int(i), int(jy), int(k));
    double slip2 = 0.0;
    for (int d = 0; d < 3; ++d)
      slip2 += (u[d] - sim.solid_velocity().u[d][cell]) * (u[d] - sim.solid_velocity().u[d][cell]);
    const double beta = ErgunWenYu{}.beta(eps_gas, d_mean, std::sqrt(slip2), c.gas.gas);
    CHECK(sim.beta()[cell] == relative(beta, 1e-12));
  }
  MESSAGE("shared cells " << shared << ", capped " << capped << ", with particles " << mixed);
  CHECK(shared >= 8);
  CHECK(capped >= 1);
  CHECK(mixed >= 1);
}

TEST_CASE(
    "physics: two free spheres of a [[sphere]] scene colliding head-on rebound with the "
    "sphere-sphere restitution within 1 %") {
  // e = |v_after| / |v_before| of the relative normal velocity (the linear spring–dash-pot's
  // damping is set from e, docs/model.md §7; waLBerla CoefficientOfRestitutionLSD.cpp); no gas,
  // no gravity, no walls; the total momentum is kept exactly
  const std::string path = write_scene("two_free.toml", kTwoSpheres);
  for (double e : {0.9, 0.5}) {
    CAPTURE(e);
    const io::Scene s =
        io::load_scene(path, {"contact.sphere_sphere.restitution=" + std::to_string(e)});
    const io::DemScene d = io::dem_scene(s);
    REQUIRE(d.spheres.size() == 2);
    CHECK(d.spheres[0].velocity.x == 0.1);
    CHECK(d.spheres[1].velocity.x == -0.05);
    dem::DemSolver solver(d.params, dem::ParticleStore{}, d.spheres);
    const auto& b = solver.spheres();
    auto gap = [&] { return dem::norm(b[1].position - b[0].position) - b[0].radius - b[1].radius; };
    const double before = b[0].velocity.x - b[1].velocity.x;
    const double momentum = b[0].mass * b[0].velocity.x + b[1].mass * b[1].velocity.x;
    bool touched = false;
    for (long step = 0; step < 200000; ++step) {
      solver.step();
      if (gap() < 0)
        touched = true;
      else if (touched)
        break;
    }
    REQUIRE(touched);
    REQUIRE(gap() >= 0);
    const double after = b[1].velocity.x - b[0].velocity.x;
    MESSAGE("e = " << e << ": v_after / v_before = " << after / before);
    CHECK(after / before == relative(e, 0.01));
    CHECK(b[0].mass * b[0].velocity.x + b[1].mass * b[1].velocity.x == relative(momentum, 1e-12));
    CHECK(std::abs(b[0].velocity.y) + std::abs(b[0].velocity.z) < 1e-15);  // head-on: along x
  }
}

TEST_CASE("unit: a [[sphere]] scene resolves each sphere's own keys; --set addresses one") {
  const std::string path = write_scene("two.toml", kTwoSpheres);
  const io::Scene s = io::load_scene(path, {"sphere.1.density=2000", "sphere.fixed=true"});
  REQUIRE(s.sphere_count == 2);
  REQUIRE(s.config.spheres.size() == 2);
  CHECK(s.config.spheres[0].diameter_m == 0.04);
  CHECK(s.config.spheres[0].density_kg_m3 == 1148.0);
  CHECK(s.config.spheres[1].diameter_m == 0.03);
  CHECK(s.config.spheres[1].density_kg_m3 == 2000.0);
  CHECK(s.entries.at("sphere.1.density").origin == "--set sphere.1.density=2000");
  CHECK(s.entries.at("sphere.0.density").origin == path + ":15");
  CHECK(s.config.spheres[1].position_m[0] == 0.15);
  CHECK(s.config.spheres[0].velocity_m_s[0] == 0.1);
  // sphere.<leaf> is every sphere's default: the spheres' own fixed = false wins
  CHECK_FALSE(s.config.spheres[0].fixed);
  CHECK(s.entries.at("sphere.0.place").origin == "inherited from sphere.place");
  // the keys a scene resolves: each sphere's after the sphere block
  std::vector<std::string> keys;
  for (const auto& k : io::resolved_keys(s)) keys.push_back(k.key);
  const auto at = std::find(keys.begin(), keys.end(), "sphere.angular_velocity");
  REQUIRE(at + 1 < keys.end());
  CHECK(*(at + 1) == "sphere.0.diameter");
  CHECK(std::count_if(keys.begin(), keys.end(),
                      [](const std::string& k) { return k.rfind("sphere.1.", 0) == 0; }) == 7);

  // a single [sphere] is sphere 0; --set sphere.0.* addresses it
  const std::string one = write_scene("one.toml", "[sphere]\ndensity = 1200.0\n");
  const io::Scene o = io::load_scene(one, {"sphere.0.diameter=0.03"});
  REQUIRE(o.config.spheres.size() == 1);
  CHECK(o.config.spheres[0].density_kg_m3 == 1200.0);
  CHECK(o.config.spheres[0].diameter_m == 0.03);
  CHECK(io::load_scene(one, {"sphere.enabled=false"}).config.spheres.empty());
  CHECK(io::load_scene(one, {"sphere.enabled=false"}).entries.count("sphere.0.density") == 0);

  // [sphere.<j>] tables say the same as [[sphere]] (a sweep member's scene.toml uses them)
  const std::string tables = write_scene(
      "tables.toml",
      "[sphere]\ndiameter = 0.02\n[sphere.0]\nposition = [0.03, 0.075, 0.2]\n[sphere.1]\n"
      "position = [0.1, 0.075, 0.2]\ndensity = 2000.0\n");
  const io::Scene t = io::load_scene(tables);
  REQUIRE(t.config.spheres.size() == 2);
  CHECK(t.config.spheres[0].diameter_m == 0.02);
  CHECK(t.config.spheres[1].density_kg_m3 == 2000.0);
}

TEST_CASE("unit: bad per-sphere input names the file, line and key") {
  const std::string path = write_scene("two_bad.toml", kTwoSpheres);
  // overlapping at the start: sphere 1 placed into sphere 0
  std::string e = error_of(path, {"sphere.1.position=[0.07, 0.025, 0.025]"});
  CHECK(has(e, "key 'sphere.1.position'"));
  CHECK(has(e, "sphere 1 overlaps sphere 0 at the start"));
  std::string text = kTwoSpheres;
  text.replace(text.find("[0.15, 0.025"), 5, "[0.08");
  e = error_of(write_scene("overlap.toml", text));
  CHECK(has(e, "overlap.toml:23: key 'sphere.1.position'"));
  // two spheres resting on the bed surface at the same x, y
  e = error_of(path, {"sphere.place=bed-surface", "sphere.1.position=[0.06, 0.025, 0.025]"});
  CHECK(has(e, "sphere 1 overlaps sphere 0 at the start (both rest on the bed surface)"));
  // outside the box
  e = error_of(path, {"sphere.1.position=[0.19, 0.025, 0.025]"});
  CHECK(has(e, "--set sphere.1.position=[0.19, 0.025, 0.025]: key 'sphere.1.position'"));
  CHECK(has(e, "sphere outside the box (sphere 1)"));
  // a sphere left at the default position is outside this box: the default is named
  e = error_of(write_scene("three.toml", kTwoSpheres + "\n[[sphere]]\ndiameter = 0.01\n"));
  CHECK(has(e, "default: key 'sphere.position'"));
  CHECK(has(e, "sphere outside the box (sphere 2)"));
  // an unknown per-sphere key, in the file and by --set; a sphere the scene does not have
  text = kTwoSpheres;
  text.replace(text.find("density = 2463.0"), 7, "densty");
  e = error_of(write_scene("typo.toml", text));
  CHECK(has(e,
            "typo.toml:22: key 'sphere.1.densty': unknown key (did you mean 'sphere.1.density'?)"));
  e = error_of(path, {"sphere.0.colour=1"});
  CHECK(has(e, "--set sphere.0.colour=1: key 'sphere.0.colour': unknown key"));
  e = error_of(path, {"sphere.2.density=1000"});
  CHECK(has(e,
            "key 'sphere.2.density': unknown key: the scene has 2 spheres; expected sphere.0 … "
            "sphere.1"));
  e = error_of(path, {"sphere.1.density=-1"});
  CHECK(has(e, "key 'sphere.1.density': expected a value > 0"));
  // [sphere.<j>] tables with a gap
  e = error_of(
      write_scene("gap.toml", "[sphere.0]\ndiameter = 0.02\n[sphere.2]\ndiameter = 0.02\n"));
  CHECK(has(e, "gap.toml:3: key 'sphere.2': spheres are counted from 0 without gaps"));
}

TEST_CASE("unit: spheres placed at random rest on the bed surface, clear of each other, by seed") {
  // the quick bed's box, 0.07784 × 0.07784 m: a small sphere in a corner, two 30 mm ones at random
  const std::string quick =
      std::string(FICTIO_SOURCE_DIR) + "/cases/bubbling_bed_sphere_quick.toml";
  const std::string path =
      write_scene("random.toml",
                  "[bed]\nkind = \"particles\"\nparticle_count = 10\n[grid]\nbox = [0.07784, "
                  "0.07784, 0.2224]\ncell_size = 0.00556\n[[sphere]]\nplace = \"bed-surface\"\n"
                  "diameter = 0.01\nposition = [0.005, 0.005, 0.1]\n[[sphere]]\n"
                  "place = \"random\"\ndiameter = 0.03\nfixed = false\n[[sphere]]\n"
                  "place = \"random\"\ndiameter = 0.03\nfixed = false\n");
  auto placed = [&](const std::vector<std::string>& sets) {
    return io::load_scene(path, sets).config.spheres;
  };
  for (int seed : {1, 2, 3, 4, 5}) {
    CAPTURE(seed);
    const auto sp = placed({"sphere.place_seed=" + std::to_string(seed)});
    REQUIRE(sp.size() == 3);
    CHECK(sp[0].position_m[0] == 0.005);  // bed-surface: x, y as given
    for (std::size_t j = 1; j < 3; ++j) {
      CHECK(sp[j].place_on_bed);
      for (int d = 0; d < 2; ++d) {
        CHECK(sp[j].position_m[d] >= 0.015);
        CHECK(sp[j].position_m[d] <= 0.07784 - 0.015);
      }
    }
    for (std::size_t a = 0; a < 3; ++a)
      for (std::size_t b = a + 1; b < 3; ++b) {
        const double dx = sp[a].position_m[0] - sp[b].position_m[0],
                     dy = sp[a].position_m[1] - sp[b].position_m[1];
        CHECK(std::sqrt(dx * dx + dy * dy) >= 0.5 * (sp[a].diameter_m + sp[b].diameter_m));
      }
  }
  // the same seed, the same places (a sweep member's scene.toml resolves as its scene)
  CHECK(placed({})[1].position_m == placed({})[1].position_m);
  CHECK(placed({"sphere.place_seed=2"})[1].position_m != placed({})[1].position_m);
  // no room: a sphere as wide as the box
  const std::string e = error_of(quick, {"sphere.place=random", "sphere.0.diameter=0.078"});
  CHECK(has(e, "key 'sphere.place'"));
  CHECK(has(e, "sphere 0 is wider than the box"));
  const std::string full =
      error_of(path, {"sphere.2.place=random", "sphere.2.diameter=0.07"});  // beside a 30 mm one
  CHECK(has(full, "--set sphere.2.place=random: key 'sphere.2.place': no room on the bed surface"));
}
