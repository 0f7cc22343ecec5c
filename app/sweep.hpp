// The pieces that a local sweep, `fictio sweep --emit slurm` and `fictio sweep --collect` share.
//
// A sweep folder, whoever runs its members:
//   DIR/members.toml          the axes and, per member, its name, varied values, repeat and seed
//   DIR/member_NNN/scene.toml the member's scene with every key resolved (`fictio run` of it
//                             reproduces the member: paths made absolute, numbers round-trip)
//   DIR/member_NNN/...        the run's outputs (summary.json last)
//   DIR/sweep.csv, series.csv, plots   made from the members' summary.json by collect_sweep
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "app/commands.hpp"
#include "io/scene.hpp"

namespace fictio::app {

struct SweepAxis {
  std::string key;
  std::vector<std::string> values;  // as given to --vary
};

struct SweepMember {
  std::string name;                 // member_000, ...
  std::vector<std::string> values;  // one per axis
  int repeat = 0;
  long long seed = 0;  // run.seed given to a repeat of a coupled scene, 0: the scene's own
  io::Scene scene;
};

struct SweepPlan {
  std::vector<SweepAxis> axes;
  std::vector<SweepMember> members;
  bool coupled = false;
};

// The Cartesian product of the --vary values, --repeats times each; every member loaded and
// validated (throws io::SceneError naming the key and the flag).
SweepPlan plan_sweep(const SweepOptions& options);

// The scene as TOML with every key written out in schema order: the paths bed.file and
// bed.pack_cache made absolute (against the working folder), numbers in their shortest
// round-trip form.
std::string resolved_scene_toml(const io::Scene& scene, const std::string& header);

// A member's scene.toml: a header naming it, then resolved_scene_toml.
std::string member_scene_text(const io::Scene& scene, const std::string& name,
                              const std::string& dir, const std::string& command_line);
// The key=value overrides that rebuild the member from its scene file: every key set by --set
// or --vary (or the repeat's run.seed), and the path keys, absolute.
std::vector<std::string> member_overrides(const io::Scene& scene);
std::uint64_t text_hash(const std::string& text);

// DIR/members.toml (the axes; per member name, values, repeat, seed, overrides and the hash of
// its scene.toml) and DIR/member_NNN/scene.toml; each scene read back, and rebuilt from the
// overrides, and compared with the member's resolved keys (std::logic_error if one differed).
void write_sweep_folder(const SweepPlan& plan, const std::string& dir, const SweepOptions& options);

// `--emit slurm DIR`: the sweep folder, DIR/job.sh (a job array), and the sbatch line.
int emit_slurm(const SweepOptions& options, const SweepPlan& plan);

// sweep.csv, series.csv and the plots from the members that finished; lists those that failed,
// ran out of time or are missing, and how to run just those again. Exit status 0 when every
// member finished without trouble, 3 otherwise; io::SceneError when dir is not a sweep folder.
int collect_sweep(const std::string& dir, bool quiet);

// "3,7-9" of sorted array indices
std::string array_spec(const std::vector<int>& indices);

}  // namespace fictio::app
