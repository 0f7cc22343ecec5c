// Checkpoints of a coupled run (.fchk): the whole state a run carries from one gas step to the
// next (CoupledState: particles in their order with their springs and forces, the neighbour
// list, the spheres, the gas with both time levels and its previous iterate, the clock and the
// settling rule) and what the run folder's files need to go on without duplicates or gaps (the
// step records, the snapshot counter and the .pvd collections' entries). Restoring one continues
// the run bit for bit (tests/test_checkpoint.cpp).
//
// Format, little-endian:
//   text header   "fictio-checkpoint 1\n", "key value" lines (step, time_s, particles, spheres,
//                 cells, program), "data\n"
//   sections      each: 4-byte tag, uint64 byte count, payload (vectors as uint64 count + raw
//                 elements; records field by field, so no padding byte reaches the file)
//   trailer       "FCHKSUM " + the FNV-1a 64 hash of every byte before it (8 bytes)
// Written through a temporary file, fsync and a rename (never half-written); a file with a
// wrong magic, version, size or hash is refused with a message naming it and what is wrong.
#pragma once
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/step/coupled.hpp"
#include "io/scene.hpp"

namespace fictio::io {

struct CheckpointError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A .pvd collection's entries (time, file), as io::PvdSeries holds them.
using PvdEntries = std::vector<std::pair<double, std::string>>;

// What the run folder's files and summary.json need, beside the simulation's state.
struct RunProgress {
  std::vector<StepRecord> rows;  // every gas step so far (history.csv, trajectories, summary)
  int next_snapshot = 0;         // label of the next snapshot
  double next_output_s = 0.0;    // simulated time of the next snapshot
  std::vector<std::pair<std::string, PvdEntries>> collections;  // "fields", "particles", ...
  // the run's start, for summary.json
  std::string bed_source;
  double pack_s = 0.0, solids_volume_start_m3 = 0.0, wall_time_s = 0.0, output_s = 0.0;
  double max_exchange_N = 0.0, max_exchange_imbalance_N = 0.0;
  std::size_t particles_carved = 0;
  std::vector<dem::V3> sphere_start_m;
  std::vector<std::string> sphere_place;
  std::vector<std::string> restarts;  // one line per restart before this checkpoint
  // the resolved scene keys that shape the run, "key = value" a line (restart_scene_text)
  std::string scene_text;
};

struct Checkpoint {
  CoupledState state;
  RunProgress run;
};

// Writes atomically (temporary file, fsync, rename, fsync of the folder); throws
// std::runtime_error naming the file on a failed write (a full disk) and leaves no partial file.
void write_checkpoint(const std::string& path, const CoupledState& state, const RunProgress& run);
Checkpoint read_checkpoint(const std::string& path);  // throws CheckpointError
// The same from the file's bytes (`name` for the messages). The fuzzer passes
// verify_checksum = false, so that its changed bytes reach the sections' checks.
Checkpoint parse_checkpoint(std::string_view bytes, const std::string& name,
                            bool verify_checksum = true);

// The resolved keys a restart must find unchanged, "key = value" a line, sorted: every key but
// those a continued run may change (how long it runs: run.end_time, phases.fluidize,
// phases.settle, phases.settle_kinetic_energy; what it writes: output.*, checkpoint.*; its guard:
// guard.*; where the pack cache lies: bed.pack_cache).
std::string restart_scene_text(const Scene& scene);
// The keys whose lines differ between two such texts, "key: was → now" each.
std::vector<std::string> changed_keys(const std::string& saved, const std::string& now);

// A run folder's checkpoints: DIR/checkpoints/checkpoint_<step, 9 digits>.fchk.
std::string checkpoint_path(const std::string& run_dir, long step);
std::vector<std::string> list_checkpoints(const std::string& run_dir);  // newest first
// Removes all but the newest `keep`.
void prune_checkpoints(const std::string& run_dir, int keep);

}  // namespace fictio::io
