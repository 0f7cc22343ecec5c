#include "io/scene.hpp"

#include <toml++/toml.h>

#include "io/scene_detail.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <optional>
#include <sstream>

namespace fictio::io {

namespace detail {
void fail(const std::string& where, const std::string& key, const std::string& what) {
  throw SceneError(where + ": key '" + key + "': " + what);
}
}  // namespace detail

namespace {
using namespace detail;  // the accessors and the sphere keys (io/scene_detail.hpp)

enum class Type { Number, Integer, Bool, String, Vector };

// Allowed numbers of a key: the test and its words, made together so that the validator's
// message ("expected a value " + words) and `fictio keys` say the same.
struct Range {
  std::function<bool(double)> ok;  // empty: any number
  std::string words;               // "> 0", "in [0, 1)", ...
};

struct KeySpec {
  std::string key;
  Type type;
  SceneValue fallback;
  std::string unit, description;
  Range range = {};  // numbers, integers, each component of a vector
  std::vector<std::string> choices = {};
  // optional key without its own default: unset, it takes this key's resolved value
  std::string inherits = {};
};

std::string number_text(double x) { return format_value(SceneValue(x)); }

Range greater_than(double lo) {
  return {[lo](double x) { return x > lo; }, "> " + number_text(lo)};
}
Range at_least(double lo) {
  return {[lo](double x) { return x >= lo; }, ">= " + number_text(lo)};
}
// lo < x < hi, with either end closed
Range between(double lo, double hi, bool lo_closed, bool hi_closed) {
  return {
      [=](double x) { return (lo_closed ? x >= lo : x > lo) && (hi_closed ? x <= hi : x < hi); },
      std::string("in ") + (lo_closed ? "[" : "(") + number_text(lo) + ", " + number_text(hi) +
          (hi_closed ? "]" : ")")};
}
Range positive() { return greater_than(0.0); }
Range non_negative() { return at_least(0.0); }
Range open_unit() { return between(0.0, 1.0, false, false); }
Range half_open_unit() { return between(0.0, 1.0, false, true); }

// Per-wall overrides [contact.wall_x0] … [contact.wall_z1]: the particle_wall keys, and the
// sphere_wall keys prefixed "sphere_"; each inherits the general key. Inserted after the
// contact.* keys.
std::vector<KeySpec> with_wall_laws(std::vector<KeySpec> keys) {
  static const char* const walls[] = {"x0", "x1", "y0", "y1", "z0", "z1"};
  static const char* const leaves[] = {"stiffness_normal", "stiffness_tangential", "restitution", "friction"};
  std::vector<KeySpec> extra;
  for (const char* w : walls)
    for (const char* pair : {"particle_wall", "sphere_wall"})
      for (const char* leaf : leaves) {
        const std::string parent = std::string("contact.") + pair + "." + leaf;
        const auto it = std::find_if(keys.begin(), keys.end(), [&](const KeySpec& k) { return k.key == parent; });
        KeySpec k = *it;
        const bool sphere = std::string(pair) == "sphere_wall";
        k.key = std::string("contact.wall_") + w + "." + (sphere ? "sphere_" : "") + leaf;
        k.description = std::string("wall ") + w + ": " + (sphere ? "sphere" : "particle") + " " +
                        it->description.substr(it->description.find(' ') + 1);
        k.inherits = parent;
        extra.push_back(std::move(k));
      }
  auto last = std::find_if(keys.rbegin(), keys.rend(), [](const KeySpec& k) { return k.key.rfind("contact.", 0) == 0; });
  keys.insert(last.base(), extra.begin(), extra.end());
  return keys;
}

const std::vector<KeySpec>& schema() {
  static const std::vector<KeySpec> keys = with_wall_laws({
      {"grid.box", Type::Vector, Vec3{0.15, 0.15, 0.60}, "m", "box size (x, y, z); z is the flow direction", positive()},
      {"grid.cell_size", Type::Number, 0.005, "m", "uniform cell size Δx; must tile the box", positive()},
      {"gas.density", Type::Number, 1.205, "kg/m3", "gas density ρ_f", positive()},
      {"gas.viscosity", Type::Number, 1.81e-5, "Pa s", "gas dynamic viscosity μ_f", positive()},
      {"gas.superficial_velocity", Type::Number, 1.127, "m/s", "inflow superficial velocity u0", positive()},
      {"gas.mode", Type::String, std::string("steady"), "", "steady (pseudo-time SIMPLEC) or transient (implicit Euler)", {}, {"steady", "transient"}},
      {"gas.walls", Type::String, std::string("slip"), "", "side walls: slip or no-slip", {}, {"slip", "no-slip"}},
      {"gas.drag_law", Type::String, std::string("ergun-wen-yu"), "", "drag correlation: ergun-wen-yu (Ergun for ε ≤ 0.8, Wen–Yu above [Eqs. 10–13]) or di-felice", {}, {"ergun-wen-yu", "di-felice"}},
      {"gas.velocity_relaxation", Type::Number, 0.9, "", "momentum under-relaxation α_u", half_open_unit()},
      {"gas.momentum_sweeps", Type::Integer, 1LL, "", "red-black Gauss-Seidel sweeps per momentum solve", at_least(1)},
      {"gas.pressure_solver", Type::String, std::string("mg-pcg"), "", "pressure correction: mg-pcg (multigrid-preconditioned CG), pcg (Jacobi) or eigen-cg (incomplete Cholesky)", {}, {"mg-pcg", "pcg", "eigen-cg"}},
      {"gas.pressure_tolerance", Type::Number, 0.05, "", "relative residual of each pressure-correction solve", open_unit()},
      {"bed.kind", Type::String, std::string("ideal"), "", "ideal (prescribed particle fraction), frozen (a packed bed from bed.file, held still), none, or particles (DEM)", {}, {"ideal", "frozen", "none", "particles"}},
      {"bed.particle_diameter", Type::Number, 2.0e-3, "m", "particle diameter d_p", positive()},
      {"bed.particle_fraction", Type::Number, 0.6, "", "particle volume fraction ε_p of the ideal bed", between(0.0, 1.0, true, false)},
      {"bed.height", Type::Number, 0.0, "m", "bed top; 0 fills the box", non_negative()},
      {"bed.max_particle_fraction", Type::Number, 0.64, "", "packing limit in the part of a sphere cell outside the sphere: the deposited ε_p ≤ this × (1 − α_s) (frozen and DEM beds)", open_unit()},
      {"fpm.d_fic_over_dp", Type::Number, 0.5, "", "fictitious particle diameter d_fic / d_p (cut cells)", positive()},
      {"fpm.eps_fic", Type::Number, 0.74, "", "fictitious particle fraction ε_fic inside a sphere", open_unit()},
      {"fpm.beta_inside_factor", Type::Number, 1000.0, "", "β at α_s = 1 as a multiple of β_Ergun(0.4, d_p) [Eq. 30]", positive()},
      {"fpm.subdivisions", Type::Integer, 10LL, "", "sub-cells per direction for the sphere volume fraction", between(1, 64, true, true)},
      // large spheres: [sphere] is one, each [[sphere]] table (or [sphere.<j>]) one more; the
      // keys below are every sphere's defaults, sphere.<j>.<leaf> (j from 0) one sphere's own
      {"sphere.enabled", Type::Bool, false, "", "large spheres are present (true when [sphere] or [[sphere]] is given; false: none)"},
      {"sphere.diameter", Type::Number, 0.04, "m", "sphere diameter d_s (one sphere's: sphere.<j>.diameter, j from 0 in [[sphere]] order; unset, this)", positive()},
      {"sphere.density", Type::Number, 1530.0, "kg/m3", "sphere density ρ_s (sphere.<j>.density)", positive()},
      {"sphere.position", Type::Vector, Vec3{0.075, 0.075, 0.2}, "m", "sphere centre (sphere.<j>.position)"},
      {"sphere.fixed", Type::Bool, true, "", "sphere held fixed (sphere.<j>.fixed)"},
      {"sphere.velocity", Type::Vector, Vec3{0.0, 0.0, 0.0}, "m/s", "DEM and coupled runs: a free sphere's initial velocity (sphere.<j>.velocity)"},
      {"sphere.angular_velocity", Type::Vector, Vec3{0.0, 0.0, 0.0}, "rad/s", "DEM and coupled runs: a free sphere's initial spin ω (sphere.<j>.angular_velocity)"},
      {"run.end_time", Type::Number, 0.0, "s", "stop at this simulated time, whatever the phase (0: no limit; a transient gas run needs > 0; coupled and DEM runs stop at the first step at or past it)", non_negative()},
      {"run.dt", Type::Number, 1.0e-5, "s", "transient: gas time step", positive()},
      {"run.max_iterations", Type::Integer, 2000LL, "", "steady: iteration cap", at_least(1)},
      {"run.min_iterations", Type::Integer, 10LL, "", "steady: iterations before convergence is tested", at_least(1)},
      {"run.tolerance", Type::Number, 1.0e-5, "", "continuity residual Σ|ṁ|/ṁ_in for convergence", positive()},
      {"run.force_tolerance", Type::Number, 1.0e-3, "", "steady: allowed relative F_D change over the last tenth of iterations", positive()},
      {"run.initial_state", Type::String, std::string("estimate"), "", "gas at the start: estimate (uniform inflow, 1-D pressure from β) or rest (u = 0, p = 0)", {}, {"estimate", "rest"}},
      {"run.outer_iterations", Type::Integer, 20LL, "", "transient: SIMPLE iterations per step (cap)", at_least(1)},
      {"forces.average_window", Type::Number, 0.0, "s", "transient: force-averaging window (0: last tenth of the steps; steady runs always use the last tenth of the iterations)", non_negative()},
      {"output.fields", Type::Bool, true, "", "write gas fields as VTK"},
      {"output.every", Type::Integer, 0LL, "", "steady: snapshot every N iterations (0: final only)", at_least(0)},
      {"output.interval", Type::Number, 0.0, "s", "transient: snapshot interval (0: final only)", non_negative()},
      {"output.isosurface", Type::Number, 0.8, "", "ε of the void-fraction isosurface written with the fields (0: none)", between(0.0, 1.0, true, false)},
      // DEM (bed.kind = "particles"): particles, walls, contact laws, packing (core/dem)
      {"bed.particle_count", Type::Integer, 0LL, "", "DEM: particles to rain; 0: as many as fill bed.height at packing 0.62", at_least(0)},
      {"bed.particle_density", Type::Number, 2500.0, "kg/m3", "DEM: particle density", positive()},
      {"bed.file", Type::String, std::string(""), "", "packed-bed file written by fictio pack, for frozen and DEM beds; DEM, empty: rain and settle"},
      {"bed.seed", Type::Integer, 1LL, "", "DEM: random seed of the rain", at_least(0)},
      {"dem.dt", Type::Number, 7.0e-5, "s", "DEM time step", positive()},
      {"dem.gravity", Type::Vector, Vec3{0.0, 0.0, -9.81}, "m/s2", "gravity"},
      {"dem.skin", Type::Number, 0.5, "", "neighbour-list skin / d_p (rebuild when a body moved skin/2)", positive()},
      {"dem.walls", Type::String, std::string("x0 x1 y0 y1 z0"), "", "box planes that are walls: x0 x1 y0 y1 z0 z1, all or none"},
      {"dem.periodic", Type::String, std::string(""), "", "periodic directions, e.g. \"xy\" (their walls are dropped); DEM alone only: a coupled run refuses it (the gas has walls)"},
      {"dem.steps", Type::Integer, 1000LL, "", "DEM run: timed steps after loading or packing the bed", at_least(0)},
      {"dem.output_every", Type::Integer, 0LL, "", "DEM run: write particles every N steps (0: first and last only)", at_least(0)},
      {"contact.particle_particle.stiffness_normal", Type::Number, 800.0, "N/m", "particle–particle normal spring k_n", positive()},
      {"contact.particle_particle.stiffness_tangential", Type::Number, 200.0, "N/m", "particle–particle tangential spring k_t", non_negative()},
      {"contact.particle_particle.restitution", Type::Number, 0.9, "", "particle–particle restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.particle_particle.friction", Type::Number, 0.5, "", "particle–particle Coulomb friction μ", non_negative()},
      {"contact.particle_sphere.stiffness_normal", Type::Number, 800.0, "N/m", "particle–sphere normal spring k_n", positive()},
      {"contact.particle_sphere.stiffness_tangential", Type::Number, 200.0, "N/m", "particle–sphere tangential spring k_t", non_negative()},
      {"contact.particle_sphere.restitution", Type::Number, 0.9, "", "particle–sphere restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.particle_sphere.friction", Type::Number, 0.5, "", "particle–sphere Coulomb friction μ", non_negative()},
      {"contact.sphere_sphere.stiffness_normal", Type::Number, 800.0, "N/m", "sphere–sphere normal spring k_n", positive()},
      {"contact.sphere_sphere.stiffness_tangential", Type::Number, 200.0, "N/m", "sphere–sphere tangential spring k_t", non_negative()},
      {"contact.sphere_sphere.restitution", Type::Number, 0.9, "", "sphere–sphere restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.sphere_sphere.friction", Type::Number, 0.5, "", "sphere–sphere Coulomb friction μ", non_negative()},
      {"contact.particle_wall.stiffness_normal", Type::Number, 800.0, "N/m", "particle–wall normal spring k_n", positive()},
      {"contact.particle_wall.stiffness_tangential", Type::Number, 200.0, "N/m", "particle–wall tangential spring k_t", non_negative()},
      {"contact.particle_wall.restitution", Type::Number, 0.9, "", "particle–wall restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.particle_wall.friction", Type::Number, 0.5, "", "particle–wall Coulomb friction μ", non_negative()},
      {"contact.sphere_wall.stiffness_normal", Type::Number, 800.0, "N/m", "sphere–wall normal spring k_n", positive()},
      {"contact.sphere_wall.stiffness_tangential", Type::Number, 200.0, "N/m", "sphere–wall tangential spring k_t", non_negative()},
      {"contact.sphere_wall.restitution", Type::Number, 0.9, "", "sphere–wall restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.sphere_wall.friction", Type::Number, 0.5, "", "sphere–wall Coulomb friction μ", non_negative()},
      // DEM–CFD coupling (bed.kind = "particles" and coupling.enabled): phases of §8.3
      {"coupling.enabled", Type::Bool, false, "", "DEM particles and free spheres in the transient gas (two-way FPM coupling)"},
      {"time.dem_substeps", Type::Integer, 1LL, "", "DEM steps per gas step (gas Δt = dem.dt × this)", at_least(1)},
      {"time.overlap", Type::Bool, false, "", "run each gas step's DEM sub-steps beside its SIMPLE iterations (gas forces lagged one gas step)"},
      {"phases.fluidize", Type::Number, 3.0, "s", "fluidization time at gas.superficial_velocity", non_negative()},
      {"phases.ramp_to", Type::Number, 0.0, "m/s", "> 0: u0 ramps linearly from gas.superficial_velocity to this over phases.fluidize", non_negative()},
      {"phases.ramp_down", Type::Number, 0.0, "s", "> 0: after phases.fluidize, u0 ramps linearly from phases.ramp_to back to gas.superficial_velocity over this time (defluidize)", non_negative()},
      {"phases.settle", Type::Number, 1.0, "s", "after the gas is stopped (inflow 0): settle at most this long (0: no settling phase)", non_negative()},
      {"phases.settle_kinetic_energy", Type::Number, 1.0e-9, "J", "settled when the particles' KE / N falls below this", positive()},
      {"sphere.place", Type::String, std::string("position"), "", "position (sphere.position), bed-surface (x, y of sphere.position, resting on the loaded bed's top) or random (resting there at x, y drawn from sphere.place_seed, at least the radius from the side walls, clear of the other spheres on the surface) (sphere.<j>.place)", {}, {"position", "bed-surface", "random"}},
      {"sphere.place_seed", Type::Integer, 1LL, "", "coupled runs: seed of the x, y of spheres placed at random (place = \"random\"), drawn in sphere order", at_least(0)},
      {"run.seed", Type::Integer, 0LL, "", "coupled runs: > 0 perturbs the start (sphere x, y within ±d_p/2, particle velocities ±1 mm/s); fictio sweep --repeats sets it", at_least(0)},
      {"bed.pack_cache", Type::String, std::string(""), "", "coupled runs: packed-bed file reused between runs, packed and written there when missing; its name gets the particle count and a hash of every key that shapes the bed (grid.box, bed.*, dem.*, contact.*, pack.*) appended: another bed never matches"},
      {"bed.nominal_bulk_density", Type::Number, 1530.0, "kg/m3", "coupled runs: nominal bed bulk density ρ_b of the ratio ρ_s/ρ_b reported beside the measured one (docs/model.md §8.3: 1530)", positive()},
      {"output.particles", Type::Bool, true, "", "coupled runs: write particles (.vtp) with the fields"},
      // the numerical guard of coupled runs, checked every gas step (core/step/coupled.cpp)
      {"guard.max_speed", Type::Number, 50.0, "m/s", "coupled runs: numerical trouble (exit 3) when the gas on any face, a particle or a sphere moves faster than this", positive()},
      {"guard.min_void_fraction", Type::Number, 0.05, "", "coupled runs: numerical trouble (exit 3) when the void fraction ε of a cell falls below this (or rises above 1)", open_unit()},
      {"guard.max_kinetic_energy_per_particle", Type::Number, 0.01, "J", "coupled runs: numerical trouble (exit 3) when the solids' kinetic energy (particles and spheres) per particle rises above this (a bed without particles is not checked)", positive()},
      {"pack.kinetic_energy_per_particle", Type::Number, 1.0e-10, "J", "pack: settled when KE / N falls below this", positive()},
      {"pack.max_steps", Type::Integer, 200000LL, "", "pack: step cap of each settling stage", at_least(1)},
      {"pack.final_steps", Type::Integer, 1000LL, "", "pack: minimum steps of stage B (the scene's own laws)", at_least(0)},
      {"pack.check_every", Type::Integer, 200LL, "", "pack: steps between kinetic-energy checks", at_least(1)},
      {"pack.settle_restitution", Type::Number, 0.9, "", "pack stage A restitution (all pairs)", half_open_unit()},
      {"pack.settle_friction", Type::Number, 0.2, "", "pack stage A friction (all pairs)", non_negative()},
      {"pack.loose_fraction", Type::Number, 0.3, "", "pack: solid fraction of the raining column", between(0.0, 0.4, false, false)},
  });
  return keys;
}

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
    for (long d = 0; section && d <= depth && cut != std::string::npos; ++d) cut = s.key.find('.', cut + (d > 0));
    const std::string name = section ? s.key.substr(0, cut) : s.key;
    if (std::find(names.begin(), names.end(), name) == names.end()) names.push_back(name);
  }
  std::string best;
  std::size_t best_d = 1000;
  const std::string leaf = key.substr(key.rfind('.') + 1);
  for (const auto& name : names) {
    std::size_t d = edit_distance(key, name);
    const std::string nleaf = name.substr(name.rfind('.') + 1);
    if (nleaf == leaf) d = std::min<std::size_t>(d, 1);              // right name, wrong section
    if (name.rfind(key, 0) == 0 || key.rfind(name, 0) == 0) d = std::min<std::size_t>(d, 2);  // truncated
    if (d < best_d) best_d = d, best = name;
  }
  if (best_d <= std::max<std::size_t>(3, key.size() / 4)) return " (did you mean '" + best + "'?)";
  return "";
}

