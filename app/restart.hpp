// Checkpoints in a coupled run's folder: when one is due, writing one (and pruning the old
// ones), and choosing the one a restart continues from (`fictio run SCENE --restart DIR`).
#pragma once
#include <chrono>
#include <string>

#include "io/checkpoint.hpp"
#include "io/scene.hpp"

namespace fictio::app {

// The checkpoint.* keys and when the next one is due.
class CheckpointSchedule {
 public:
  CheckpointSchedule(const io::Scene& scene, double time_s);
  // Due after a step that ended at simulated time t (checkpoint.interval, checkpoint.wall_minutes).
  bool due(double t) const;
  // Writes DIR's checkpoint of this step, keeps the newest checkpoint.keep; returns its path.
  std::string write(const std::string& dir, const CoupledState& state, const io::RunProgress& run,
                    double t);
  double last_write_s() const { return last_write_s_; }  // wall seconds the last write took

 private:
  double interval_s_ = 0.0, wall_s_ = 0.0, next_time_s_ = 1e300, last_write_s_ = 0.0;
  int keep_ = 2;
  std::chrono::steady_clock::time_point last_;
};

// The newest checkpoint of DIR that reads back (an older one when the newest is damaged, with a
// line for each one passed over in `passed_over`), checked against the scene: throws
// io::SceneError (exit 2) when DIR holds none that reads, or the scene changed a key that
// shapes the run (restart_scene_text).
io::Checkpoint load_restart(const io::Scene& scene, const std::string& dir, std::string& path,
                            std::vector<std::string>& passed_over);

}  // namespace fictio::app
