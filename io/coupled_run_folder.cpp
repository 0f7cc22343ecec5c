#include "io/coupled_run_folder.hpp"

#include <cstdio>
#include <utility>

#include "io/dem/particle_vtp.hpp"

namespace fictio::io {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}
}  // namespace

CoupledRunFolder::CoupledRunFolder(std::string dir, SnapshotKeys keys, std::size_t spheres,
                                   CoupledRunInfo& info, RunProgress* resume,
                                   std::function<void()> flush_also)
    : dir_(std::move(dir)),
      keys_(keys),
      info_(info),
      flush_also_(std::move(flush_also)),
      fields_(dir_, "fields"),
      iso_(dir_, "void_iso"),
      particles_(dir_, "particles"),
      spheres_(dir_, "spheres"),
      history_(dir_ + "/history.csv") {
  if (keys_.interval_s > 0.0) next_output_s_ = keys_.interval_s;
  if (resume) {
    rows_ = std::move(resume->rows);
    next_snapshot_ = resume->next_snapshot;
    next_output_s_ = resume->next_output_s;
    for (auto& [name, entries] : resume->collections)
      for (auto [n, series] :
           {std::pair{"fields", &fields_}, std::pair{"void_iso", &iso_},
            std::pair{"particles", &particles_}, std::pair{"spheres", &spheres_}})
        if (name == n) series->reset(std::move(entries));
  }
  history_.add(history_csv_header());
  for (const StepRecord& r : rows_) history_.add(history_csv_row(r));
  for (std::size_t s = 0; s < spheres; ++s) {
    const std::string name = "trajectory_sphere" + std::to_string(s) + ".csv";
    trajectories_.push_back(std::make_unique<AppendedFile>(dir_ + "/" + name));
    trajectories_.back()->add(trajectory_csv_header());
    for (const StepRecord& r : rows_) trajectories_.back()->add(trajectory_csv_row(r, s));
    info_.trajectory_files.push_back(name);
  }
  flush();
}

CoupledRunFolder::~CoupledRunFolder() = default;

void CoupledRunFolder::record(const StepRecord& rec) {
  if (!rows_.empty() && rows_.back().step == rec.step) return;
  rows_.push_back(rec);
  history_.add(history_csv_row(rec));
  for (std::size_t s = 0; s < trajectories_.size(); ++s)
    trajectories_[s]->add(trajectory_csv_row(rec, s));
}

void CoupledRunFolder::flush() {
  history_.flush();
  for (auto& t : trajectories_) t->flush();
  if (flush_also_) flush_also_();
  last_flush_ = Clock::now();
}

void CoupledRunFolder::flush_if_due() {
  if (since(last_flush_) >= 1.0) flush();
}

void CoupledRunFolder::snapshot_if_due(const CoupledSimulation& sim, const StepRecord& rec) {
  if (sim.time_s() < next_output_s_ - 1e-12) return;
  record(rec);  // its row is on disk before the snapshot, and kept if the snapshot fails
  snapshot(sim, rec);
  next_output_s_ += keys_.interval_s;
}

void CoupledRunFolder::snapshot(const CoupledSimulation& sim, const StepRecord& last,
                                std::string label, bool wait_for_files) {
  const auto t0 = Clock::now();
  writer_.wait();  // the previous snapshot on disk (a failed write is thrown here)
  flush();         // the rows up to the snapshot are on disk before it
  if (label.empty()) {
    char b[32];
    std::snprintf(b, sizeof b, "%04d", next_snapshot_++);
    label = b;
  }
  // the data copied out of the state now (the step waits for that)
  std::vector<std::pair<PvdSeries*, PreparedVtk>> files;
  if (keys_.fields) {
    files.emplace_back(&fields_, prepare_coupled_fields(sim, dir_, label, keys_.iso_level));
    info_.fields_pvd = "fields.pvd";
    if (keys_.iso_level > 0.0) info_.iso_pvd = "void_iso.pvd";
  }
  if (keys_.particles) {
    files.emplace_back(&particles_,
                       prepare_particles_vtp(sim.dem(), dir_, label, keys_.particle_forces));
    info_.particles_pvd = "particles.pvd";
  }
  if (!sim.dem().spheres().empty()) {
    files.emplace_back(&spheres_, prepare_spheres_vtp(sim, last, dir_, label));
    info_.spheres_pvd = "spheres.pvd";
  }
  // the files written beside the next steps, each then added to its collection
  writer_.submit([this, files = std::move(files), t = sim.time_s()] {
    const auto t1 = Clock::now();
    for (const auto& [series, file] : files) {
      write_prepared(file);
      series->add(t, file.name);
      if (!file.iso_name.empty()) iso_.add(t, file.iso_name);
    }
    info_.output_thread_s += since(t1);
  });
  if (wait_for_files) writer_.wait();
  info_.output_s += since(t0);
}

void CoupledRunFolder::wait() { writer_.wait(); }

void CoupledRunFolder::fill(RunProgress& r) const {
  r.rows = rows_;
  r.next_snapshot = next_snapshot_;
  r.next_output_s = next_output_s_;
  r.collections = {{"fields", fields_.entries()},
                   {"void_iso", iso_.entries()},
                   {"particles", particles_.entries()},
                   {"spheres", spheres_.entries()}};
}

}  // namespace fictio::io
