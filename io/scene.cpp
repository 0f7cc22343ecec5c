#include "io/scene.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>

#include "io/scene_detail.hpp"

namespace fictio::io {

namespace detail {
void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw SceneError(where + ": key '" + key + "': " + what);
}
}  // namespace detail

namespace {
using namespace detail;  // the accessors and the sphere keys (io/scene_detail.hpp)

// Words for what is checked outside set_entry: in resolve() below, in io/dem/dem_scene.cpp
// and io/coupled_scene.cpp (tests/test_keys.cpp breaks each and expects an error on the key).
const std::map<std::string, std::string>& checked_elsewhere() {
  static const std::map<std::string, std::string> words = {
      {"grid.cell_size", "must tile grid.box, at most 4096 cells per direction"},
      {"bed.kind", "not none with a sphere"},
      {"bed.file",
       "frozen beds need one; when loaded (bed.file or the pack cache, every kind of run): "
       "packed in grid.box, mean diameter within 1 % of bed.particle_diameter, (DEM and coupled) "
       "density = bed.particle_density"},
      {"bed.height", "at most the box height"},
      {"sphere.position",
       "at least the radius inside grid.box; spheres placed at their position do not overlap, "
       "nor do two resting on the bed surface"},
      {"sphere.fixed", "false needs bed.kind = particles"},
      {"sphere.place", "random: room on the bed surface clear of the spheres before it"},
      {"run.end_time", "> 0 when gas.mode = transient"},
      {"run.dt", "unset in a coupled run (its gas Δt is dem.dt × time.dem_substeps)"},
      {"gas.mode", "transient or unset in a coupled run"},
      {"bed.particle_count",
       "DEM: > 0 unless bed.height > 0 or bed.file; the raining column fits the box"},
      {"dem.dt", "at most t_c / 3 of every contact law a particle meets"},
      {"dem.walls", "x0 x1 y0 y1 z0 z1, all or none"},
      {"dem.periodic", "x, y, z"},
      {"time.dem_substeps", "dem.dt × this at most grid.cell_size / (10 m/s)"},
      {"phases.fluidize", "phases.fluidize + phases.settle > 0"},
      {"phases.ramp_down", "> 0 needs phases.ramp_to > 0 and phases.fluidize > 0"},
  };
  return words;
}

const KeySpec* find_spec(const std::string& key) {
  for (const auto& s : schema())
    if (s.key == key) return &s;
  return nullptr;
}

// A schema key, or a sphere's own key (sphere.<j>.<leaf>) with its template's spec.
const KeySpec* find_any_spec(const std::string& key) {
  if (const KeySpec* s = find_spec(key)) return s;
  std::string leaf;
  if (species_index(key, &leaf)) {
    const auto& l = species_leaves();
    return std::find(l.begin(), l.end(), leaf) == l.end() ? nullptr
                                                          : find_spec("bed.species." + leaf);
  }
  if (!sphere_index(key, &leaf)) return nullptr;
  const auto& l = sphere_leaves();
  return std::find(l.begin(), l.end(), leaf) == l.end() ? nullptr : find_spec("sphere." + leaf);
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j)
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] != b[j - 1])});
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string did_you_mean(const std::string& key, bool section = false) {
  std::string own;
  if (const auto j = species_index(key, &own)) {  // one species' key: its leaves
    std::string list;
    for (const auto& l : species_leaves()) list += (list.empty() ? "" : ", ") + l;
    return " (a species' own keys, bed.species." + std::to_string(*j) + ".<leaf>: " + list + ")";
  }
  if (const auto j = sphere_index(key, &own)) {  // one sphere's key: the nearest leaf
    std::string best;
    std::size_t best_d = 1000;
    for (const auto& l : sphere_leaves())
      if (const std::size_t d = edit_distance(own, l); d < best_d) best_d = d, best = l;
    if (best_d <= 3) return " (did you mean 'sphere." + std::to_string(*j) + "." + best + "'?)";
    std::string list;
    for (const auto& l : sphere_leaves()) list += (list.empty() ? "" : ", ") + l;
    return " (a sphere's own keys: " + list + ")";
  }
  std::vector<std::string> names;
  const auto depth = std::count(key.begin(), key.end(), '.');
  for (const auto& s : schema()) {
    std::size_t cut = 0;  // a section: the key's first depth + 1 components
    for (long d = 0; section && d <= depth && cut != std::string::npos; ++d)
      cut = s.key.find('.', cut + (d > 0));
    const std::string name = section ? s.key.substr(0, cut) : s.key;
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  std::string best;
  std::size_t best_d = 1000;
  const std::string leaf = key.substr(key.rfind('.') + 1);
  for (const auto& name : names) {
    std::size_t d = edit_distance(key, name);
    const std::string nleaf = name.substr(name.rfind('.') + 1);
    if (nleaf == leaf) d = std::min<std::size_t>(d, 1);  // right name, wrong section
    if (name.rfind(key, 0) == 0 || key.rfind(name, 0) == 0)
      d = std::min<std::size_t>(d, 2);  // truncated
    if (d < best_d) best_d = d, best = name;
  }
  if (best_d <= std::max<std::size_t>(3, key.size() / 4)) return " (did you mean '" + best + "'?)";
  return "";
}

std::string type_name(Type t) {
  switch (t) {
    case Type::Number:
      return "a number";
    case Type::Integer:
      return "an integer";
    case Type::Bool:
      return "true or false";
    case Type::String:
      return "a string";
    case Type::Vector:
      return "an array of 3 numbers";
    case Type::List:
      return "an array of numbers";
  }
  return "";
}

// Converts a TOML node to the key's type, or says what was expected.
std::optional<SceneValue> convert(const KeySpec& spec, const toml::node& node) {
  switch (spec.type) {
    case Type::Number:
      if (auto v = node.value_exact<double>()) return SceneValue(*v);
      if (auto v = node.value_exact<int64_t>()) return SceneValue(double(*v));
      return std::nullopt;
    case Type::Integer:
      if (auto v = node.value_exact<int64_t>()) return SceneValue((long long)*v);
      return std::nullopt;
    case Type::Bool:
      if (auto v = node.value_exact<bool>()) return SceneValue(*v);
      return std::nullopt;
    case Type::String:
      if (auto v = node.value_exact<std::string>()) return SceneValue(*v);
      return std::nullopt;
    case Type::Vector: {
      const toml::array* a = node.as_array();
      if (!a || a->size() != 3) return std::nullopt;
      Vec3 out{};
      for (std::size_t m = 0; m < 3; ++m) {
        const toml::node& e = *a->get(m);
        if (auto v = e.value_exact<double>())
          out[m] = *v;
        else if (auto w = e.value_exact<int64_t>())
          out[m] = double(*w);
        else
          return std::nullopt;
      }
      return SceneValue(out);
    }
    case Type::List: {
      const toml::array* a = node.as_array();
      if (!a || a->empty()) return std::nullopt;
      NumberList out;
      for (const toml::node& e : *a) {
        if (auto v = e.value_exact<double>())
          out.push_back(*v);
        else if (auto w = e.value_exact<int64_t>())
          out.push_back(double(*w));
        else
          return std::nullopt;
      }
      return SceneValue(out);
    }
  }
  return std::nullopt;
}

std::string describe_node(const toml::node& node) {
  std::ostringstream o;
  if (node.is_table()) return "a table";
  if (node.is_array()) {
    o << "an array of " << node.as_array()->size();
    return o.str();
  }
  node.visit([&](const auto& v) {
    if constexpr (toml::is_string<decltype(v)>)
      o << '"' << v.get() << '"';
    else if constexpr (toml::is_value<decltype(v)>)
      o << v;
    else
      o << "a value";
  });
  return o.str();
}

// `key`: the spec's own, or one sphere's (sphere.<j>.<leaf>) for its template's spec
void set_entry(Scene& scene, const KeySpec& spec, const toml::node& node, const std::string& where,
               const std::string& key) {
  auto v = convert(spec, node);
  if (!v) fail(where, key, "expected " + type_name(spec.type) + ", got " + describe_node(node));
  if (spec.range.ok) {
    auto check = [&](double x) {
      if (!spec.range.ok(x))
        fail(where, key,
             "expected a value " + spec.range.words + ", got " + format_value(SceneValue(x)));
    };
    if (auto* d = std::get_if<double>(&*v)) check(*d);
    if (auto* i = std::get_if<long long>(&*v)) check(double(*i));
    if (auto* a = std::get_if<Vec3>(&*v))
      for (double x : *a) check(x);
    if (auto* l = std::get_if<NumberList>(&*v))
      for (double x : *l) check(x);
  }
  if (!spec.choices.empty()) {
    const std::string& s = std::get<std::string>(*v);
    if (std::find(spec.choices.begin(), spec.choices.end(), s) == spec.choices.end()) {
      std::string list;
      for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
      fail(where, key, "expected one of " + list + ", got \"" + s + "\"");
    }
  }
  scene.entries[key] = SceneEntry{*v, where};
}

// The file's spheres: index → where its table begins ([[sphere]] or [sphere.<j>])
using SphereTables = std::map<std::size_t, std::string>;

// `species`: the file's [[bed.species]] (or [bed.species.<j>]) tables, as `spheres`
void walk(Scene& scene, const toml::table& table, const std::string& prefix, SphereTables& spheres,
          SphereTables& species) {
  for (const auto& [name, node] : table) {
    const std::string key =
        prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    const std::string where = scene.path + ":" + std::to_string(node.source().begin.line);
    if (key == "sphere" && node.is_array_of_tables()) {  // [[sphere]]: one sphere per table
      scene.entries["sphere.enabled"] = SceneEntry{true, where};
      const toml::array& a = *node.as_array();
      for (std::size_t j = 0; j < a.size(); ++j) {
        const toml::table& t = *a.get(j)->as_table();
        const std::string at = scene.path + ":" + std::to_string(t.source().begin.line);
        spheres[j] = at;
        walk(scene, t, "sphere." + std::to_string(j), spheres, species);
      }
      continue;
    }
    if (key + "." == kSpeciesPrefix && node.is_array_of_tables()) {  // [[bed.species]]: one each
      const toml::array& a = *node.as_array();
      for (std::size_t j = 0; j < a.size(); ++j) {
        const toml::table& t = *a.get(j)->as_table();
        species[j] = scene.path + ":" + std::to_string(t.source().begin.line);
        walk(scene, t, "bed.species." + std::to_string(j), spheres, species);
      }
      continue;
    }
    std::string leaf;
    if (const auto m = species_index(key, &leaf); m && leaf.empty() && node.as_table()) {
      species.emplace(*m, where);  // [bed.species.<j>]
      walk(scene, *node.as_table(), key, spheres, species);
      continue;
    }
    const auto j = sphere_index(key, &leaf);
    if (const toml::table* t = node.as_table(); t && j && leaf.empty()) {  // [sphere.<j>]
      scene.entries["sphere.enabled"] = SceneEntry{true, where};
      spheres.emplace(*j, where);
      walk(scene, *t, key, spheres, species);
      continue;
    }
    if (const toml::table* t = node.as_table()) {
      bool is_section = false;
      for (const auto& s : schema())
        if (s.key.rfind(key + ".", 0) == 0) is_section = true;
      if (!is_section) fail(where, key, "unknown section" + did_you_mean(key, true));
      if (key == "sphere") scene.entries["sphere.enabled"] = SceneEntry{true, where};
      walk(scene, *t, key, spheres, species);
      continue;
    }
    const KeySpec* spec = find_any_spec(key);
    if (!spec) fail(where, key, "unknown key" + did_you_mean(key));
    set_entry(scene, *spec, node, where, key);
  }
}

void resolve(Scene& s) {
  SimulationConfig c;
  const Vec3 box = vec(s, "grid.box");
  const double h = num(s, "grid.cell_size");
  for (int d = 0; d < 3; ++d) {
    const double cells = box[d] / h;
    const long long n = std::llround(cells);
    if (n < 1 || std::abs(cells - double(n)) > 1e-6 * cells) {
      std::ostringstream o;
      o << "cell size " << h << " m does not tile the box: "
        << "xyz"[d] << " extent " << box[d] << " m is " << cells
        << " cells (expected a whole number; box set at " << entry(s, "grid.box").origin << ")";
      fail(entry(s, "grid.cell_size").origin, "grid.cell_size", o.str());
    }
    if (n > 4096)
      fail(entry(s, "grid.cell_size").origin, "grid.cell_size",
           "more than 4096 cells along " + std::string(1, "xyz"[d]));
    c.grid.n[d] = int(n);
  }
  c.grid.cell_size_m = h;

  c.gas.gas = GasProperties{num(s, "gas.density"), num(s, "gas.viscosity")};
  c.gas.superficial_velocity_m_s = num(s, "gas.superficial_velocity");
  c.gas.transient = str(s, "gas.mode") == "transient";
  c.gas.walls = str(s, "gas.walls") == "slip" ? WallKind::Slip : WallKind::NoSlip;
  c.gas.dt_s = num(s, "run.dt");
  c.gas.velocity_relaxation = num(s, "gas.velocity_relaxation");
  c.gas.momentum_sweeps = int(integer(s, "gas.momentum_sweeps"));
  c.gas.pressure_solver = pressure_solver_from_name(str(s, "gas.pressure_solver"));
  c.gas.pressure_rel_tol = num(s, "gas.pressure_tolerance");
  c.drag_law = str(s, "gas.drag_law");

  const std::string bed_kind = str(s, "bed.kind");
  c.bed.kind = bed_kind == "ideal"       ? BedKind::Ideal
               : bed_kind == "frozen"    ? BedKind::Frozen
               : bed_kind == "particles" ? BedKind::Particles
                                         : BedKind::None;
  if (c.bed.kind == BedKind::Frozen) {
    c.bed.file = str(s, "bed.file");
    if (c.bed.file.empty())
      fail(entry(s, "bed.kind").origin, "bed.file",
           "a frozen bed needs bed.file (a packed bed written by fictio pack)");
    if (!std::filesystem::is_regular_file(c.bed.file))
      fail(entry(s, "bed.file").origin, "bed.file", "no such file: " + c.bed.file);
  }
  c.bed.particle_diameter_m = num(s, "bed.particle_diameter");
  if (has_size_distribution(s))  // [Eq. 22]'s one d_p: the bed's Sauter mean
    c.bed.particle_diameter_m = scene_size_distribution(s).sauter_mean();
  scene_species(s);  // checked here, for every kind of run
  c.bed.particle_fraction = num(s, "bed.particle_fraction");
  c.bed.height_m = num(s, "bed.height");
  c.bed.max_particle_fraction = num(s, "bed.max_particle_fraction");
  if (c.bed.height_m > box[2])
    fail(entry(s, "bed.height").origin, "bed.height",
         "bed top above the box (" + format_value(box[2]) + " m)");

  c.fpm.d_fic_over_dp = num(s, "fpm.d_fic_over_dp");
  c.fpm.eps_fic = num(s, "fpm.eps_fic");
  c.fpm.beta_inside_factor = num(s, "fpm.beta_inside_factor");
  c.fpm.subdivisions = int(integer(s, "fpm.subdivisions"));

  c.spheres = resolve_spheres(s, box);
  if (c.bed.kind == BedKind::Ideal && c.bed.particle_fraction + 0.0 >= 1.0)
    fail(entry(s, "bed.particle_fraction").origin, "bed.particle_fraction", "expected < 1");

  c.run.end_time_s = num(s, "run.end_time");
  c.run.max_iterations = int(integer(s, "run.max_iterations"));
  c.run.min_iterations = int(integer(s, "run.min_iterations"));
  c.run.tolerance = num(s, "run.tolerance");
  c.run.force_tolerance = num(s, "run.force_tolerance");
  c.run.outer_iterations = int(integer(s, "run.outer_iterations"));
  c.run.average_window_s = num(s, "forces.average_window");
  c.run.start_at_rest = str(s, "run.initial_state") == "rest";
  if (c.gas.transient && c.run.end_time_s <= 0.0)
    fail(entry(s, "run.end_time").origin, "run.end_time", "a transient run needs run.end_time > 0");
  c.output.fields = flag(s, "output.fields");
  c.output.every = int(integer(s, "output.every"));
  c.output.interval_s = num(s, "output.interval");
  c.output.isosurface_level = num(s, "output.isosurface");
  s.config = c;
}

}  // namespace

