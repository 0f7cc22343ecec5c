// The plan's DEM sub-step (integration → contact search → contact forces) run through the graph
// builder, `steps` at a time: the first half kick and drift, then for each further step the
// previous step's second half kick fused with this one's first (kick_kick_drift), the final half
// kick at the end: the same operations in the same order as dem::DemSolver::run, the same bits.
// The coupled bed's `dem` stage and a DEM-alone run use it.
#pragma once
#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "core/dem/dem_solver.hpp"
#include "core/step/plan.hpp"
#include "core/step/runner.hpp"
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
  long substep_ = 0, steps_ = 0;
  std::unique_ptr<StepGraph> graph_;
};

// A DEM-alone run for the runner: `total` steps (dem.steps, or fewer where run.end_time comes
// first: dem_steps_until), `chunk` at a time (the output interval, or 100 between the runner's
// checks for a signal); `after_chunk` (snapshots, progress) is the runner's after-step hook.
class DemRun final : public Stepper {
 public:
  DemRun(DemSteps& steps, const dem::DemSolver& solver, long total, long chunk)
      : steps_(steps), solver_(solver), total_(total), chunk_(std::max(chunk, 1L)) {}
  bool advance() override {
    const auto t0 = std::chrono::steady_clock::now();
    const long n = std::min(chunk_, total_ - done_);
    steps_.run(n, done_ + n);
    done_ += n;
    stepping_s_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return true;
  }
  double time_s() const override { return solver_.time_s(); }
  double step_s() const override { return solver_.parameters().dt_s; }
  bool finished() const override { return done_ >= total_; }
  long done() const { return done_; }
  long total() const { return total_; }
  double stepping_s() const { return stepping_s_; }  // wall seconds in the steps

 private:
  DemSteps& steps_;
  const dem::DemSolver& solver_;
  long total_, chunk_, done_ = 0;
  double stepping_s_ = 0.0;
};

// The DEM steps from `time_s` to the first at or past `end_time_s` (end_time_reached), at most
// `cap` (0: no end time).
inline long dem_steps_until(double time_s, double end_time_s, double dt_s, long cap) {
  if (!(end_time_s > 0.0)) return cap;
  return std::min(cap, std::max(0L, long(std::ceil((end_time_s - time_s) / dt_s - 1e-6))));
}

}  // namespace fictio
