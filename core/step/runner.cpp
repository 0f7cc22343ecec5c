#include "core/step/runner.hpp"

#include "core/step/stop_rules.hpp"

namespace fictio {

std::string_view to_string(StopReason reason) {
  switch (reason) {
    case StopReason::Finished:
      return "finished";
    case StopReason::EndTime:
      return "run.end_time";
    case StopReason::Signal:
      return "signal";
    case StopReason::Trouble:
      return "trouble";
  }
  return "?";
}

StopReason run_until_stop(Stepper& s, const StopRules& rules,
                          const std::function<void()>& after_step) {
  for (;;) {
    if (s.finished()) return StopReason::Finished;
    if (end_time_reached(s.time_s(), rules.end_time_s, s.step_s())) return StopReason::EndTime;
    if (rules.stop_requested && rules.stop_requested()) return StopReason::Signal;
    if (!s.advance()) return StopReason::Trouble;
    if (after_step) after_step();
  }
}

}  // namespace fictio
