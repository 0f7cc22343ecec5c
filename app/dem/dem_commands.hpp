// The DEM subcommands: `fictio pack SCENE` and `fictio run` of a gas-free DEM scene.
#pragma once
#include <string>

#include "io/scene.hpp"

namespace fictio::app {

struct DemOptions {
  std::string out_dir;
  int threads = 1;
  bool quiet = false;
  bool overwrite = false;  // --overwrite: replace a run in out_dir (app/out_dir.hpp)
};

bool is_dem_scene(const io::Scene& scene);
// Resolves the DEM keys (throws SceneError naming the key), as `fictio check` does.
void check_dem(const io::Scene& scene);
// Rains and settles the bed; writes OUT/packed_bed.fbed, particles_*.vtp, particles.pvd,
// summary.json. Exit status 0, or 4 when the bed did not settle within pack.max_steps.
int run_pack(const io::Scene& scene, const DemOptions& options);
// Loads bed.file (or rains and packs), then times dem.steps steps; same outputs.
int run_dem(const io::Scene& scene, const DemOptions& options);

}  // namespace fictio::app
