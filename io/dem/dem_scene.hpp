// The DEM part of a scene (bed.kind = "particles"): keys bed.*, dem.*, contact.*, pack.*,
// sphere.* resolved into core/dem parameters. Errors are SceneError naming the key's origin.
#pragma once
#include <string>
#include <vector>

#include "core/dem/packing.hpp"
#include "io/scene.hpp"

namespace fictio::io {

struct DemScene {
  dem::DemParameters params;
  std::vector<dem::SphereBody> spheres;
  dem::RainSpec rain;    // used when bed_file is empty
  std::string bed_file;  // packed-bed file to load
  dem::PackSpec pack;
  double particle_diameter_m = 2.3e-3;     // d_p: the bed's Sauter mean with a distribution
  double particle_density_kg_m3 = 2500.0;  // bed.particle_density (one species)
  std::vector<SpeciesConfig> species;      // [[bed.species]]; empty: one species
  long steps = 1000;
  long output_every = 0;
};

bool is_dem_scene(const Scene& scene);
DemScene dem_scene(const Scene& scene);

}  // namespace fictio::io
