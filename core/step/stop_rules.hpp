// The rules that end a run, checked after each step, in one place: the end time (every run),
// steady convergence (steady gas runs); the coupled bed's phases are CoupledSimulation::phase().
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace fictio {

// run.end_time: the first step at or past it ends the run (0: no end time). The tolerance is a
// millionth of a step, so that a sum of steps that lands just short of the end counts.
inline bool end_time_reached(double time_s, double end_time_s, double step_s) {
  return end_time_s > 0.0 && time_s >= end_time_s - 1e-6 * step_s;
}

// Steady convergence: after at least `min_iterations`, with the continuity residual below
// `tolerance`, the monitor (F_D,z of the first sphere, or the inlet pressure) changed by at most
// `monitor_tolerance` × max(|last|, floor) over the last tenth of the iterations (at least 5).
class SteadyConvergence {
 public:
  SteadyConvergence(int min_iterations, double tolerance, double monitor_tolerance,
                    double monitor_floor)
      : min_iterations_(min_iterations),
        tolerance_(tolerance),
        monitor_tolerance_(monitor_tolerance),
        floor_(monitor_floor) {}

  // Adds this iteration's monitor value and residual; true when the run has converged.
  bool add(double monitor, double residual) {
    history_.push_back(monitor);
    if (int(history_.size()) < min_iterations_ || !(residual < tolerance_)) return false;
    const std::size_t window = std::max<std::size_t>(history_.size() / 10, 5);
    const double last = history_.back();
    double change = 0.0;
    for (std::size_t m = history_.size() - std::min(window, history_.size()); m < history_.size();
         ++m)
      change = std::max(change, std::abs(history_[m] - last));
    return change <= monitor_tolerance_ * std::max(std::abs(last), floor_);
  }
  const std::vector<double>& history() const { return history_; }

 private:
  int min_iterations_;
  double tolerance_, monitor_tolerance_, floor_;
  std::vector<double> history_;
};

}  // namespace fictio
