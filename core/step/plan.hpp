// The plan of a run: the one list of the stages a scene activates and of their edges (what each
// stage waits for within one step). Every kind of run is a plan: a gas run with an ideal or
// frozen bed and fixed spheres (steady or transient), DEM alone, packing, and the coupled bed
// with fixed or free spheres. core/step/step_graph.hpp turns a plan into a tbb::flow::graph;
// `fictio check` prints it and writes it as Graphviz .dot; summary.json carries it.
#pragma once
#include <string>
#include <string_view>
#include <vector>

namespace fictio {

// What a scene activates, as the plan needs it.
struct PlanScene {
  enum class Solids { None, Ideal, Frozen, Dem };
  enum class Gas { None, Steady, Transient };
  // coupled bed: sequential (the DEM sub-steps after this step's gas forces) or explicit (the
  // DEM of step n with the forces of step n − 1, beside the gas of step n), corrected (the
  // solids then given what step n's forces add beyond those of step n − 1) or not
  enum class Coupling { Sequential, Explicit, ExplicitCorrected };
  Solids solids = Solids::Ideal;
  Gas gas = Gas::Steady;
  Coupling coupling = Coupling::Sequential;
  int fixed_spheres = 0;
  int moving_spheres = 0;
  bool ideal_bed_too = false;  // a DEM bed with a prescribed bed at rest added (tests, §8.2)
  bool packing = false;        // DEM alone: rain and settle (fictio pack)
  bool output = true;          // snapshots written
  bool isosurface = false;     // the void-fraction isosurface with the fields
};

struct Stage {
  std::string id;                  // short name: "deposit", "gas", ... (timings, trace, .dot)
  std::string label;               // what it computes, with its equations
  std::vector<std::string> after;  // the stages of the same step it waits for
};

struct Plan {
  std::string kind;          // "gas", "coupled", "dem", "pack"
  std::vector<Stage> setup;  // run once before the first step, in order
  std::vector<Stage> step;   // each step; listed in an order that respects `after`
  // Explicit coupling only: the stages of the first step, which runs sequentially (its DEM needs
  // forces of a solved gas field, not of the guessed start field)
  std::vector<Stage> first_step;
  // The DEM sub-step that the `dem` stage runs time.dem_substeps times (coupled plans)
  std::vector<Stage> substep;

  bool has(std::string_view id) const;      // a stage of `step` or `setup`
  bool in_step(std::string_view id) const;  // a stage of `step`
  std::string text() const;                 // what `fictio check` prints
  std::string dot() const;                  // Graphviz
  std::vector<std::string> step_ids() const;
};

Plan make_plan(const PlanScene& scene);

// The DEM sub-step's stages: integration → contact search → contact forces (a coupled plan's
// `substep`, the head of a DEM-alone plan's step).
std::vector<Stage> dem_substep_stages();

// Stage ids (the only spelling of each).
namespace stage {
inline constexpr const char* solids = "solids";  // set-up: the ideal or frozen bed
inline constexpr const char* deposit = "deposit";
inline constexpr const char* subdivision = "subdivision";  // set-up (fixed) or each step
inline constexpr const char* fractions = "fractions";
inline constexpr const char* beta = "beta";
inline constexpr const char* gas = "gas";
inline constexpr const char* exchange = "exchange";  // per-cell κ, ũ, ∇p
inline constexpr const char* particle_forces = "particle_forces";
inline constexpr const char* sphere_forces = "sphere_forces";
inline constexpr const char* dem = "dem";
inline constexpr const char* contact_search = "contact_search";
inline constexpr const char* contact_forces = "contact_forces";
inline constexpr const char* integration = "integration";
inline constexpr const char* monitor = "monitor";
inline constexpr const char* output = "output";
}  // namespace stage

}  // namespace fictio
