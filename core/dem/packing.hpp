// Packing tool: rain N particles into the box and let them settle.
//
//   rain:   N non-overlapping positions drawn at random (std::mt19937_64 from the seed,
//           random sequential addition) in a loose column of solid fraction φ_0 above the
//           floor, velocities uniform in [−v0, v0]³; the column falls under gravity. A size
//           distribution draws each particle's diameter first (by number), a bed of several
//           species each particle's species by the species' volume fractions (independent of
//           size, so number and volume fractions agree); one size and one species draw nothing
//           more (the same bed, bit for bit, as before either existed)
//   settle: stage A with the settling laws (default μ = 0, e = 0.3: dense and quick, as the
//           LIGGGHTS deck of the peer) until KE/N < threshold; stage B with the scene's
//           laws for `final_steps` steps and then until KE/N < threshold again
//   metrics: bed height = 99.5th percentile of z + r; packing fraction = Σ V_p of the centres
//           inside the slab [0.2 H, 0.7 H] × the box section inset by `inset` from side walls,
//           over the slab volume (the bulk, away from floor and free surface)
#pragma once
#include <cstdint>
#include <functional>
#include <string>

#include "core/dem/dem_solver.hpp"
#include "core/dem/size_distribution.hpp"

namespace fictio::dem {

struct RainSpec {
  std::size_t count = 0;
  double radius_m = 1.15e-3, density_kg_m3 = 2500.0;
  V3 box{0.15, 0.15, 0.6};
  double loose_fraction = 0.3;  // φ_0 of the initial column
  double speed_m_s = 0.05;      // v0
  std::uint64_t seed = 1;
  SizeDistribution size;  // Single: every particle of radius_m
  // several species: each one's density and volume fraction (Σ = 1); empty: one, density_kg_m3
  std::vector<double> species_density_kg_m3, species_fraction;
};
// Throws when the loose column does not fit in the box.
ParticleStore rain(const RainSpec& spec);
// Particle count for a bed of height H at packing fraction φ: φ A H / V_p.
std::size_t count_for_height(double height_m, double radius_m, const V3& box, double phi = 0.62);
// The same for a size distribution: φ A H / E[V_p] (by number).
std::size_t count_for_height(double height_m, const SizeDistribution& size, const V3& box,
                             double phi = 0.62);

struct BedMetrics {
  double kinetic_energy_J = 0.0;
  double bed_height_m = 0.0;
  double packing_fraction = 0.0;
  std::size_t outside_box = 0;  // particle centres outside [0, L] (non-periodic directions)
};
BedMetrics measure_bed(const DemSolver& solver, double inset_m = 0.0);
double bed_height(const ParticleStore& particles);  // 99.5th percentile of z + r (0: none)
// Bulk density of a bed: Σ m_p over the box's floor area × height_m (0 when height_m <= 0);
// a fixed particle (1/m = 0) counts no mass.
double bulk_density(const ParticleStore& particles, const V3& box, double height_m);

struct PackSpec {
  double ke_per_particle_J = 1e-10;
  long max_steps = 200000;
  long check_every = 200;
  long final_steps = 1000;
  ContactTable settle_laws;  // stage A
  WallSet settle_walls{};
};
struct PackResult {
  long steps_a = 0, steps_b = 0;
  bool settled = false;
  BedMetrics metrics;
};
using PackProgress = std::function<void(long step, double ke_J, char stage)>;
// `advance(n)`: n DEM steps (default: solver.run(n); fictio runs the plan's DEM sub-step through
// its graph builder, core/step/dem_steps.hpp, the same bits).
using PackAdvance = std::function<void(long steps)>;
PackResult pack(DemSolver& solver, const PackSpec& spec, const PackProgress& progress = {},
                const PackAdvance& advance = {});

}  // namespace fictio::dem
