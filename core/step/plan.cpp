#include "core/step/plan.hpp"

#include <algorithm>
#include <sstream>

namespace fictio {

namespace {
using S = PlanScene;

std::string solids_label(const PlanScene& s) {
  switch (s.solids) {
    case S::Solids::Ideal:
      return "ideal bed, prescribed ε_p (1 − α_s) below the bed top [§8.2]";
    case S::Solids::Frozen:
      return "frozen packed bed, particles inside a sphere carved out, cloud-in-cell ε_p [§9]";
    default:
      return "";
  }
}

}  // namespace

// The DEM sub-step, run time.dem_substeps times by the `dem` stage (or once per step alone).
std::vector<Stage> dem_substep_stages() {
  return {
      {stage::integration, "half kick and drift (velocity Verlet, gravity) [Eq. 23]", {}},
      {stage::contact_search, "cell-linked lists, neighbour lists with skin", {stage::integration}},
      {stage::contact_forces,
       "linear spring, dash-pot, Coulomb slider [Eqs. 24, 26]; in a shallow bed the "
       "particles' next integration rides along, row by row",
       {stage::contact_search}},
  };
}

namespace {

void add(std::vector<Stage>& v, Stage s) { v.push_back(std::move(s)); }

std::vector<Stage> coupled_step(const PlanScene& s, bool explicit_dem) {
  std::vector<Stage> v;
  const std::string correction =
      explicit_dem && s.coupling == S::Coupling::ExplicitCorrected
          ? "; then the lag corrected: velocities and positions get what these forces add over the "
            "sub-steps beyond the lagged ones"
          : "";
  add(v, {stage::deposit, "ε_p, U_p by cloud-in-cell [§9]", {}});
  std::vector<std::string> before_fractions{stage::deposit};
  if (s.moving_spheres > 0) {
    add(v, {stage::subdivision,
            "ε_sj of the " + std::to_string(s.moving_spheres) +
                " moving sphere(s) [Eq. 18], beside the deposit",
            {}});
    before_fractions.push_back(stage::subdivision);
  }
  add(v, {stage::fractions,
          std::string("ε [Eq. 8] with the ε_p cap, U_FPM [Eqs. 15, 17], β_FPM "
                      "[Eqs. 10-14, §6]") +
              (s.ideal_bed_too ? ", plus the prescribed bed at rest" : ""),
          before_fractions});
  add(v, {stage::gas, "SIMPLEC outer iterations (transient) [Eqs. 1-7, 9]", {stage::fractions}});
  const std::string dem_label =
      "DEM sub-steps (integration, contact search, contact forces) with the gas forces of the " +
      std::string(explicit_dem ? "step before, beside the gas" : "gas step just solved");
  if (explicit_dem) add(v, {stage::dem, dem_label, {stage::fractions}});
  // explicit: the new forces are written once the DEM has used the old ones
  std::vector<std::string> before_exchange{stage::gas};
  if (explicit_dem) before_exchange.push_back(stage::dem);
  add(v, {stage::exchange, "per cell κ = β/(1 − ε), ũ, ∇p, the boundary share [Eq. 9]",
          before_exchange});
  add(v, {stage::particle_forces,
          "drag and pressure gradient [Eq. 25]" + correction,
          {stage::exchange}});
  std::vector<std::string> before_dem{stage::particle_forces};
  if (s.fixed_spheres + s.moving_spheres > 0) {
    add(v, {stage::sphere_forces,
            "sphere forces and torques [Eqs. 27, 28], beside the particles'" +
                (s.moving_spheres > 0 ? correction : std::string()),
            {stage::exchange}});
    before_dem.push_back(stage::sphere_forces);
  }
  if (!explicit_dem) add(v, {stage::dem, dem_label, before_dem});
  const std::vector<std::string> before_monitor =
      explicit_dem ? before_dem : std::vector<std::string>{stage::dem};
  add(v, {stage::monitor, "trajectory, numerical trouble, phase, settle rule", before_monitor});
  if (s.output)
    add(v, {stage::output,
            std::string("output when due: a copy of particles, spheres, gas fields") +
                (s.isosurface ? ", void-fraction isosurface" : "") +
                ", written on the output thread beside the next steps",
            {stage::monitor}});
  return v;
}

void write_stages(std::ostringstream& o, const std::vector<Stage>& v, const char* indent) {
  for (const Stage& s : v) {
    o << indent << s.id << ": " << s.label;
    if (!s.after.empty()) {
      o << "  (after";
      for (const auto& a : s.after) o << " " << a;
      o << ")";
    }
    o << "\n";
  }
}

std::string quoted(const std::string& s) {
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\\\"") : std::string(1, c);
  return q + "\"";
}

void write_cluster(std::ostringstream& o, const std::string& name, const std::string& title,
                   const std::vector<Stage>& v) {
  o << "  subgraph cluster_" << name << " {\n    label=" << quoted(title) << ";\n";
  for (const Stage& s : v)
    o << "    " << name << "_" << s.id << " [label=" << quoted(s.id + "\n" + s.label) << "];\n";
  for (const Stage& s : v)
    for (const auto& a : s.after)
      o << "    " << name << "_" << a << " -> " << name << "_" << s.id << ";\n";
  o << "  }\n";
}
}  // namespace