std::string format_value(const SceneValue& v) {
  std::ostringstream o;
  o.precision(10);
  std::visit(
      [&](const auto& x) {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>)
          o << (x ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::string>)
          o << '"' << x << '"';
        else if constexpr (std::is_same_v<T, Vec3>)
          o << "[" << x[0] << ", " << x[1] << ", " << x[2] << "]";
        else if constexpr (std::is_same_v<T, NumberList>) {
          o << "[";
          for (std::size_t m = 0; m < x.size(); ++m) o << (m ? ", " : "") << x[m];
          o << "]";
        } else
          o << x;
      },
      v);
  return o.str();
}

std::vector<KeyInfo> scene_keys() {
  static const char* const types[] = {"number", "integer",   "bool",
                                      "string", "3 numbers", "numbers"};
  std::vector<KeyInfo> out;
  for (const auto& s : schema()) {
    const auto also = checked_elsewhere().find(s.key);
    out.push_back({s.key, s.unit, s.description, types[int(s.type)], format_value(s.fallback),
                   s.range.words, s.choices, also == checked_elsewhere().end() ? "" : also->second,
                   s.inherits});
  }
  return out;
}

std::vector<KeyInfo> resolved_keys(const Scene& scene) {
  const std::vector<KeyInfo> all = scene_keys();
  auto info = [&](const std::string& key) {
    return *std::find_if(all.begin(), all.end(), [&](const KeyInfo& k) { return k.key == key; });
  };
  std::vector<KeyInfo> out;
  for (const KeyInfo& k : all) {
    out.push_back(k);
    if (k.key == "bed.species.friction")  // the last of the species block: each one's keys
      for (std::size_t j = 0; j < scene.species_count; ++j)
        for (const auto& leaf : species_leaves()) {
          KeyInfo one = info("bed.species." + leaf);
          one.key = "bed.species." + std::to_string(j) + "." + leaf;
          one.description = "species " + std::to_string(j) + ": " + one.description;
          one.inherits.clear();
          out.push_back(std::move(one));
        }
    if (k.key != "sphere.angular_velocity") continue;     // the last of the sphere block
    for (std::size_t j = 0; j < scene.sphere_count; ++j)  // each sphere's own keys
      for (const auto& leaf : sphere_leaves()) {
        KeyInfo one = info("sphere." + leaf);
        one.key = "sphere." + std::to_string(j) + "." + leaf;
        one.description = "sphere " + std::to_string(j) + ": " + one.description;
        out.push_back(std::move(one));
      }
  }
  return out;
}

