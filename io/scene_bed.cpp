#include "io/scene_bed.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>

#include "core/dem/packing.hpp"
#include "core/step/dem_steps.hpp"
#include "io/dem/bed_file.hpp"
#include "io/program.hpp"

namespace fictio::io {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

// A bed file checked against the scene (io/dem/bed_file.hpp: box, diameter, density).
dem::ParticleStore load_bed(const Scene& scene, const std::string& key, const std::string& path,
                            std::vector<dem::ContactHistory>& histories) {
  BedFile b = load_scene_bed(scene, key, path, true);
  histories = std::move(b.histories);
  return std::move(b.particles);
}

// The bed: bed.file, else bed.pack_cache when present, else rain and pack (and fill the cache);
// its contact histories (particles named by index in the bed) into `histories`.
dem::ParticleStore obtain(const Scene& scene, const CoupledScene& cs,
                          const std::function<void(const std::string&)>& say, std::string& source,
                          double& pack_s, std::vector<dem::ContactHistory>& histories) {
  if (!cs.dem.bed_file.empty()) {
    source = cs.dem.bed_file;
    return load_bed(scene, "bed.file", cs.dem.bed_file, histories);
  }
  if (!cs.pack_cache.empty() && std::filesystem::exists(cs.pack_cache)) {
    source = cs.pack_cache;
    say("bed from the pack cache " + cs.pack_cache);
    return load_bed(scene, "bed.pack_cache", cs.pack_cache, histories);
  }
  const auto t0 = Clock::now();
  // packed at the cache's skin (dem.skin's default), whatever the scene's: the bed the cache's
  // name promises; the run itself uses the scene's
  dem::DemParameters pack_params = cs.dem.params;
  pack_params.skin_m = pack_cache_skin() * cs.dem.particle_diameter_m;  // (as dem_scene)
  dem::DemSolver packer(pack_params, dem::rain(cs.dem.rain), {});
  say("packing " + std::to_string(packer.particles().size()) + " particles (seed " +
      std::to_string(cs.dem.rain.seed) + ")...");
  auto last = Clock::now();
  const double n = double(std::max<std::size_t>(1, packer.particles().size()));
  DemSteps steps(packer, dem_substep_stages());  // the pack plan's DEM sub-step
  long packed = 0;
  const dem::PackResult r = dem::pack(
      packer, cs.dem.pack,
      [&](long step, double ke, char stage) {
        if (since(last) < 5.0) return;
        last = Clock::now();
        char line[96];
        std::snprintf(line, sizeof line, "  pack stage %c: step %ld  KE/N %.3e J", stage, step,
                      ke / n);
        say(line);
      },
      [&](long k) { steps.run(k, packed += k); });
  pack_s = since(t0);
  char line[160];
  std::snprintf(line, sizeof line, "packed in %.1f s: height %.4f m, packing fraction %.3f%s",
                pack_s, r.metrics.bed_height_m, r.metrics.packing_fraction,
                r.settled ? "" : " (not settled: raise pack.max_steps)");
  say(line);
  source = "rained and packed (seed " + std::to_string(cs.dem.rain.seed) + ")";
  histories = packer.contact_histories();
  if (!cs.pack_cache.empty()) {
    const auto parent = std::filesystem::path(cs.pack_cache).parent_path();
    if (!parent.empty()) std::filesystem::create_directories(parent);
    write_bed_file(cs.pack_cache, packer.particles(), cs.dem.params.domain.box,
                   {{"seed", std::to_string(cs.dem.rain.seed)},
                    {"bed_height_m", std::to_string(r.metrics.bed_height_m)},
                    {"packing_fraction", std::to_string(r.metrics.packing_fraction)},
                    {"scene", scene.path},
                    {"packed_by", version_line()}},
                   histories);
    source += ", cached in " + cs.pack_cache;
  }
  // a fresh store at rest (the packer's sort order and velocities are not kept)
  dem::ParticleStore out;
  const auto& p = packer.particles();
  out.reserve(p.size());
  std::vector<std::uint32_t> index(p.size(), kRemoved);  // packer id → index in `out`
  for (std::size_t i = 0; i < p.size(); ++i) {
    out.add_copy(p, i, p.position[i]);  // its radius, mass and species
    if (p.id[i] < index.size()) index[p.id[i]] = std::uint32_t(i);
  }
  renumber_histories(histories, index);
  return out;
}

}  // namespace

SceneBed obtain_scene_bed(const Scene& scene, const CoupledScene& cs,
                          const std::function<void(const std::string&)>& say) {
  SceneBed b;
  b.particles = obtain(scene, cs, say, b.source, b.pack_s, b.histories);
  return b;
}

}  // namespace fictio::io