Plan make_plan(const PlanScene& s) {
  Plan p;
  // DEM alone, packing
  if (s.gas == S::Gas::None) {
    p.kind = s.packing ? "pack" : "dem";
    p.step = dem_substep_stages();
    add(p.step, {stage::monitor,
                 s.packing ? "kinetic energy, settle rule" : "kinetic energy",
                 {stage::contact_forces}});
    if (s.output) add(p.step, {stage::output, "output when due: particles", {stage::monitor}});
    return p;
  }
  // the coupled bed
  if (s.solids == S::Solids::Dem) {
    p.kind = "coupled";
    if (s.fixed_spheres > 0)
      add(p.setup,
          {stage::subdivision,
           "ε_sj of the " + std::to_string(s.fixed_spheres) + " fixed sphere(s), once [Eq. 18]",
           {}});
    const bool explicit_dem = s.coupling != S::Coupling::Sequential;
    p.step = coupled_step(s, explicit_dem);
    if (explicit_dem) p.first_step = coupled_step(s, false);
    p.substep = dem_substep_stages();
    return p;
  }
  // a gas run with a prescribed (ideal or frozen) bed and fixed spheres
  p.kind = "gas";
  if (s.fixed_spheres > 0)
    add(p.setup, {stage::subdivision,
                  "ε_sj of the " + std::to_string(s.fixed_spheres) +
                      " fixed sphere(s), one task each [Eq. 18]",
                  {}});
  std::vector<std::string> before_fractions;
  if (s.fixed_spheres > 0) before_fractions.push_back(stage::subdivision);
  if (s.solids != S::Solids::None) {
    // ε_p (1 − α_s), and the carving, need the spheres' fractions
    add(p.setup, {stage::solids, solids_label(s), before_fractions});
    before_fractions = {stage::solids};
  }
  add(p.setup, {stage::fractions, "ε [Eq. 8]", before_fractions});
  const bool steady = s.gas == S::Gas::Steady;
  add(p.step, {stage::beta, "drag coefficients β_FPM from the current gas [Eqs. 10-14, §6]", {}});
  add(p.step, {stage::gas,
               std::string(steady ? "one SIMPLEC iteration (steady)"
                                  : "SIMPLEC outer iterations of one time step (transient)") +
                   " [Eqs. 1-7, 9]",
               {stage::beta}});
  std::vector<std::string> before_monitor{stage::gas};
  if (s.fixed_spheres > 0) {
    add(p.step, {stage::exchange, "per cell κ = β/(1 − ε), ũ, ∇p [Eq. 9]", {stage::gas}});
    add(p.step,
        {stage::sphere_forces, "sphere forces and torques [Eqs. 27, 28]", {stage::exchange}});
    before_monitor = {stage::sphere_forces};
  }
  add(p.step,
      {stage::monitor,
       steady ? "residual, force change (steady convergence)" : "residual, force or inlet pressure",
       before_monitor});
  if (s.output)
    add(p.step, {stage::output,
                 std::string("output when due: gas fields") +
                     (s.isosurface ? ", void-fraction isosurface" : ""),
                 {stage::monitor}});
  return p;
}

bool Plan::has(std::string_view id) const {
  auto in = [&](const std::vector<Stage>& v) {
    return std::any_of(v.begin(), v.end(), [&](const Stage& s) { return s.id == id; });
  };
  return in(step) || in(setup);
}

bool Plan::in_step(std::string_view id) const {
  return std::any_of(step.begin(), step.end(), [&](const Stage& s) { return s.id == id; });
}

std::vector<std::string> Plan::step_ids() const {
  std::vector<std::string> ids;
  for (const Stage& s : step) ids.push_back(s.id);
  return ids;
}

std::string Plan::text() const {
  std::ostringstream o;
  o << "plan (" << kind << "):\n";
  if (!setup.empty()) {
    o << "  once, at set-up:\n";
    write_stages(o, setup, "    ");
  }
  if (!first_step.empty()) {
    o << "  the first step, sequential:\n";
    write_stages(o, first_step, "    ");
  }
  o << "  each step:\n";
  write_stages(o, step, "    ");
  if (!substep.empty()) {
    o << "  each DEM sub-step (within dem):\n";
    write_stages(o, substep, "    ");
  }
  return o.str();
}

std::string Plan::dot() const {
  std::ostringstream o;
  o << "digraph plan {\n  rankdir=TB;\n  node [shape=box, fontname=\"Helvetica\"];\n"
    << "  label=" << quoted("fictio plan: " + kind) << ";\n";
  if (!setup.empty()) write_cluster(o, "setup", "once, at set-up", setup);
  if (!first_step.empty()) write_cluster(o, "first", "the first step (sequential)", first_step);
  write_cluster(o, "step", "each step", step);
  if (!substep.empty()) write_cluster(o, "substep", "each DEM sub-step", substep);
  o << "}\n";
  return o.str();
}

}  // namespace fictio
