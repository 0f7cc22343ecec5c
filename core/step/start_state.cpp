#include "core/step/start_state.hpp"

#include <algorithm>
#include <random>

#include "core/dem/packing.hpp"
#include "core/dem/renumber.hpp"

namespace fictio {

StartState start_state(const dem::ParticleStore& bed, std::vector<dem::SphereBody> spheres,
                       std::vector<dem::ContactHistory> histories, const StartSpec& spec) {
  StartState out;
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const double dp = spec.particle_diameter_m;
  const bool any_on_bed = std::find(spec.place_on_bed.begin(), spec.place_on_bed.end(), true) !=
                          spec.place_on_bed.end();
  const double top = any_on_bed ? dem::bed_height(bed) : 0.0;
  for (std::size_t j = 0; j < spheres.size(); ++j) {
    dem::SphereBody& s = spheres[j];
    if (j < spec.place_on_bed.size() && spec.place_on_bed[j]) s.position.z = top + s.radius;
    if (spec.seed > 0) s.position.x += 0.5 * dp * unit(rng), s.position.y += 0.5 * dp * unit(rng);
  }
  out.particles.reserve(bed.size());
  std::vector<std::uint32_t> new_id(bed.size(), dem::kRemoved);  // bed index → kept id
  for (std::size_t i = 0; i < bed.size(); ++i) {
    bool inside = false;
    for (const auto& s : spheres)
      inside = inside || dem::norm(bed.position[i] - s.position) < s.radius + bed.radius[i];
    if (inside) {
      ++out.carved;
      continue;
    }
    dem::V3 v = bed.velocity[i];
    if (spec.seed > 0) v += 1e-3 * dem::V3{unit(rng), unit(rng), unit(rng)};
    new_id[i] = std::uint32_t(out.particles.add_copy(bed, i, bed.position[i], v));
  }
  dem::renumber_histories(histories, new_id);  // springs of carved particles are dropped
  out.spheres = std::move(spheres);
  out.histories = std::move(histories);
  return out;
}

}  // namespace fictio
