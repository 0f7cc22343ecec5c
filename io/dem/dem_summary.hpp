// summary.json of a DEM run or pack: the common header (io/summary.hpp), bed metrics,
// throughput and the time per stage.
#pragma once
#include <string>

#include "core/dem/packing.hpp"
#include "io/program.hpp"  // peak_memory_bytes
#include "io/scene.hpp"

namespace fictio::io {

struct DemRunInfo {
  std::string command;  // "run" or "pack" (the plan's kind: "dem" or "pack")
  int threads = 1;
  long steps = 0;          // timed steps
  double wall_time_s = 0;  // of the timed steps (output excluded)
  double output_s = 0, pack_s = 0, load_s = 0;
  std::string particles_pvd, bed_file;
  long pack_steps_a = 0, pack_steps_b = 0;
  bool settled = true;
  long contact_histories =
      0;               // tangential springs written to (pack) or placed from (run) the bed file
  std::string status;  // "" : done (or not_settled); "interrupted" (SIGINT, SIGTERM)
};

// Contacts (overlap > 0) per particle, counting each particle–particle contact for both.
double contacts_per_particle(const dem::DemSolver& solver);

std::string dem_summary_json(const Scene& scene, const dem::DemSolver& solver,
                             const DemRunInfo& info);
void write_dem_summary(const std::string& dir, const Scene& scene, const dem::DemSolver& solver,
                       const DemRunInfo& info);

}  // namespace fictio::io
