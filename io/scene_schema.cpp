// The scene schema: every key with its type, default, unit, meaning and allowed values (what
// `fictio keys` lists and the validator in io/scene.cpp checks).
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "io/scene_detail.hpp"

namespace fictio::io::detail {

std::string number_text(double x) { return format_value(SceneValue(x)); }

namespace {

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
  static const char* const leaves[] = {"stiffness_normal", "stiffness_tangential", "restitution",
                                       "friction"};
  std::vector<KeySpec> extra;
  for (const char* w : walls)
    for (const char* pair : {"particle_wall", "sphere_wall"})
      for (const char* leaf : leaves) {
        const std::string parent = std::string("contact.") + pair + "." + leaf;
        const auto it = std::find_if(keys.begin(), keys.end(),
                                     [&](const KeySpec& k) { return k.key == parent; });
        KeySpec k = *it;
        const bool sphere = std::string(pair) == "sphere_wall";
        k.key = std::string("contact.wall_") + w + "." + (sphere ? "sphere_" : "") + leaf;
        k.description = std::string("wall ") + w + ": " + (sphere ? "sphere" : "particle") + " " +
                        it->description.substr(it->description.find(' ') + 1);
        k.inherits = parent;
        extra.push_back(std::move(k));
      }
  auto last = std::find_if(keys.rbegin(), keys.rend(),
                           [](const KeySpec& k) { return k.key.rfind("contact.", 0) == 0; });
  keys.insert(last.base(), extra.begin(), extra.end());
  return keys;
}

}  // namespace

