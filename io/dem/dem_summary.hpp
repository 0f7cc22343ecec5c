// summary.json of a DEM run or pack: bed metrics, throughput and the time per module.
#pragma once
#include <string>

#include "core/dem/packing.hpp"
#include "io/scene.hpp"

namespace fictio::io {

struct DemRunInfo {
  std::string command;     // "run" or "pack"
  int threads = 1;
  long steps = 0;          // timed steps
  double wall_time_s = 0;  // of the timed steps (output excluded)
  double output_s = 0, pack_s = 0, load_s = 0;
  std::string particles_pvd, bed_file;
  long pack_steps_a = 0, pack_steps_b = 0;
  bool settled = true;
  long contact_histories = 0;  // tangential springs written to (pack) or placed from (run) the bed file
};

// Contacts (overlap > 0) per particle, counting each particle–particle contact for both.
double contacts_per_particle(const dem::DemSolver& solver);
// Peak resident memory of this process [bytes] (VmHWM), 0 when unknown.
std::size_t peak_memory_bytes();

std::string dem_summary_json(const Scene& scene, const dem::DemSolver& solver, const DemRunInfo& info);
void write_dem_summary(const std::string& dir, const Scene& scene, const dem::DemSolver& solver,
                       const DemRunInfo& info);

}  // namespace fictio::io
