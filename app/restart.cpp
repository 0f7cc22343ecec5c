#include "app/restart.hpp"

#include <filesystem>

namespace fictio::app {

namespace {
double since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}
}  // namespace

CheckpointSchedule::CheckpointSchedule(const io::Scene& scene, double time_s)
    : last_(std::chrono::steady_clock::now()) {
  interval_s_ = std::get<double>(scene.entries.at("checkpoint.interval").value);
  wall_s_ = 60.0 * std::get<double>(scene.entries.at("checkpoint.wall_minutes").value);
  keep_ = int(std::get<long long>(scene.entries.at("checkpoint.keep").value));
  if (interval_s_ > 0.0) next_time_s_ = time_s + interval_s_;
}

bool CheckpointSchedule::due(double t) const {
  return (interval_s_ > 0.0 && t >= next_time_s_ - 1e-12) ||
         (wall_s_ > 0.0 && since(last_) >= wall_s_);
}

std::string CheckpointSchedule::write(const std::string& dir, const CoupledState& state,
                                      const io::RunProgress& run, double t) {
  const auto t0 = std::chrono::steady_clock::now();
  std::filesystem::create_directories(dir + "/checkpoints");
  const std::string path = io::checkpoint_path(dir, state.steps);
  io::write_checkpoint(path, state, run);
  io::prune_checkpoints(dir, keep_);
  if (interval_s_ > 0.0)
    while (next_time_s_ <= t + 1e-12) next_time_s_ += interval_s_;
  last_ = std::chrono::steady_clock::now();
  last_write_s_ = since(t0);
  return path;
}

io::Checkpoint load_restart(const io::Scene& scene, const std::string& dir, std::string& path,
                            std::vector<std::string>& passed_over) {
  const auto all = io::list_checkpoints(dir);
  if (all.empty())
    throw io::SceneError("--restart " + dir + ": no checkpoint in " + dir +
                         "/checkpoints (a coupled run writes one every checkpoint.wall_minutes "
                         "and checkpoint.interval, and when a signal stops it)");
  for (const std::string& candidate : all) {
    try {
      io::Checkpoint c = io::read_checkpoint(candidate);
      const auto changed = io::changed_keys(c.run.scene_text, io::restart_scene_text(scene));
      if (!changed.empty()) {
        std::string text = "--restart " + dir + ": the scene " + scene.path +
                           " differs from the one the run was started with, in keys a "
                           "continued run must keep (only run.end_time, phases.fluidize, "
                           "phases.settle*, output.*, checkpoint.*, guard.* may change):";
        for (const auto& k : changed) text += "\n  " + k;
        throw io::SceneError(text);
      }
      path = candidate;
      return c;
    } catch (const io::CheckpointError& e) {
      passed_over.push_back(e.what());
    }
  }
  std::string text = "--restart " + dir + ": no checkpoint in it reads back:";
  for (const auto& p : passed_over) text += "\n  " + p;
  throw io::SceneError(text);
}

}  // namespace fictio::app
