// The start of a coupled run [docs/model.md §8.3], without I/O: the loaded bed and the scene's
// spheres become the particles and spheres the coupled simulation starts from.
//   1. each sphere j with `place_on_bed[j]` rests on the bed: its bottom at
//      dem::bed_height(bed) (x, y as given); the others stay where they are;
//   2. seed > 0 perturbs the start (std::mt19937_64 from the seed): each sphere's x and y by
//      up to ±d_p/2, each kept particle's velocity by up to ±1 mm/s per component;
//   3. particles whose centre lies within (sphere radius + particle radius) of a sphere's centre
//      are carved out; the others are kept in bed order with their own radius, mass and species
//      (the bed's: a loaded bed file's densities and species are kept);
//   4. the bed's contact histories (particles named by bed index) are renamed to the kept
//      particles; records of carved particles are dropped.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include "core/dem/bodies.hpp"
#include "core/dem/dem_solver.hpp"

namespace fictio {

struct StartSpec {
  std::vector<bool> place_on_bed;    // per sphere: sphere.<j>.place = "bed-surface"
  std::uint64_t seed = 0;            // run.seed (0: no perturbation)
  double particle_diameter_m = 0.0;  // d_p: the spheres' x, y move by up to ±d_p/2
};

struct StartState {
  dem::ParticleStore particles;                // kept particles, ids 0 … kept − 1
  std::vector<dem::SphereBody> spheres;        // placed and perturbed
  std::vector<dem::ContactHistory> histories;  // renamed to the kept particles' ids
  std::size_t carved = 0;                      // particles removed for the spheres
};

StartState start_state(const dem::ParticleStore& bed, std::vector<dem::SphereBody> spheres,
                       std::vector<dem::ContactHistory> histories, const StartSpec& spec);

}  // namespace fictio