const std::vector<KeySpec>& schema() {
  static const std::vector<KeySpec> keys = with_wall_laws({
      {"grid.box", Type::Vector, Vec3{0.15, 0.15, 0.60}, "m",
       "box size (x, y, z); z is the flow direction", positive()},
      {"grid.cell_size", Type::Number, 0.005, "m", "uniform cell size Δx; must tile the box",
       positive()},
      {"gas.density", Type::Number, 1.205, "kg/m3", "gas density ρ_f", positive()},
      {"gas.viscosity", Type::Number, 1.81e-5, "Pa s", "gas dynamic viscosity μ_f", positive()},
      {"gas.superficial_velocity", Type::Number, 1.127, "m/s", "inflow superficial velocity u0",
       positive()},
      {"gas.mode",
       Type::String,
       std::string("steady"),
       "",
       "steady (pseudo-time SIMPLEC) or transient (implicit Euler)",
       {},
       {"steady", "transient"}},
      {"gas.walls",
       Type::String,
       std::string("slip"),
       "",
       "side walls: slip or no-slip",
       {},
       {"slip", "no-slip"}},
      {"gas.drag_law",
       Type::String,
       std::string("ergun-wen-yu"),
       "",
       "drag correlation: ergun-wen-yu (Ergun for ε ≤ 0.8, Wen–Yu above [Eqs. 10–13]) or "
       "di-felice",
       {},
       {"ergun-wen-yu", "di-felice"}},
      {"gas.velocity_relaxation", Type::Number, 0.9, "", "momentum under-relaxation α_u",
       half_open_unit()},
      {"gas.momentum_sweeps", Type::Integer, 1LL, "",
       "red-black Gauss-Seidel sweeps per momentum solve", at_least(1)},
      {"gas.pressure_solver",
       Type::String,
       std::string("mg-pcg"),
       "",
       "pressure correction: mg-pcg (multigrid-preconditioned CG), pcg (Jacobi) or eigen-cg "
       "(incomplete Cholesky)",
       {},
       {"mg-pcg", "pcg", "eigen-cg"}},
      {"gas.pressure_tolerance", Type::Number, 0.05, "",
       "relative residual of each pressure-correction solve", open_unit()},
      {"bed.kind",
       Type::String,
       std::string("ideal"),
       "",
       "ideal (prescribed particle fraction), frozen (a packed bed from bed.file, held still), "
       "none, or particles (DEM)",
       {},
       {"ideal", "frozen", "none", "particles"}},
      {"bed.particle_diameter", Type::Number, 2.0e-3, "m", "particle diameter d_p", positive()},
      {"bed.particle_fraction", Type::Number, 0.6, "",
       "particle volume fraction ε_p of the ideal bed", between(0.0, 1.0, true, false)},
      {"bed.height", Type::Number, 0.0, "m", "bed top; 0 fills the box", non_negative()},
      {"bed.max_particle_fraction", Type::Number, 0.64, "",
       "packing limit in the part of a sphere cell outside the sphere: the deposited ε_p "
       "≤ this × (1 − α_s) (frozen and DEM beds)",
       open_unit()},
      {"fpm.d_fic_over_dp", Type::Number, 0.5, "",
       "fictitious particle diameter d_fic / d_p (cut cells)", positive()},
      {"fpm.eps_fic", Type::Number, 0.74, "", "fictitious particle fraction ε_fic inside a sphere",
       open_unit()},
      {"fpm.beta_inside_factor", Type::Number, 1000.0, "",
       "β at α_s = 1 as a multiple of β_Ergun(0.4, d_p) [Eq. 30]", positive()},
      {"fpm.subdivisions", Type::Integer, 10LL, "",
       "sub-cells per direction for the sphere volume fraction", between(1, 64, true, true)},
      // large spheres: [sphere] is one, each [[sphere]] table (or [sphere.<j>]) one more; the
      // keys below are every sphere's defaults, sphere.<j>.<leaf> (j from 0) one sphere's own
      {"sphere.enabled", Type::Bool, false, "",
       "large spheres are present (true when [sphere] or [[sphere]] is given; false: none)"},
      {"sphere.diameter", Type::Number, 0.04, "m",
       "sphere diameter d_s (one sphere's: sphere.<j>.diameter, j from 0 in [[sphere]] order; "
       "unset, this)",
       positive()},
      {"sphere.density", Type::Number, 1530.0, "kg/m3", "sphere density ρ_s (sphere.<j>.density)",
       positive()},
      {"sphere.position", Type::Vector, Vec3{0.075, 0.075, 0.2}, "m",
       "sphere centre (sphere.<j>.position)"},
      {"sphere.fixed", Type::Bool, true, "", "sphere held fixed (sphere.<j>.fixed)"},
      {"sphere.velocity", Type::Vector, Vec3{0.0, 0.0, 0.0}, "m/s",
       "DEM and coupled runs: a free sphere's initial velocity (sphere.<j>.velocity)"},
      {"sphere.angular_velocity", Type::Vector, Vec3{0.0, 0.0, 0.0}, "rad/s",
       "DEM and coupled runs: a free sphere's initial spin ω (sphere.<j>.angular_velocity)"},
      {"run.end_time", Type::Number, 0.0, "s",
       "stop at this simulated time, whatever the phase (0: no limit; a transient gas run needs > "
       "0; coupled and DEM runs stop at the first step at or past it)",
       non_negative()},
      {"run.dt", Type::Number, 1.0e-5, "s", "transient: gas time step", positive()},
      {"run.max_iterations", Type::Integer, 2000LL, "", "steady: iteration cap", at_least(1)},
      {"run.min_iterations", Type::Integer, 10LL, "",
       "steady: iterations before convergence is tested", at_least(1)},
      {"run.tolerance", Type::Number, 1.0e-5, "",
       "converged when the continuity residual Σ|ṁ|/ṁ_in falls below this", positive()},
      {"run.force_tolerance", Type::Number, 1.0e-3, "",
       "steady: allowed relative F_D change over the last tenth of iterations", positive()},
      {"run.initial_state",
       Type::String,
       std::string("estimate"),
       "",
       "gas at the start: estimate (uniform inflow, 1-D pressure from β) or rest (u = 0, p = 0)",
       {},
       {"estimate", "rest"}},
      {"run.outer_iterations", Type::Integer, 20LL, "",
       "transient: SIMPLE iterations per step (cap)", at_least(1)},
      {"forces.average_window", Type::Number, 0.0, "s",
       "transient: force-averaging window (0: last tenth of the steps; steady runs always use the "
       "last tenth of the iterations)",
       non_negative()},
      {"output.fields", Type::Bool, true, "", "write gas fields as VTK"},
      {"output.every", Type::Integer, 0LL, "",
       "steady: snapshot every N iterations (0: final only)", at_least(0)},
      {"output.interval", Type::Number, 0.0, "s", "transient: snapshot interval (0: final only)",
       non_negative()},
      {"output.isosurface", Type::Number, 0.8, "",
       "ε of the void-fraction isosurface written with the fields (0: none)",
       between(0.0, 1.0, true, false)},
      // DEM (bed.kind = "particles"): particles, walls, contact laws, packing (core/dem)
      {"bed.particle_count", Type::Integer, 0LL, "",
       "DEM: particles to rain; 0: as many as fill bed.height at packing 0.62", at_least(0)},
      {"bed.particle_density", Type::Number, 2500.0, "kg/m3", "DEM: particle density", positive()},
      {"bed.file", Type::String, std::string(""), "",
       "packed-bed file written by fictio pack, for frozen and DEM beds; DEM, empty: rain and "
       "settle"},
      {"bed.seed", Type::Integer, 1LL, "", "DEM: random seed of the rain", at_least(0)},
      // the bed's sizes and species (core/dem/size_distribution.hpp, io/scene_species.cpp)
      {"bed.size_distribution.kind",
       Type::String,
       std::string("single"),
       "",
       "particle diameters: single (bed.particle_diameter), list (diameters, fractions), normal "
       "or lognormal (mean, sd, min, max); not single: the model's one d_p (β at α_s = 1, d_fic) "
       "is the distribution's Sauter mean d_32, shown by fictio check",
       {},
       {"single", "list", "normal", "lognormal"}},
      {"bed.size_distribution.basis",
       Type::String,
       std::string("volume"),
       "",
       "the fractions (or the law) are of the solids volume or of the particle number",
       {},
       {"volume", "number"}},
      {"bed.size_distribution.diameters", Type::List, NumberList{2.0e-3}, "m",
       "list: the size classes' diameters", positive()},
      {"bed.size_distribution.fractions", Type::List, NumberList{1.0}, "",
       "list: each class's fraction (Σ = 1)", non_negative()},
      {"bed.size_distribution.mean", Type::Number, 2.0e-3, "m",
       "normal, lognormal: the mean of the diameter", positive()},
      {"bed.size_distribution.sd", Type::Number, 2.0e-4, "m",
       "normal, lognormal: the standard deviation of the diameter", positive()},
      {"bed.size_distribution.min", Type::Number, 1.0e-3, "m",
       "normal, lognormal: the smallest diameter (the law is truncated)", positive()},
      {"bed.size_distribution.max", Type::Number, 3.0e-3, "m",
       "normal, lognormal: the largest diameter (> min)", positive()},
      // particle species: each [[bed.species]] table one (bed.species.<j>.<leaf>, j from 0);
      // the keys below are every species' defaults; none given: one of bed.particle_density
      {"bed.species.name", Type::String, std::string(""), "",
       "a species' name (bed.species.<j>.name; empty: \"species j\")"},
      {"bed.species.density",
       Type::Number,
       2500.0,
       "kg/m3",
       "a species' particle density (bed.species.<j>.density)",
       positive(),
       {},
       "bed.particle_density"},
      {"bed.species.fraction", Type::Number, 1.0, "",
       "a species' share of the bed's solids volume (bed.species.<j>.fraction; Σ = 1)",
       between(0.0, 1.0, true, true)},
      {"bed.species.stiffness_normal",
       Type::Number,
       800.0,
       "N/m",
       "a species' particle–particle k_n (unlike species: the springs in series)",
       positive(),
       {},
       "contact.particle_particle.stiffness_normal"},
      {"bed.species.stiffness_tangential",
       Type::Number,
       200.0,
       "N/m",
       "a species' particle–particle k_t (unlike species: in series)",
       non_negative(),
       {},
       "contact.particle_particle.stiffness_tangential"},
      {"bed.species.restitution",
       Type::Number,
       0.9,
       "",
       "a species' particle–particle e (unlike species: the mean of the two)",
       half_open_unit(),
       {},
       "contact.particle_particle.restitution"},
      {"bed.species.friction",
       Type::Number,
       0.5,
       "",
       "a species' particle–particle μ (unlike species: the mean of the two)",
       non_negative(),
       {},
       "contact.particle_particle.friction"},
      {"dem.dt", Type::Number, 7.0e-5, "s", "DEM time step", positive()},
      {"dem.gravity", Type::Vector, Vec3{0.0, 0.0, -9.81}, "m/s2", "gravity"},
      {"dem.skin", Type::Number, 0.5, "",
       "neighbour-list skin / d_p (rebuild when a body moved skin/2)", positive()},
      {"dem.walls", Type::String, std::string("x0 x1 y0 y1 z0"), "",
       "box planes that are walls: x0 x1 y0 y1 z0 z1, all or none"},
      {"dem.periodic", Type::String, std::string(""), "",
       "periodic directions, e.g. \"xy\" (their walls are dropped); DEM alone only: a coupled run "
       "refuses it (the gas has walls)"},
      {"dem.steps", Type::Integer, 1000LL, "",
       "DEM run: timed steps after loading or packing the bed", at_least(0)},
      {"dem.output_every", Type::Integer, 0LL, "",
       "DEM run: write particles every N steps (0: first and last only)", at_least(0)},
      {"contact.particle_particle.stiffness_normal", Type::Number, 800.0, "N/m",
       "particle–particle normal spring k_n", positive()},
      {"contact.particle_particle.stiffness_tangential", Type::Number, 200.0, "N/m",
       "particle–particle tangential spring k_t", non_negative()},
      {"contact.particle_particle.restitution", Type::Number, 0.9, "",
       "particle–particle restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.particle_particle.friction", Type::Number, 0.5, "",
       "particle–particle Coulomb friction coefficient μ", non_negative()},
      {"contact.particle_sphere.stiffness_normal", Type::Number, 800.0, "N/m",
       "particle–sphere normal spring k_n", positive()},
      {"contact.particle_sphere.stiffness_tangential", Type::Number, 200.0, "N/m",
       "particle–sphere tangential spring k_t", non_negative()},
      {"contact.particle_sphere.restitution", Type::Number, 0.9, "",
       "particle–sphere restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.particle_sphere.friction", Type::Number, 0.5, "",
       "particle–sphere Coulomb friction coefficient μ", non_negative()},
      {"contact.sphere_sphere.stiffness_normal", Type::Number, 800.0, "N/m",
       "sphere–sphere normal spring k_n", positive()},
      {"contact.sphere_sphere.stiffness_tangential", Type::Number, 200.0, "N/m",
       "sphere–sphere tangential spring k_t", non_negative()},
      {"contact.sphere_sphere.restitution", Type::Number, 0.9, "",
       "sphere–sphere restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.sphere_sphere.friction", Type::Number, 0.5, "",
       "sphere–sphere Coulomb friction coefficient μ", non_negative()},
      {"contact.particle_wall.stiffness_normal", Type::Number, 800.0, "N/m",
       "particle–wall normal spring k_n", positive()},
      {"contact.particle_wall.stiffness_tangential", Type::Number, 200.0, "N/m",
       "particle–wall tangential spring k_t", non_negative()},
      {"contact.particle_wall.restitution", Type::Number, 0.9, "",
       "particle–wall restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.particle_wall.friction", Type::Number, 0.5, "",
       "particle–wall Coulomb friction coefficient μ", non_negative()},
      {"contact.sphere_wall.stiffness_normal", Type::Number, 800.0, "N/m",
       "sphere–wall normal spring k_n", positive()},
      {"contact.sphere_wall.stiffness_tangential", Type::Number, 200.0, "N/m",
       "sphere–wall tangential spring k_t", non_negative()},
      {"contact.sphere_wall.restitution", Type::Number, 0.9, "",
       "sphere–wall restitution e (sets the dash-pot)", half_open_unit()},
      {"contact.sphere_wall.friction", Type::Number, 0.5, "",
       "sphere–wall Coulomb friction coefficient μ", non_negative()},
      // DEM–CFD coupling (bed.kind = "particles" and coupling.enabled): phases of §8.3
      {"coupling.enabled", Type::Bool, false, "",
       "DEM particles and free spheres in the transient gas (two-way FPM coupling)"},
      {"time.dem_substeps", Type::Integer, 1LL, "",
       "DEM steps per gas step (gas Δt = dem.dt × this)", at_least(1)},
      {"time.overlap", Type::Bool, false, "",
       "run each gas step's DEM sub-steps beside its SIMPLE iterations (gas forces lagged one gas "
       "step)"},
      {"time.overlap_correction", Type::Bool, true, "",
       "with time.overlap: after each gas step, add to each particle's and free sphere's velocity "
       "and position (and a sphere's spin) what that step's gas forces give over its sub-steps "
       "beyond the lagged ones (false: the plain lag, as CFDEMcoupling)"},
      {"phases.fluidize", Type::Number, 3.0, "s", "fluidization time at gas.superficial_velocity",
       non_negative()},
      {"phases.ramp_to", Type::Number, 0.0, "m/s",
       "> 0: u0 ramps linearly from gas.superficial_velocity to this over phases.fluidize",
       non_negative()},
      {"phases.ramp_down", Type::Number, 0.0, "s",
       "> 0: after phases.fluidize, u0 ramps linearly from phases.ramp_to back to "
       "gas.superficial_velocity over this time (defluidize)",
       non_negative()},
      {"phases.settle", Type::Number, 1.0, "s",
       "after the gas is stopped (inflow 0): settle at most this long (0: no settling phase)",
       non_negative()},
      {"phases.settle_kinetic_energy", Type::Number, 1.0e-9, "J",
       "settled when the particles' KE / N falls below this", positive()},
      {"sphere.place",
       Type::String,
       std::string("position"),
       "",
       "position (sphere.position), bed-surface (x, y of sphere.position, resting on the loaded "
       "bed's top) or random (resting there at x, y drawn from sphere.place_seed, at least the "
       "radius from the side walls, clear of the other spheres on the surface) (sphere.<j>.place)",
       {},
       {"position", "bed-surface", "random"}},
      {"sphere.place_seed", Type::Integer, 1LL, "",
       "coupled runs: seed of the x, y of spheres placed at random (place = \"random\"), drawn in "
       "sphere order",
       at_least(0)},
      {"run.seed", Type::Integer, 0LL, "",
       "coupled runs: > 0 perturbs the start (sphere x, y within ±d_p/2, particle velocities ±1 "
       "mm/s); fictio sweep --repeats sets it",
       at_least(0)},
      {"bed.pack_cache", Type::String, std::string(""), "",
       "coupled runs: packed-bed file reused between runs, packed and written there when missing; "
       "its name gets the particle count and a hash of every key that shapes the bed (grid.box, "
       "bed.*, dem.*, contact.*, pack.*) appended: another bed never matches"},
      {"bed.nominal_bulk_density", Type::Number, 1530.0, "kg/m3",
       "coupled runs: nominal bed bulk density ρ_b of the ratio ρ_s/ρ_b reported beside the "
       "measured one (docs/model.md §8.3: 1530)",
       positive()},
      {"output.particles", Type::Bool, true, "",
       "coupled runs: write particles (.vtp) with the fields"},
      {"output.particle_forces", Type::Bool, false, "",
       "coupled runs: particles.vtp also holds each body's fluid_force [Eq. 25] and "
       "contact_force (of the last DEM sub-step), float32 [N]"},
      // the numerical guard of coupled runs, checked every gas step (core/step/coupled_monitor.cpp)
      {"guard.max_speed", Type::Number, 50.0, "m/s",
       "coupled runs: numerical trouble (exit 3) when the gas on any face, a particle or a sphere "
       "moves faster than this",
       positive()},
      {"guard.min_void_fraction", Type::Number, 0.05, "",
       "coupled runs: numerical trouble (exit 3) when the void fraction ε of a cell falls below "
       "this (or rises above 1)",
       open_unit()},
      {"guard.max_overlap", Type::Number, 1.0, "",
       "coupled runs: numerical trouble (exit 3) when a contact overlaps by more than this share "
       "of the particle's radius (of the smaller one of a pair)",
       positive()},
      {"guard.max_kinetic_energy_per_particle", Type::Number, 0.01, "J",
       "coupled runs: numerical trouble (exit 3) when the solids' kinetic energy (particles and "
       "spheres) per particle rises above this (a bed without particles is not checked)",
       positive()},
      // checkpoints of coupled runs (io/checkpoint.hpp; fictio run SCENE --restart DIR)
      {"checkpoint.interval", Type::Number, 0.0, "s",
       "coupled runs: a checkpoint every this much simulated time (0: none by time)",
       non_negative()},
      {"checkpoint.wall_minutes", Type::Number, 20.0, "min",
       "coupled runs: a checkpoint every this many minutes of wall time (0: none by wall time); "
       "one is also written when a signal stops the run",
       non_negative()},
      {"checkpoint.keep", Type::Integer, 2LL, "", "coupled runs: the newest checkpoints kept",
       at_least(1)},
      {"pack.kinetic_energy_per_particle", Type::Number, 1.0e-10, "J",
       "pack: settled when KE / N falls below this", positive()},
      {"pack.max_steps", Type::Integer, 200000LL, "", "pack: step cap of each settling stage",
       at_least(1)},
      {"pack.final_steps", Type::Integer, 1000LL, "",
       "pack: minimum steps of stage B (the scene's own laws)", at_least(0)},
      {"pack.check_every", Type::Integer, 200LL, "", "pack: steps between kinetic-energy checks",
       at_least(1)},
      {"pack.settle_restitution", Type::Number, 0.9, "", "pack stage A restitution (all pairs)",
       half_open_unit()},
      {"pack.settle_friction", Type::Number, 0.2, "", "pack stage A friction (all pairs)",
       non_negative()},
      {"pack.loose_fraction", Type::Number, 0.3, "", "pack: solid fraction of the raining column",
       between(0.0, 0.4, false, false)},
  });
  return keys;
}

}  // namespace fictio::io::detail
