// A coupled run's folder as the run grows it: history.csv and one trajectory CSV per sphere,
// streamed by whole lines (flushed at each snapshot, every second of wall time and at the end,
// so a run killed at any moment keeps its rows), and the snapshots (particles, spheres, gas
// fields, the ε isosurface), their files written on the output thread while the next steps
// compute (io/output_thread.hpp), with their four .pvd collections. A restart rewrites the
// rows and collections as its checkpoint holds them, and goes on from there.
#pragma once
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "core/step/coupled.hpp"
#include "io/appended_file.hpp"
#include "io/checkpoint.hpp"
#include "io/coupled_output.hpp"
#include "io/output_thread.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::io {

struct SnapshotKeys {       // output.*
  double interval_s = 0.0;  // 0: the first and the final snapshot only
  double iso_level = 0.8;   // 0: no isosurface
  bool fields = true, particles = true, particle_forces = false;
};

class CoupledRunFolder {
 public:
  // `resume`: a restart's progress (rows, snapshot counter, next output time, collections);
  // `flush_also`: flushed with the streams (the run log). `info` gets the files' names and the
  // output's seconds.
  CoupledRunFolder(std::string dir, SnapshotKeys keys, std::size_t spheres, CoupledRunInfo& info,
                   RunProgress* resume, std::function<void()> flush_also);
  ~CoupledRunFolder();  // waits for the output thread (a failure left unseen is dropped)

  // A step's row, once (the output stage may record it before the step ends).
  void record(const StepRecord& rec);
  void flush();
  void flush_if_due();  // a second of wall time after the last flush
  // The output stage, after each step's monitor: a snapshot when one is due at sim's time.
  void snapshot_if_due(const CoupledSimulation& sim, const StepRecord& rec);
  // A snapshot labelled "0000", "0001", ... (label empty) or `label`; `wait_for_files`: return
  // once its files are on disk (the final and trouble snapshots).
  void snapshot(const CoupledSimulation& sim, const StepRecord& last, std::string label = {},
                bool wait_for_files = false);
  void wait();  // every snapshot given is on disk; a failed write is thrown here
  // What a checkpoint carries of the folder: the rows, the snapshot counter, the next output
  // time, the collections' entries (after wait()).
  void fill(RunProgress& r) const;
  const std::vector<StepRecord>& rows() const { return rows_; }

 private:
  std::string dir_;
  SnapshotKeys keys_;
  CoupledRunInfo& info_;
  std::function<void()> flush_also_;
  PvdSeries fields_, iso_, particles_, spheres_;
  std::vector<StepRecord> rows_;
  int next_snapshot_ = 0;
  double next_output_s_ = 1e300;
  AppendedFile history_;
  std::vector<std::unique_ptr<AppendedFile>> trajectories_;
  std::chrono::steady_clock::time_point last_flush_;
  OutputThread writer_;  // last: destroyed first, while the collections it adds to still exist
};

}  // namespace fictio::io
