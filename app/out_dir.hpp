// The output folder of a run or a sweep, checked before anything is computed or written:
//   - a folder that cannot be made or written (a path through a file, no write permission, a
//     read-only file system) is bad input (io::SceneError: exit 2, nothing written);
//   - a folder that already holds a run (summary.json or run.log in it; for a sweep, also
//     members.toml or a member_NNN folder) is refused unless `--overwrite`, which removes the
//     files runs write there (and a sweep's members) just before the new run writes its own.
#pragma once
#include <string>

namespace fictio::app {

enum class OutKind { Run, Sweep };

// Throws io::SceneError naming the folder and the flags (flag: "--out" or "--emit slurm").
void check_out_dir(const std::string& dir, bool overwrite, OutKind kind = OutKind::Run,
                   const std::string& flag = "--out");
// Creates dir and, with overwrite, removes what a run (or a sweep) wrote there before: only
// those files (summary.json, run.log, history.csv, *.pvd, the snapshots, trajectories, the
// packed bed, temporaries; a sweep's members.toml, tables, plots and member_NNN folders).
void prepare_out_dir(const std::string& dir, bool overwrite, OutKind kind = OutKind::Run);

}  // namespace fictio::app