std::string type_name(Type t) {
  switch (t) {
    case Type::Number: return "a number";
    case Type::Integer: return "an integer";
    case Type::Bool: return "true or false";
    case Type::String: return "a string";
    case Type::Vector: return "an array of 3 numbers";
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
        if (auto v = e.value_exact<double>()) out[m] = *v;
        else if (auto w = e.value_exact<int64_t>()) out[m] = double(*w);
        else return std::nullopt;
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
    if constexpr (toml::is_string<decltype(v)>) o << '"' << v.get() << '"';
    else if constexpr (toml::is_value<decltype(v)>) o << v;
    else o << "a value";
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

void walk(Scene& scene, const toml::table& table, const std::string& prefix,
          SphereTables& spheres) {
  for (const auto& [name, node] : table) {
    const std::string key = prefix.empty() ? std::string(name.str()) : prefix + "." + std::string(name.str());
    const std::string where = scene.path + ":" + std::to_string(node.source().begin.line);
    if (key == "sphere" && node.is_array_of_tables()) {  // [[sphere]]: one sphere per table
      scene.entries["sphere.enabled"] = SceneEntry{true, where};
      const toml::array& a = *node.as_array();
      for (std::size_t j = 0; j < a.size(); ++j) {
        const toml::table& t = *a.get(j)->as_table();
        const std::string at = scene.path + ":" + std::to_string(t.source().begin.line);
        spheres[j] = at;
        walk(scene, t, "sphere." + std::to_string(j), spheres);
      }
      continue;
    }
    std::string leaf;
    const auto j = sphere_index(key, &leaf);
    if (const toml::table* t = node.as_table(); t && j && leaf.empty()) {  // [sphere.<j>]
      scene.entries["sphere.enabled"] = SceneEntry{true, where};
      spheres.emplace(*j, where);
      walk(scene, *t, key, spheres);
      continue;
    }
    if (const toml::table* t = node.as_table()) {
      bool is_section = false;
      for (const auto& s : schema())
        if (s.key.rfind(key + ".", 0) == 0) is_section = true;
      if (!is_section) fail(where, key, "unknown section" + did_you_mean(key, true));
      if (key == "sphere") scene.entries["sphere.enabled"] = SceneEntry{true, where};
      walk(scene, *t, key, spheres);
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
      o << "cell size " << h << " m does not tile the box: " << "xyz"[d] << " extent " << box[d]
        << " m is " << cells << " cells (expected a whole number; box set at "
        << entry(s, "grid.box").origin << ")";
      fail(entry(s, "grid.cell_size").origin, "grid.cell_size", o.str());
    }
    if (n > 4096) fail(entry(s, "grid.cell_size").origin, "grid.cell_size", "more than 4096 cells along " + std::string(1, "xyz"[d]));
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
  c.bed.kind = bed_kind == "ideal"    ? BedKind::Ideal
               : bed_kind == "frozen"   ? BedKind::Frozen
               : bed_kind == "particles" ? BedKind::Particles
                                         : BedKind::None;
  if (c.bed.kind == BedKind::Frozen) {
    c.bed.file = str(s, "bed.file");
    if (c.bed.file.empty())
      fail(entry(s, "bed.kind").origin, "bed.file", "a frozen bed needs bed.file (a packed bed written by fictio pack)");
    if (!std::filesystem::is_regular_file(c.bed.file))
      fail(entry(s, "bed.file").origin, "bed.file", "no such file: " + c.bed.file);
  }
  c.bed.particle_diameter_m = num(s, "bed.particle_diameter");
  c.bed.particle_fraction = num(s, "bed.particle_fraction");
  c.bed.height_m = num(s, "bed.height");
  c.bed.max_particle_fraction = num(s, "bed.max_particle_fraction");
  if (c.bed.height_m > box[2])
    fail(entry(s, "bed.height").origin, "bed.height", "bed top above the box (" + format_value(box[2]) + " m)");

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
        if constexpr (std::is_same_v<T, bool>) o << (x ? "true" : "false");
        else if constexpr (std::is_same_v<T, std::string>) o << '"' << x << '"';
        else if constexpr (std::is_same_v<T, Vec3>) o << "[" << x[0] << ", " << x[1] << ", " << x[2] << "]";
        else o << x;
      },
      v);
  return o.str();
}

std::vector<KeyInfo> scene_keys() {
  static const char* const types[] = {"number", "integer", "bool", "string", "3 numbers"};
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
    throw SceneError(path + ":" + std::to_string(src.begin.line) + ": TOML syntax error: " +
                     std::string(e.description()));
  }
  SphereTables tables;
  walk(scene, table, "", tables);
  for (const auto& [j, where] : tables)  // counted from 0 without gaps, as the outputs are
    if (j >= tables.size())
      fail(where, "sphere." + std::to_string(j),
           "spheres are counted from 0 without gaps: expected sphere." +
               std::to_string(tables.size() - 1) + " or lower here (" +
               std::to_string(tables.size()) + " sphere tables)");
  scene.sphere_count = tables.size();
  for (const auto& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw SceneError("--set " + o + ": expected key=value");
    const std::string key = o.substr(0, eq), text = o.substr(eq + 1);
    const KeySpec* spec = find_any_spec(key);
    const std::string where = "--set " + o;
    if (!spec) fail(where, key, "unknown key" + did_you_mean(key));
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
      scene.entries[s.key] = SceneEntry{scene.entries.at(s.inherits).value, "inherited from " + s.inherits};
  // each sphere's own keys; unset, the sphere takes sphere.<leaf>'s value (sphere.enabled =
  // false: no spheres, their keys dropped)
  const bool on = std::get<bool>(scene.entries.at("sphere.enabled").value);
  scene.sphere_count = on ? std::max<std::size_t>(scene.sphere_count, 1) : 0;
  for (auto it = scene.entries.begin(); it != scene.entries.end();)
    it = sphere_index(it->first) && !on ? scene.entries.erase(it) : std::next(it);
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
