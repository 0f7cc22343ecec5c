#include "core/dem/packing.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <stdexcept>
#include <unordered_map>

namespace fictio::dem {

std::size_t count_for_height(double height_m, double radius_m, const V3& box, double phi) {
  const double vp = 4.0 / 3.0 * std::numbers::pi * radius_m * radius_m * radius_m;
  return std::size_t(std::llround(phi * box.x * box.y * height_m / vp));
}

std::size_t count_for_height(double height_m, const SizeDistribution& size, const V3& box,
                             double phi) {
  if (size.uniform()) return count_for_height(height_m, 0.5 * size.diameters[0], box, phi);
  return std::size_t(std::llround(phi * box.x * box.y * height_m / size.mean_volume()));
}

ParticleStore rain(const RainSpec& s) {
  const bool sized = !s.size.uniform();
  const std::size_t n_species = s.species_density_kg_m3.size();
  // r: the largest radius (the column's margins, the overlap grid); vp: the mean volume
  const double r = sized ? 0.5 * s.size.max_diameter() : s.radius_m, d = 2.0 * r;
  if (!(r > 0.0) || !(s.loose_fraction > 0.0 && s.loose_fraction < 0.4))
    throw std::invalid_argument("rain: radius > 0 and loose fraction in (0, 0.4) expected");
  const double vp = sized ? s.size.mean_volume() : 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double column = s.count * vp / (s.loose_fraction * (s.box.x - d) * (s.box.y - d));
  if (column + d > s.box.z)
    throw std::invalid_argument("rain: a loose column of " + std::to_string(column) +
                                " m does not fit under the box top " + std::to_string(s.box.z) +
                                " m");
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> ux(r, s.box.x - r), uy(r, s.box.y - r), uz(r, r + column),
      uv(-s.speed_m_s, s.speed_m_s);
  // hash grid of cell d for the overlap test
  const int nx = std::max(1, int(s.box.x / d)), ny = std::max(1, int(s.box.y / d)),
            nz = std::max(1, int((column + d) / d)) + 1;
  std::vector<std::vector<std::uint32_t>> grid(std::size_t(nx) * ny * nz);
  auto cell = [&](const V3& x, int* c) {
    c[0] = std::clamp(int(x.x / d), 0, nx - 1), c[1] = std::clamp(int(x.y / d), 0, ny - 1),
    c[2] = std::clamp(int(x.z / d), 0, nz - 1);
  };
  ParticleStore p;
  p.reserve(s.count);
  std::size_t tries = 0;
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  // the radii drawn first and placed largest first (a large one finds no hole late in the
  // addition; redrawing a missed one would favour the small ones), each at a uniform place
  std::vector<double> radii;
  if (sized) {
    radii.resize(s.count);
    for (double& x : radii) x = 0.5 * s.size.sample(rng);
    std::sort(radii.begin(), radii.end(), std::greater<>());
  }
  while (p.size() < s.count) {
    if (++tries > 200 * s.count + 1000)
      throw std::runtime_error("rain: could not place the particles");
    const double ri = sized ? radii[p.size()] : r;
    const V3 x{ux(rng), uy(rng), uz(rng)};
    int c[3];
    cell(x, c);
    bool free = true;
    for (int k = std::max(0, c[2] - 1); free && k <= std::min(nz - 1, c[2] + 1); ++k)
      for (int j = std::max(0, c[1] - 1); free && j <= std::min(ny - 1, c[1] + 1); ++j)
        for (int i = std::max(0, c[0] - 1); free && i <= std::min(nx - 1, c[0] + 1); ++i)
          for (std::uint32_t q : grid[i + std::size_t(nx) * (j + std::size_t(ny) * k)])
            if (const double reach = sized ? ri + p.radius[q] : d;
                norm2(p.position[q] - x) < reach * reach * 1.0201) {  // 1 % gap
              free = false;
              break;
            }
    if (!free) continue;
    const V3 v{uv(rng), uv(rng), uv(rng)};
    grid[c[0] + std::size_t(nx) * (c[1] + std::size_t(ny) * c[2])].push_back(
        std::uint32_t(p.size()));
    std::size_t t = 0;  // the species, by the volume fractions
    if (n_species > 1)
      for (double u = unit(rng); t + 1 < n_species && (u -= s.species_fraction[t]) >= 0.0;) ++t;
    p.add(x, ri, n_species ? s.species_density_kg_m3[t] : s.density_kg_m3, v, false,
          std::uint8_t(t));
  }
  return p;
}

double bed_height(const ParticleStore& p) {
  const std::size_t N = p.size();
  if (N == 0) return 0.0;
  std::vector<double> top(N);
  for (std::size_t i = 0; i < N; ++i) top[i] = p.position[i].z + p.radius[i];
  const std::size_t q = std::min(N - 1, std::size_t(0.995 * double(N)));
  std::nth_element(top.begin(), top.begin() + q, top.end());
  return top[q];
}

double bulk_density(const ParticleStore& p, const V3& box, double height_m) {
  double mass = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) mass += p.mass(i);
  return height_m > 0.0 ? mass / (box.x * box.y * height_m) : 0.0;
}

BedMetrics measure_bed(const DemSolver& solver, double inset_m) {
  const ParticleStore& p = solver.particles();
  const Domain& dm = solver.parameters().domain;
  BedMetrics m;
  m.kinetic_energy_J = solver.kinetic_energy();
  const std::size_t N = p.size();
  if (N == 0) return m;
  for (std::size_t i = 0; i < N; ++i)
    for (int d = 0; d < 3; ++d)
      if (!dm.periodic[d] && (p.position[i][d] < 0.0 || p.position[i][d] > dm.box[d])) {
        ++m.outside_box;
        break;
      }
  m.bed_height_m = bed_height(p);
  const double z1 = 0.2 * m.bed_height_m, z2 = 0.7 * m.bed_height_m;
  const double x1 = dm.periodic[0] ? 0.0 : inset_m, x2 = dm.box.x - x1;
  const double y1 = dm.periodic[1] ? 0.0 : inset_m, y2 = dm.box.y - y1;
  double vol = 0.0;
  for (std::size_t i = 0; i < N; ++i) {
    const V3& x = p.position[i];
    if (x.z >= z1 && x.z < z2 && x.x >= x1 && x.x < x2 && x.y >= y1 && x.y < y2)
      vol += 4.0 / 3.0 * std::numbers::pi * std::pow(p.radius[i], 3);
  }
  m.packing_fraction = vol / ((x2 - x1) * (y2 - y1) * (z2 - z1));
  return m;
}

PackResult pack(DemSolver& solver, const PackSpec& spec, const PackProgress& progress,
                const PackAdvance& advance) {
  PackResult res;
  const ContactTable laws = solver.parameters().laws;
  const WallSet walls = solver.parameters().walls;
  const double n = std::max<double>(1.0, double(solver.particles().size()));
  auto settle = [&](char stage, long min_steps, long& steps) {
    while (steps < spec.max_steps) {
      if (advance)
        advance(spec.check_every);
      else
        solver.run(spec.check_every);
      steps += spec.check_every;
      const double ke = solver.kinetic_energy();
      if (progress) progress(steps, ke, stage);
      if (steps >= min_steps && ke / n < spec.ke_per_particle_J) return true;
    }
    return false;
  };
  solver.set_laws(spec.settle_laws, spec.settle_walls);
  const bool a = settle('A', 0, res.steps_a);
  solver.set_laws(laws, walls);
  const bool b = settle('B', spec.final_steps, res.steps_b);
  res.settled = a && b;
  res.metrics = measure_bed(solver);
  return res;
}

}  // namespace fictio::dem
