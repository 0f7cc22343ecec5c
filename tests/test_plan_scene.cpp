// The scene → plan mapping of io/plan_scene (each case's plan), the summary header's pieces
// (shell quoting, nested timings, typed numbers) and the pack cache's key text.
#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "io/coupled_scene.hpp"
#include "io/dem/bed_file.hpp"
#include "io/json.hpp"
#include "io/plan_scene.hpp"
#include "io/program.hpp"
#include "io/summary.hpp"

using namespace fictio;

namespace {
const std::string kCases = std::string(FICTIO_SOURCE_DIR) + "/cases/";

Plan plan_of(const std::string& name, const std::vector<std::string>& sets = {}) {
  const io::Scene s = io::load_scene(kCases + name, sets);
  if (io::is_coupled_scene(s))
    return make_plan(io::plan_scene(io::coupled_scene(s), s.config.output));
  if (io::is_dem_scene(s)) return make_plan(io::plan_scene_dem(false));
  return make_plan(fictio::plan_scene(s.config));
}

using Ids = std::vector<std::string>;
Ids ids(const std::vector<Stage>& v) {
  Ids out;
  for (const Stage& s : v) out.push_back(s.id);
  return out;
}
}  // namespace

TEST_CASE("unit: plan scene: each case's plan") {
  SUBCASE("fixed sphere in the ideal bed: gas, steady, one fixed sphere") {
    const Plan p = plan_of("fixed_sphere_ideal.toml");
    CHECK(p.kind == "gas");
    CHECK(ids(p.setup) == Ids{"subdivision", "solids", "fractions"});
    CHECK(ids(p.step) == Ids{"beta", "gas", "exchange", "sphere_forces", "monitor", "output"});
    CHECK(p.step[1].label.find("steady") != std::string::npos);
  }
  SUBCASE("transient, without fields") {
    const Plan p = plan_of("fixed_sphere_ideal.toml",
                           {"gas.mode=transient", "run.end_time=0.1", "output.fields=false"});
    CHECK(ids(p.step) == Ids{"beta", "gas", "exchange", "sphere_forces", "monitor"});
    CHECK(p.step[1].label.find("transient") != std::string::npos);
  }
  SUBCASE("the quick bubbling bed: coupled, one moving sphere, sequential") {
    const Plan p = plan_of("bubbling_bed_sphere_quick.toml", {"time.overlap=false"});
    CHECK(p.kind == "coupled");
    CHECK(p.setup.empty());
    CHECK(p.first_step.empty());
    CHECK(ids(p.step) == Ids{"deposit", "subdivision", "fractions", "gas", "exchange",
                             "particle_forces", "sphere_forces", "dem", "monitor", "output"});
  }
  SUBCASE("overlapped (the quick scene's own): the explicit scheme starts with a sequential step") {
    const Plan p = plan_of("bubbling_bed_sphere_quick.toml");
    CHECK(!p.first_step.empty());
    CHECK(ids(p.first_step) == Ids{"deposit", "subdivision", "fractions", "gas", "exchange",
                                   "particle_forces", "sphere_forces", "dem", "monitor", "output"});
    CHECK(ids(p.step) == Ids{"deposit", "subdivision", "fractions", "gas", "dem", "exchange",
                             "particle_forces", "sphere_forces", "monitor", "output"});
  }
  SUBCASE("time.overlap_correction is used by the explicit coupling only") {
    for (const bool overlap : {false, true}) {
      const std::vector<std::string> sets{"time.overlap=" + std::string(overlap ? "true" : "false"),
                                          "time.overlap_correction=false"};
      const io::Scene s = io::load_scene(kCases + "bubbling_bed_sphere_quick.toml", sets);
      const Plan p = plan_of("bubbling_bed_sphere_quick.toml", sets);
      CHECK(io::key_used_by_plan(s, "time.overlap_correction", p) == overlap);
    }
  }
  SUBCASE("a fixed sphere in the coupled bed is subdivided once") {
    const Plan p = plan_of("bubbling_bed_sphere_quick.toml", {"sphere.fixed=true"});
    CHECK(ids(p.setup) == Ids{"subdivision"});
    CHECK(p.has("deposit"));
    CHECK(ids(p.step)[1] == "fractions");
  }
  SUBCASE("minimum fluidization: coupled, no sphere") {
    const Plan p = plan_of("min_fluidization.toml");
    CHECK(p.kind == "coupled");
    CHECK(!p.has("sphere_forces"));
    CHECK(!p.has("subdivision"));
  }
  SUBCASE("DEM alone and packing") {
    CHECK(plan_of("dem_small_bed.toml").kind == "dem");
    CHECK(make_plan(io::plan_scene_dem(true)).kind == "pack");
    CHECK(ids(plan_of("dem_small_bed.toml").step) ==
          Ids{"integration", "contact_search", "contact_forces", "monitor", "output"});
  }
}

