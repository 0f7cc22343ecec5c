#include "core/step/dem_steps.hpp"

namespace fictio {

DemSteps::DemSteps(dem::DemSolver& solver, const std::vector<Stage>& substep, Trace* trace,
                   std::function<void()> after_forces)
    : solver_(solver), after_forces_(std::move(after_forces)) {
  graph_ = std::make_unique<StepGraph>(
      substep,
      std::vector<StepGraph::Body>{
          {stage::integration,
           [this] {
             if (substep_ == 0)
               solver_.kick_drift();
             else
               solver_.kick_kick_drift();
           }},
          {stage::contact_search, [this] { solver_.search(); }},
          {stage::contact_forces,
           [this] {
             // the next integration's particles ride along
             solver_.contact_forces(substep_ + 1 < steps_ ? dem::DemSolver::Then::kick_kick_drift
                                                          : dem::DemSolver::Then::kick);
             if (after_forces_) after_forces_();
           }}},
      Schedule::Serial, trace);  // a chain: nothing to run side by side
}

void DemSteps::run(long steps, long label) {
  if (steps <= 0) return;
  steps_ = steps;
  for (substep_ = 0; substep_ < steps; ++substep_) graph_->run(label);
  solver_.kick();
}

}  // namespace fictio
