#include "io/plan_scene.hpp"

#include <sstream>

#include "io/json.hpp"

namespace fictio::io {

// The engine's own mappings (core/step): what `check` prints is what a run builds.

PlanScene plan_scene_dem(bool packing) {
  PlanScene p;
  p.solids = PlanScene::Solids::Dem;
  p.gas = PlanScene::Gas::None;
  p.packing = packing;
  p.output = true;
  return p;
}

namespace {
void write_stages(std::ostringstream& o, const std::vector<Stage>& v, const std::string& pad) {
  o << "[";
  for (std::size_t s = 0; s < v.size(); ++s) {
    o << (s ? ",\n" : "\n") << pad << "  {\"id\": " << json_string(v[s].id)
      << ", \"label\": " << json_string(v[s].label) << ", \"after\": [";
    for (std::size_t a = 0; a < v[s].after.size(); ++a)
      o << (a ? ", " : "") << json_string(v[s].after[a]);
    o << "]}";
  }
  o << (v.empty() ? "]" : "\n" + pad + "]");
}
}  // namespace

std::string plan_json(const Plan& plan, int indent) {
  const std::string pad(std::size_t(indent), ' ');
  std::ostringstream o;
  o << "{\n" << pad << "\"kind\": " << json_string(plan.kind) << ",\n";
  o << pad << "\"setup\": ";
  write_stages(o, plan.setup, pad);
  o << ",\n" << pad << "\"first_step\": ";
  write_stages(o, plan.first_step, pad);
  o << ",\n" << pad << "\"step\": ";
  write_stages(o, plan.step, pad);
  o << ",\n" << pad << "\"substep\": ";
  write_stages(o, plan.substep, pad);
  o << "\n" << pad.substr(0, pad.size() >= 2 ? pad.size() - 2 : 0) << "}";
  return o.str();
}

namespace {
bool set_by_scene(const SceneEntry& e) {
  return e.origin != "default" && e.origin.rfind("inherited", 0) != 0;
}
bool starts(const std::string& key, const char* prefix) { return key.rfind(prefix, 0) == 0; }

// Why `key` is idle in a plan of `kind` ("" when it is used).
std::string idle_reason(const Scene& s, const std::string& key, const std::string& kind) {
  const bool gas = kind == "gas", coupled = kind == "coupled",
             dem = kind == "dem" || kind == "pack";
  const bool transient = coupled || (gas && s.config.gas.transient);
  const std::string bed = std::get<std::string>(s.entries.at("bed.kind").value);
  const bool bed_file = !std::get<std::string>(s.entries.at("bed.file").value).empty();
  static const char* const steady_only[] = {"run.max_iterations", "run.min_iterations",
                                            "run.force_tolerance", "output.every"};
  static const char* const transient_only[] = {"run.outer_iterations", "output.interval",
                                               "forces.average_window"};
  static const char* const dem_only[] = {"bed.particle_count",
                                         "bed.particle_density",
                                         "bed.seed",
                                         "bed.pack_cache",
                                         "dem.",
                                         "contact.",
                                         "pack.",
                                         "phases.",
                                         "time.",
                                         "coupling.",
                                         "sphere.place",
                                         "run.seed",
                                         "bed.nominal_bulk_density",
                                         "output.particles",
                                         "output.particle_forces"};
  if (gas) {
    for (const char* k : dem_only)
      if (starts(key, k)) return "DEM and coupled runs only (bed.kind = \"" + bed + "\")";
    if (starts(key, "guard."))
      return "coupled runs only (a gas run's own guard: |u| below 10^3 u0 / min ε)";
    if (starts(key, "checkpoint.")) return "coupled runs only (a gas run is not checkpointed)";
    if (key == "sphere.density" || key == "sphere.velocity" || key == "sphere.angular_velocity")
      return "a gas run holds its spheres fixed";
    if (key == "bed.particle_fraction" && bed != "ideal") return "the ideal bed only";
    if (key == "bed.file" && bed != "frozen") return "frozen and DEM beds only";
  }
  if (gas && !transient) {
    for (const char* k : transient_only)
      if (key == k) return "transient runs only (gas.mode = \"steady\")";
    if (key == "run.dt" || key == "run.end_time")
      return "transient runs only (gas.mode = \"steady\")";
  }
  if (transient)
    for (const char* k : steady_only)
      if (key == k) return "steady gas runs only (this run is transient)";
  if (coupled) {
    if (key == "forces.average_window" || key == "run.initial_state")
      return "fixed-sphere gas runs only (the coupled run reports forces per step)";
    if (key == "bed.particle_fraction") return "the ideal bed only";
    if (key == "dem.steps" || key == "dem.output_every") return "DEM runs without gas only";
    if (key == "time.overlap_correction" && !std::get<bool>(s.entries.at("time.overlap").value))
      return "explicit coupling only (time.overlap = true)";
    if (bed_file && (starts(key, "pack.") || key == "bed.pack_cache" || key == "bed.seed" ||
                     key == "bed.particle_count" || key == "bed.height"))
      return "packing only (the bed comes from bed.file)";
  }
  if (dem) {
    if (starts(key, "guard.") || starts(key, "checkpoint."))
      return "coupled runs only (a DEM scene without gas)";
    for (const char* k :
         {"gas.", "fpm.", "phases.", "time.", "coupling.", "run.", "output.", "forces.",
          "bed.particle_fraction", "bed.pack_cache", "bed.nominal_bulk_density", "sphere.place"})
      if (starts(key, k) && key != "run.end_time" && key != "coupling.enabled")
        return "gas and coupled runs only (a DEM scene without gas)";
    // one DEM scene serves `fictio pack` and `fictio run` (dem.steps, pack.* are not flagged)
    if (kind == "pack" && key == "run.end_time")
      return "fictio run of a DEM scene only (fictio pack settles by pack.*)";
  }
  return "";
}
}  // namespace

bool key_used_by_plan(const Scene& s, const std::string& key, const Plan& plan) {
  if (plan.kind == "coupled" && (key == "run.dt" || key == "gas.mode" || key == "dem.periodic"))
    return false;  // the coupled plan's own: dem.dt × time.dem_substeps, transient, walls
  return idle_reason(s, key, plan.kind).empty();
}

std::vector<std::string> unused_key_warnings(const Scene& s, const Plan& plan) {
  auto place = [&](const std::string& key) {
    return s.entries.at(key).origin + ": key '" + key + "'";
  };
  if (plan.kind == "coupled") {
    if (set_by_scene(s.entries.at("run.dt")))
      throw SceneError(place("run.dt") +
                       ": not used by a coupled run: its gas time step is dem.dt "
                       "× time.dem_substeps (set those instead)");
    if (set_by_scene(s.entries.at("gas.mode")) && s.config.gas.transient == false)
      throw SceneError(place("gas.mode") +
                       ": a coupled run's gas is transient; expected "
                       "\"transient\" or unset");
    if (!std::get<std::string>(s.entries.at("dem.periodic").value).empty())
      throw SceneError(place("dem.periodic") +
                       ": the coupled gas has walls on all four sides; "
                       "a periodic DEM beside it would carry particles through a gas wall "
                       "(expected \"\")");
  }
  std::vector<std::string> out;
  for (const KeyInfo& k : resolved_keys(s)) {
    const SceneEntry& e = s.entries.at(k.key);
    if (!set_by_scene(e) || k.key == "sphere.enabled") continue;
    const std::string one = sphere_template_key(k.key);  // a sphere's key: as its template
    const std::string why = idle_reason(s, one.empty() ? k.key : one, plan.kind);
    if (!why.empty())
      out.push_back("warning: " + place(k.key) + ": not used by this " + plan.kind +
                    " run: " + why);
  }
  return out;
}

}  // namespace fictio::io
