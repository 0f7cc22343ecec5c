// The one loop of every run. A Stepper advances its plan one step at a time (a steady gas
// iteration, a transient gas step, a coupled gas step with its DEM sub-steps, a chunk of DEM
// steps); run_until_stop steps it until a stop rule holds, checked in this order before each
// step:
//   finished   the stepper's own end: steady convergence or its iteration cap, the coupled
//              bed's phases done, dem.steps taken
//   end time   run.end_time: the first step at or past it ends the run, whatever the phase
//   signal     a stop was asked for (SIGINT, SIGTERM): between steps, never inside one
// and after each step:
//   trouble    the step found numerical trouble (the stepper says where and keeps what it can)
#pragma once
#include <functional>
#include <string_view>

namespace fictio {

class Stepper {
 public:
  virtual ~Stepper() = default;
  // One step of the plan; false when it stopped on numerical trouble.
  virtual bool advance() = 0;
  virtual double time_s() const = 0;  // simulated time after the last step
  virtual double step_s() const = 0;  // the length of a step (0: iterations of a steady run)
  virtual bool finished() const = 0;  // the stepper's own end (see above)
};

enum class StopReason { Finished, EndTime, Signal, Trouble };
std::string_view to_string(StopReason reason);

struct StopRules {
  double end_time_s = 0.0;               // run.end_time (0: none)
  std::function<bool()> stop_requested;  // polled between steps (a signal handler's flag)
};

// Steps `stepper` until a rule holds; `after_step` runs after each step that did not fail
// (records, progress, checkpoints).
StopReason run_until_stop(Stepper& stepper, const StopRules& rules,
                          const std::function<void()>& after_step = {});

}  // namespace fictio