TEST_CASE("unit: plan scene: plan_json lists every stage with its edges") {
  const Plan p = plan_of("bubbling_bed_sphere_quick.toml");
  const std::string j = io::plan_json(p, 4);
  CHECK(j.front() == '{');
  CHECK(j.back() == '}');
  CHECK(j.find("\"kind\": \"coupled\"") != std::string::npos);
  for (const Stage& s : p.step) CHECK(j.find("{\"id\": \"" + s.id + "\"") != std::string::npos);
  CHECK(j.find("\"after\": [\"deposit\", \"subdivision\"]") != std::string::npos);  // fractions
}

TEST_CASE("unit: summary header: shell quoting, timings, reals") {
  CHECK(io::shell_quote("run") == "run");
  CHECK(io::shell_quote("grid.cell_size=0.01") == "grid.cell_size=0.01");
  CHECK(io::shell_quote("grid.box=[0.1, 0.1, 0.2]") == "'grid.box=[0.1, 0.1, 0.2]'");
  CHECK(io::shell_quote("it's") == "'it'\\''s'");
  CHECK(io::shell_quote("") == "''");
  CHECK(io::shell_join({"fictio", "run", "a b.toml"}) == "fictio run 'a b.toml'");
  CHECK(io::timings_json({{"total", 2.0}, {"step", 1.5, {{"gas", 1.0}, {"beta", 0.5}}}}) ==
        "{\"total\": 2.0, \"step\": {\"total\": 1.5, \"gas\": 1.0, \"beta\": 0.5}}");
  CHECK(io::json_real(1000.0) == "1000.0");
  CHECK(io::json_real(0.25) == "0.25");
  CHECK(io::json_real(1e-20) == "1e-20");
  CHECK(io::json_real(NAN) == "null");
  CHECK(io::version_line().rfind("fictio ", 0) == 0);
}

TEST_CASE("unit: pack cache: the key holds what shapes the bed, nothing else") {
  const io::Scene s = io::load_scene(kCases + "bubbling_bed_sphere_quick.toml");
  const std::string key = io::pack_cache_key_text(s);
  for (const char* k : {"grid.box = ", "bed.particle_diameter = ", "bed.particle_density = ",
                        "bed.seed = ", "bed.particle_count = ", "dem.dt = ", "dem.walls = ",
                        "dem.periodic = ", "contact.particle_particle.stiffness_normal = ",
                        "contact.wall_z0.sphere_friction = ", "pack.loose_fraction = "})
    CHECK_MESSAGE(("\n" + key).find(std::string("\n") + k) != std::string::npos, k);
  for (const char* k : {"gas.", "sphere.", "phases.", "output.", "run.", "bed.kind", "bed.file",
                        "bed.pack_cache", "dem.steps", "fpm.", "coupling.", "time."})
    CHECK_MESSAGE(key.find(std::string("\n") + k) == std::string::npos, k);
  const std::string path = io::pack_cache_path(s, 44226);
  CHECK(path.rfind("runs/cache/bubbling_bed_sphere_quick_N44226_", 0) == 0);
  CHECK(path.size() == std::string("runs/cache/bubbling_bed_sphere_quick_N44226_").size() + 16 + 5);
  const io::Scene heavier =
      io::load_scene(kCases + "bubbling_bed_sphere_quick.toml", {"bed.particle_density=2600"});
  const io::Scene faster =
      io::load_scene(kCases + "bubbling_bed_sphere_quick.toml", {"gas.superficial_velocity=2"});
  CHECK(io::pack_cache_path(heavier, 44226) != path);
  CHECK(io::pack_cache_path(faster, 44226) == path);
  // the neighbour lists' skin moves the packed bed's last bits only: one cache for every skin
  const io::Scene other_skin =
      io::load_scene(kCases + "bubbling_bed_sphere_quick.toml", {"dem.skin=0.4"});
  CHECK(io::pack_cache_path(other_skin, 44226) == path);
}
