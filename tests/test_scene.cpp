// Scene validation: every bad input names file:line (or the flag) and the key.
#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "io/scene.hpp"
#include "tests/relative.hpp"
#include "tests/scene_files.hpp"

using namespace fictio;
using fictio::test::error_of;
using fictio::test::relative;

namespace {
const std::string kCase = std::string(FICTIO_SOURCE_DIR) + "/cases/fixed_sphere_ideal.toml";

std::string write_scene(const std::string& name, const std::string& text) {
  return fictio::test::write_scene("fictio_scene_tests", name, text);
}

}  // namespace

TEST_CASE("unit: the fixed-sphere case resolves to the §8.2 grid") {
  const io::Scene s = io::load_scene(kCase);
  CHECK(s.config.grid.n == std::array<int, 3>{30, 30, 120});
  REQUIRE(s.config.spheres.size() == 1);
  CHECK(s.config.spheres[0].position_m[2] == doctest::Approx(0.2));
  CHECK(s.config.fpm.d_fic_over_dp == doctest::Approx(0.5));
  const DerivedParameters d = derive(s.config);
  CHECK(d.sphere_reynolds == relative(3000, 0.001));
  CHECK(d.sphere_cells_across == doctest::Approx(8));
}

TEST_CASE("unit: --set overrides any key, including ones the file leaves out") {
  const io::Scene s = io::load_scene(kCase, {"grid.cell_size=0.01", "fpm.d_fic_over_dp=1",
                                             "gas.pressure_solver=pcg", "run.min_iterations=3"});
  CHECK(s.config.grid.n == std::array<int, 3>{15, 15, 60});
  CHECK(s.config.fpm.d_fic_over_dp == 1.0);
  CHECK(s.config.gas.pressure_solver == PressureSolverKind::Pcg);
  CHECK(s.config.run.min_iterations == 3);
  CHECK(s.entries.at("grid.cell_size").origin == "--set grid.cell_size=0.01");
  CHECK(io::load_scene(kCase, {"sphere.enabled=false"}).config.spheres.empty());
}

TEST_CASE("unit: unknown key names file, line and a suggestion") {
  const std::string p =
      write_scene("unknown.toml", "[grid]\ncell_size = 0.01\n[fpm]\neps_fik = 0.7\n");
  const std::string e = error_of(p);
  CHECK(e.find("unknown.toml:4") != std::string::npos);
  CHECK(e.find("'fpm.eps_fik'") != std::string::npos);
  CHECK(e.find("did you mean 'fpm.eps_fic'") != std::string::npos);
  const std::string sec = error_of(write_scene("section.toml", "[gird]\ncell_size = 0.01\n"));
  CHECK(sec.find("unknown section") != std::string::npos);
  CHECK(sec.find("did you mean") != std::string::npos);
}

TEST_CASE("unit: wrong type") {
  const std::string e = error_of(write_scene("type.toml", "[grid]\n\ncell_size = \"big\"\n"));
  CHECK(e.find("type.toml:3") != std::string::npos);
  CHECK(e.find("'grid.cell_size'") != std::string::npos);
  CHECK(e.find("expected a number") != std::string::npos);
  const std::string v = error_of(write_scene("vec.toml", "[sphere]\nposition = [0.1, 0.2]\n"));
  CHECK(v.find("expected an array of 3 numbers") != std::string::npos);
}

TEST_CASE("unit: out-of-range values") {
  CHECK(error_of(write_scene("eps.toml", "[fpm]\neps_fic = 1.5\n"))
            .find("expected a value in (0, 1)") != std::string::npos);
  CHECK(error_of(write_scene("eps0.toml", "[fpm]\neps_fic = 0.0\n")).find("'fpm.eps_fic'") !=
        std::string::npos);
  const std::string neg = error_of(write_scene("neg.toml", "[sphere]\ndiameter = -0.04\n"));
  CHECK(neg.find("neg.toml:2") != std::string::npos);
  CHECK(neg.find("expected a value > 0") != std::string::npos);
  CHECK(error_of(write_scene("h0.toml", "[grid]\ncell_size = 0\n")).find("'grid.cell_size'") !=
        std::string::npos);
  CHECK(error_of(write_scene("mode.toml", "[gas]\nmode = \"steadyish\"\n"))
            .find("expected one of steady, transient") != std::string::npos);
}

TEST_CASE("unit: sphere outside the box") {
  const std::string e = error_of(
      write_scene("outside.toml", "[sphere]\ndiameter = 0.04\nposition = [0.01, 0.075, 0.2]\n"));
  CHECK(e.find("outside.toml:3") != std::string::npos);
  CHECK(e.find("sphere outside the box") != std::string::npos);
}

TEST_CASE("unit: cell size that does not tile the box") {
  const std::string e =
      error_of(write_scene("tile.toml", "[grid]\nbox = [0.15, 0.15, 0.6]\ncell_size = 0.007\n"));
  CHECK(e.find("tile.toml:3") != std::string::npos);
  CHECK(e.find("does not tile the box") != std::string::npos);
}

TEST_CASE("unit: non-numeric and unknown --set") {
  const std::string e = error_of(kCase, {"grid.cell_size=abc"});
  CHECK(e.find("--set grid.cell_size=abc") != std::string::npos);
  CHECK(e.find("expected a number") != std::string::npos);
  const std::string u = error_of(kCase, {"fpm.beta_inside=10"});
  CHECK(u.find("did you mean 'fpm.beta_inside_factor'") != std::string::npos);
  CHECK(error_of(kCase, {"novalue"}).find("expected key=value") != std::string::npos);
}

TEST_CASE("unit: TOML syntax error names the line") {
  const std::string e = error_of(write_scene("syntax.toml", "[grid]\ncell_size = = 0.01\n"));
  CHECK(e.find("syntax.toml:2") != std::string::npos);
}
