// The bed a coupled scene starts from, in one place: bed.file, else the pack cache when it holds
// one (bed.pack_cache, keyed by everything that shapes the bed: io/dem/bed_file.hpp), else the
// particles rained and packed (the pack plan's DEM sub-step), then written to the cache. Each
// file is checked against the scene (box, diameter, density) by io::load_scene_bed.
#pragma once
#include <functional>
#include <string>
#include <vector>

#include "core/dem/bodies.hpp"
#include "core/dem/dem_solver.hpp"
#include "io/coupled_scene.hpp"
#include "io/scene.hpp"

namespace fictio::io {

struct SceneBed {
  dem::ParticleStore particles;                // at rest, named 0 … N − 1 in file order
  std::vector<dem::ContactHistory> histories;  // their tangential springs (by index)
  std::string source;                          // the file, or "rained and packed (seed S)…"
  double pack_s = 0.0;                         // wall seconds of packing (0: loaded)
};

// `say`: the lines a user should see (the cache used, the packing's progress and result).
// Throws SceneError for a bed file that does not fit the scene.
SceneBed obtain_scene_bed(const Scene& scene, const CoupledScene& cs,
                          const std::function<void(const std::string&)>& say);

}  // namespace fictio::io
