// The key list of `fictio keys` against the validator: every key is accepted with its
// default, each range's words are what its check accepts, each check made elsewhere refuses on
// its key.
#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "io/coupled_scene.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/plan_scene.hpp"
#include "io/scene.hpp"

using namespace fictio;

namespace {
const std::string kSrc = FICTIO_SOURCE_DIR;
const std::string kFixed = kSrc + "/cases/fixed_sphere_ideal.toml";
const std::string kQuick = kSrc + "/cases/bubbling_bed_sphere_quick.toml";

std::string empty_scene() {
  const auto path = std::filesystem::temp_directory_path() / "fictio_keys_empty.toml";
  std::ofstream(path) << "# every key at its default\n";
  return path.string();
}

// The error of loading a scene and, for DEM and coupled scenes, reading their DEM part (and for
// coupled scenes the keys their plan refuses).
std::string error_of(const std::string& path, const std::vector<std::string>& sets) {
  try {
    const io::Scene s = io::load_scene(path, sets);
    if (io::is_coupled_scene(s)) {
      const io::CoupledScene cs = io::coupled_scene(s);
      (void)io::unused_key_warnings(s, make_plan(io::plan_scene(cs, s.config.output)));
    } else if (io::is_dem_scene(s))
      (void)io::dem_scene(s);
  } catch (const io::SceneError& e) {
    return e.what();
  }
  return "";
}

std::string number(double x, bool integer) {
  if (integer) return std::to_string(std::llround(x));
  std::ostringstream o;
  o.precision(17);
  o << x;
  return o.str();
}
}  // namespace

TEST_CASE(
    "unit: keys: every listed key is accepted with its listed default, an unknown key refused") {
  const auto keys = io::scene_keys();
  std::vector<std::string> sets;
  std::set<std::string> names;
  for (const auto& k : keys) {
    CHECK_MESSAGE(names.insert(k.key).second, "listed twice: " << k.key);
    CHECK_MESSAGE(!k.description.empty(), k.key);
    CHECK_MESSAGE(!io::allowed_in_words(k).empty(), k.key);
    sets.push_back(k.key + "=" + k.default_value);
  }
  CHECK(keys.size() > 100);
  const io::Scene s = io::load_scene(empty_scene(), sets);
  CHECK(s.entries.size() == keys.size());
  for (const auto& k : keys) {
    CHECK_MESSAGE(s.entries.at(k.key).origin == "--set " + k.key + "=" + k.default_value, k.key);
    CHECK(io::format_value(s.entries.at(k.key).value) == k.default_value);
  }
  CHECK(error_of(empty_scene(), {"gas.no_such_key=1"}).find("unknown key") != std::string::npos);
}

TEST_CASE("unit: keys: each range in words is exactly what the validator accepts") {
  const std::regex one(R"(^(>|>=) (-?[0-9.e+-]+)$)");
  const std::regex two(R"(^in ([\[(])(-?[0-9.e+-]+), (-?[0-9.e+-]+)([\])])$)");
  int probed = 0;
  for (const auto& k : io::scene_keys()) {
    if (k.range.empty()) continue;
    std::smatch m;
    const bool integer = k.type == "integer";
    std::vector<std::pair<double, bool>> probes;  // value, accepted
    auto step = [&](double at) { return integer ? 1.0 : std::max(std::abs(at), 1.0) * 1e-6; };
    if (std::regex_match(k.range, m, one)) {
      const double lo = std::stod(m[2]);
      const bool closed = m[1] == ">=";
      probes = {{lo, closed}, {closed ? lo - step(lo) : lo + step(lo), !closed}};
    } else if (std::regex_match(k.range, m, two)) {
      const double lo = std::stod(m[2]), hi = std::stod(m[3]);
      const bool lo_closed = m[1] == "[", hi_closed = m[4] == "]";
      probes = {{lo, lo_closed},
                {lo_closed ? lo - step(lo) : lo + step(lo), !lo_closed},
                {hi, hi_closed},
                {hi_closed ? hi + step(hi) : hi - step(hi), !hi_closed}};
    } else {
      FAIL_CHECK("range words that this test cannot read: " << k.key << ": " << k.range);
      continue;
    }
    for (const auto& [v, accepted] : probes) {
      std::string text = number(v, integer);
      if (k.type == "3 numbers") text = "[" + text + ", " + text + ", " + text + "]";
      if (k.type == "numbers") text = "[" + text + "]";
      const std::string e = error_of(kFixed, {k.key + "=" + text});
      const bool refused =
          e.find("key '" + k.key + "': expected a value " + k.range) != std::string::npos;
      CHECK_MESSAGE(refused == !accepted, k.key << " = " << text << " (" << k.range << "): " << e);
      ++probed;
    }
  }
  CHECK(probed > 200);
}

TEST_CASE("unit: keys: each check made outside the range refuses on its key") {
  // key → a scene and the overrides that break only that check
  const std::map<std::string, std::pair<std::string, std::vector<std::string>>> breaks = {
      {"grid.cell_size", {kFixed, {"grid.cell_size=0.007"}}},
      {"bed.kind", {kFixed, {"bed.kind=none"}}},
      {"bed.file", {kFixed, {"bed.kind=frozen"}}},
      {"bed.height", {kFixed, {"bed.height=1"}}},
      {"sphere.position", {kFixed, {"sphere.position=[0.01, 0.075, 0.2]"}}},
      {"sphere.fixed", {kFixed, {"sphere.fixed=false"}}},
      {"sphere.place", {kQuick, {"sphere.place=random", "sphere.diameter=0.078"}}},
      {"run.end_time", {kFixed, {"gas.mode=transient"}}},
      {"run.dt", {kQuick, {"run.dt=1e-4"}}},
      {"gas.mode", {kQuick, {"gas.mode=steady"}}},
      {"bed.particle_count", {kQuick, {"bed.height=0"}}},
      {"dem.dt", {kQuick, {"dem.dt=1e-3"}}},
      {"dem.walls", {kQuick, {"dem.walls=x0 q"}}},
      {"dem.periodic", {kQuick, {"dem.periodic=w"}}},
      {"time.dem_substeps", {kQuick, {"time.dem_substeps=100"}}},
      {"phases.fluidize", {kQuick, {"phases.fluidize=0", "phases.settle=0"}}},
      {"phases.ramp_down", {kQuick, {"phases.ramp_to=0", "phases.ramp_down=1"}}},
  };
  std::set<std::string> worded;
  for (const auto& k : io::scene_keys())
    if (!k.checked_elsewhere.empty()) worded.insert(k.key);
  std::set<std::string> broken;
  for (const auto& [key, how] : breaks) broken.insert(key);
  CHECK(worded == broken);  // words without a check here, or a check without words
  for (const auto& [key, how] : breaks) {
    CHECK_MESSAGE(error_of(how.first, {}).empty(), how.first);
    const std::string e = error_of(how.first, how.second);
    CHECK_MESSAGE(e.find("key '" + key + "'") != std::string::npos, key << ": " << e);
  }
  // the parsers' own words
  const auto words = [](const std::string& key) {
    for (const auto& k : io::scene_keys())
      if (k.key == key) return k.checked_elsewhere;
    return std::string();
  };
  CHECK(error_of(kQuick, {"dem.walls=q"}).find("expected " + words("dem.walls") + ")") !=
        std::string::npos);
  CHECK(error_of(kQuick, {"dem.periodic=w"}).find("expected " + words("dem.periodic") + ")") !=
        std::string::npos);
}
