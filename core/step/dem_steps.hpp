// The plan's DEM sub-step (integration → contact search → contact forces) run through the graph
// builder, `steps` at a time: the first half kick and drift, then for each further step the
// previous step's second half kick fused with this one's first (kick_kick_drift), the final half
// kick at the end: the same operations in the same order as dem::DemSolver::run, the same bits.
// The coupled bed's `dem` stage and a DEM-alone run use it.
#pragma once
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/dem/dem_solver.hpp"
#include "core/step/plan.hpp"
#include "core/step/step_graph.hpp"

namespace fictio {

class DemSteps {
 public:
  // `after_forces`: called after each sub-step's contact forces (the coupled bed sums the
  // spheres' contact forces there).
  DemSteps(dem::DemSolver& solver, const std::vector<Stage>& substep, Trace* trace = nullptr,
           std::function<void()> after_forces = {});
  void run(long steps, long label);  // `label`: the step number in the trace
  const std::vector<std::pair<std::string, double>>& seconds() const { return graph_->seconds(); }

 private:
  dem::DemSolver& solver_;
  std::function<void()> after_forces_;
  long substep_ = 0;
  std::unique_ptr<StepGraph> graph_;
};

}  // namespace fictio