std::string sphere_template_key(const std::string& key) {
  std::string leaf;
  if (species_index(key, &leaf) && find_any_spec(key)) return "bed.species." + leaf;
  if (!sphere_index(key, &leaf) || !find_any_spec(key)) return "";
  return "sphere." + leaf;
}

std::string allowed_in_words(const KeyInfo& k) {
  std::string w;
  if (!k.range.empty()) w = (k.type == "3 numbers" ? "each " : "") + k.range;
  for (const auto& c : k.choices) w += (w.empty() ? "" : ", ") + c;
  if (k.type == "bool") w = "true or false";
  if (!k.checked_elsewhere.empty()) w += (w.empty() ? "" : "; ") + k.checked_elsewhere;
  return w.empty() ? "any" : w;
}

Scene load_scene(const std::string& path, const std::vector<std::string>& overrides) {
  Scene scene;
  scene.path = path;
  for (const auto& s : schema()) scene.entries[s.key] = SceneEntry{s.fallback, "default"};
  if (!std::filesystem::is_regular_file(path))
    throw SceneError(path + ": cannot open the scene file (no such file)");
  toml::table table;
  try {
    table = toml::parse_file(path);
  } catch (const toml::parse_error& e) {
    const auto& src = e.source();
    throw SceneError(path + ":" + std::to_string(src.begin.line) +
                     ": TOML syntax error: " + std::string(e.description()));
  }
  SphereTables tables, species;
  walk(scene, table, "", tables, species);
  for (const auto& [j, where] : species)  // counted from 0 without gaps
    if (j >= species.size())
      fail(where, "bed.species." + std::to_string(j),
           "species are counted from 0 without gaps: expected bed.species." +
               std::to_string(species.size() - 1) + " or lower here");
  scene.species_count = species.size();
  for (const auto& [j, where] : tables)  // counted from 0 without gaps, as the outputs are
    if (j >= tables.size())
      fail(where, "sphere." + std::to_string(j),
           "spheres are counted from 0 without gaps: expected sphere." +
               std::to_string(tables.size() - 1) + " or lower here (" +
               std::to_string(tables.size()) + " sphere tables)");
  scene.sphere_count = tables.size();
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) throw SceneError("--set " + o + ": expected key=value");
    const std::string key = o.substr(0, eq), text = o.substr(eq + 1);
    const KeySpec* spec = find_any_spec(key);
    const std::string where = "--set " + o;
    if (!spec) fail(where, key, "unknown key" + did_you_mean(key));
    if (const auto m = species_index(key); m && *m >= scene.species_count)
      fail(where, key,
           "unknown key: the scene has " + std::to_string(scene.species_count) +
               " [[bed.species]] table(s); expected bed.species.<j> with j below that");
    if (const auto j = sphere_index(key)) {  // one sphere of the scene's (one when it has none)
      const std::size_t n = std::max<std::size_t>(scene.sphere_count, 1);
      if (*j >= n)
        fail(where, key,
             "unknown key: the scene has " + std::to_string(scene.sphere_count) + " sphere" +
                 (scene.sphere_count == 1 ? "" : "s") + "; expected sphere.0" +
                 (n > 1 ? " … sphere." + std::to_string(n - 1) : "") +
                 " (each [[sphere]] table of the scene is one, counted from 0)");
    }
    toml::table parsed;
    try {
      parsed = toml::parse("v = " + text);
    } catch (const toml::parse_error&) {
      if (spec->type != Type::String)
        fail(where, key, "expected " + type_name(spec->type) + ", got '" + text + "'");
      parsed.insert("v", text);  // bare word for a string key
    }
    set_entry(scene, *spec, *parsed.get("v"), where, key);
    if (key.rfind("sphere.", 0) == 0 && key != "sphere.enabled" &&
        scene.entries["sphere.enabled"].origin == "default")
      scene.entries["sphere.enabled"] = SceneEntry{true, where};
  }
  for (const auto& s : schema())  // unset optional keys take their general key's value
    if (!s.inherits.empty() && scene.entries[s.key].origin == "default")
      scene.entries[s.key] =
          SceneEntry{scene.entries.at(s.inherits).value, "inherited from " + s.inherits};
  // each sphere's own keys; unset, the sphere takes sphere.<leaf>'s value (sphere.enabled =
  // false: no spheres, their keys dropped)
  const bool on = std::get<bool>(scene.entries.at("sphere.enabled").value);
  scene.sphere_count = on ? std::max<std::size_t>(scene.sphere_count, 1) : 0;
  for (auto it = scene.entries.begin(); it != scene.entries.end();)
    it = sphere_index(it->first) && !on ? scene.entries.erase(it) : std::next(it);
  for (std::size_t j = 0; j < scene.species_count; ++j)  // each species' own keys
    for (const auto& leaf : species_leaves()) {
      const std::string key = "bed.species." + std::to_string(j) + "." + leaf,
                        from = "bed.species." + leaf;
      if (!scene.entries.count(key))
        scene.entries[key] = SceneEntry{scene.entries.at(from).value, "inherited from " + from};
    }
  for (std::size_t j = 0; j < scene.sphere_count; ++j)
    for (const auto& leaf : sphere_leaves()) {
      const std::string key = "sphere." + std::to_string(j) + "." + leaf, from = "sphere." + leaf;
      if (!scene.entries.count(key))
        scene.entries[key] = SceneEntry{scene.entries.at(from).value, "inherited from " + from};
    }
  resolve(scene);
  return scene;
}

}  // namespace fictio::io
