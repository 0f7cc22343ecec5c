// The start of a coupled run (core/step/start_state.hpp, called by app/coupled_run.cpp): a
// sphere placed on the bed surface rests on dem::bed_height; the particles overlapping a sphere
// are carved out (checked against a brute-force count over the bed), the others kept in bed
// order; the bed's contact histories follow the kept particles and those of carved ones are
// dropped; run.seed perturbs within its stated bounds, reproducibly.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/dem/contact_search.hpp"
#include "core/dem/packing.hpp"
#include "core/step/start_state.hpp"

using namespace fictio;

namespace {

constexpr double kRadius = 1.15e-3, kSpacing = 2.4e-3, kJitter = 5e-5;  // m
constexpr int kNx = 14, kNz = 12;  // 14 × 14 × 12 lattice in a 35 mm box

// A jittered simple-cubic bed: no two particles overlap (spacing − 2 jitter > 2 r), the top
// layer's centres at kTop ± kJitter.
constexpr double kTop = kRadius + (kNz - 1) * kSpacing;
dem::ParticleStore lattice_bed() {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> j(-kJitter, kJitter);
  dem::ParticleStore bed;
  for (int k = 0; k < kNz; ++k)
    for (int y = 0; y < kNx; ++y)
      for (int x = 0; x < kNx; ++x) {
        const dem::V3 c{1.5e-3 + x * kSpacing + j(rng), 1.5e-3 + y * kSpacing + j(rng),
                        kRadius + k * kSpacing + j(rng)};
        const bool odd = (x + y + k) % 2 == 1;  // a second species: char, 1200 kg/m3
        bed.add(c, kRadius, odd ? 1200.0 : 2500.0, {}, false, odd ? 1 : 0);
      }
  return bed;
}

dem::SphereBody sphere_at(const dem::V3& c) {
  return dem::SphereBody::make(c, 0.01, 1530.0, false);
}

bool equal(const dem::V3& a, const dem::V3& b) { return a.x == b.x && a.y == b.y && a.z == b.z; }

bool overlaps(const dem::V3& x, double r, const dem::SphereBody& s) {
  return dem::norm(x - s.position) < s.radius + r;
}

}  // namespace

TEST_CASE(
    "unit: start state, a sphere placed on the bed surface rests with its bottom at the bed "
    "height") {
  const dem::ParticleStore bed = lattice_bed();
  const double h = dem::bed_height(bed);
  // 99.5th percentile of z + r: the top layer holds 1/12 of the particles, so it lies there
  CHECK(std::abs(h - (kTop + kRadius)) <= kJitter);
  StartSpec spec;
  spec.place_on_bed = {true};
  spec.particle_diameter_m = 2 * kRadius;
  const StartState s = start_state(bed, {sphere_at({0.0175, 0.0175, 0.5})}, {}, spec);
  REQUIRE(s.spheres.size() == 1);
  CHECK(s.spheres[0].position.z - s.spheres[0].radius == doctest::Approx(h).epsilon(1e-14));
  CHECK(s.spheres[0].position.x == 0.0175);  // seed 0: x, y as given
  CHECK(s.spheres[0].position.y == 0.0175);
  // the sphere lies above z = h: only particles reaching above h can overlap it
  std::size_t above = 0;
  for (std::size_t i = 0; i < bed.size(); ++i) above += bed.position[i].z + bed.radius[i] > h;
  CHECK(s.carved <= above);
  CHECK(above <= bed.size() / 100);  // 0.5 % of the bed, rounded
  CHECK(s.carved + s.particles.size() == bed.size());
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    CHECK_FALSE(overlaps(s.particles.position[i], s.particles.radius[i], s.spheres[0]));

  spec.place_on_bed = {false};  // sphere.place = "position": z as given
  const StartState t = start_state(bed, {sphere_at({0.0175, 0.0175, 0.5})}, {}, spec);
  CHECK(t.spheres[0].position.z == 0.5);
  CHECK(t.carved == 0);
  CHECK(t.particles.size() == bed.size());
}

TEST_CASE(
    "unit: start state carves exactly the particles overlapping a sphere (brute-force count)") {
  const dem::ParticleStore bed = lattice_bed();
  for (std::uint64_t seed : {0u, 5u}) {
    CAPTURE(seed);
    StartSpec spec;
    spec.seed = seed;
    spec.particle_diameter_m = 2 * kRadius;
    const StartState s = start_state(bed, {sphere_at({0.0175, 0.0175, 0.015})}, {}, spec);
    const dem::SphereBody& sp = s.spheres[0];
    std::vector<std::size_t> expected_kept;
    std::size_t expected_carved = 0;
    for (std::size_t i = 0; i < bed.size(); ++i) {
      if (overlaps(bed.position[i], bed.radius[i], sp))
        ++expected_carved;
      else
        expected_kept.push_back(i);
    }
    // a sphere of radius 10 mm in a lattice of 2.4 mm: (4/3 π (11.15 mm)³) / (2.4 mm)³ ≈ 420
    CHECK(expected_carved > 300);
    CHECK(s.carved == expected_carved);
    CHECK(s.particles.size() + s.carved == bed.size());
    REQUIRE(s.particles.size() == expected_kept.size());
    bool same = true;
    for (std::size_t k = 0; k < expected_kept.size(); ++k) {
      const std::size_t b = expected_kept[k];
      same = same && equal(s.particles.position[k], bed.position[b]) &&
             s.particles.radius[k] == bed.radius[b] && s.particles.id[k] == k &&
             s.particles.inv_mass[k] == bed.inv_mass[b] && s.particles.type[k] == bed.type[b];
      CHECK_FALSE(overlaps(s.particles.position[k], s.particles.radius[k], sp));
    }
    CHECK(same);  // the kept particles, in bed order, ids 0 … kept − 1, own mass and species
    const double m = 2500.0 * 4.0 / 3.0 * M_PI * std::pow(kRadius, 3);
    CHECK(s.particles.mass(0) == doctest::Approx(m).epsilon(1e-14));
  }
}

TEST_CASE(
    "unit: start state with run.seed: sphere x, y within ±d_p/2, velocities within ±1 mm/s, "
    "reproducible") {
  const dem::ParticleStore bed = lattice_bed();
  StartSpec spec;
  spec.seed = 7;
  spec.particle_diameter_m = 2 * kRadius;
  const dem::V3 c{0.0175, 0.0175, 0.015};
  const StartState a = start_state(bed, {sphere_at(c)}, {}, spec);
  const StartState b = start_state(bed, {sphere_at(c)}, {}, spec);
  spec.seed = 8;
  const StartState other = start_state(bed, {sphere_at(c)}, {}, spec);
  const dem::V3 d = a.spheres[0].position - c;
  CHECK(std::abs(d.x) <= kRadius);
  CHECK(std::abs(d.y) <= kRadius);
  CHECK(d.z == 0.0);
  CHECK((d.x != 0.0 || d.y != 0.0));
  double vmax = 0.0;
  for (const dem::V3& v : a.particles.velocity)
    vmax = std::max({vmax, std::abs(v.x), std::abs(v.y), std::abs(v.z)});
  CHECK(vmax > 0.0);
  CHECK(vmax <= 1e-3);
  CHECK(equal(a.spheres[0].position, b.spheres[0].position));  // the same seed, the same start
  bool same = a.particles.size() == b.particles.size();
  for (std::size_t i = 0; same && i < a.particles.size(); ++i)
    same = equal(a.particles.velocity[i], b.particles.velocity[i]);
  CHECK(same);
  CHECK_FALSE(equal(a.spheres[0].position, other.spheres[0].position));
}

TEST_CASE(
    "unit: start state renames contact histories to the kept particles, drops those of carved "
    "ones") {
  const dem::ParticleStore bed = lattice_bed();
  const std::uint32_t n = std::uint32_t(bed.size());
  // records between neighbours in bed order, with the floor (wall z0 = 4) and with the sphere
  std::vector<dem::ContactHistory> h;
  for (std::uint32_t i = 0; i + 1 < n; ++i) {
    h.push_back({i, i + 1, {float(i), 0.f, 0.f}});
    if (i % 3 == 0) h.push_back({i, dem::kWallTag + 4, {0.f, float(i), 0.f}});
    if (i % 5 == 0) h.push_back({i, dem::kSphereTag + 0, {0.f, 0.f, float(i)}});
  }
  StartSpec spec;
  spec.particle_diameter_m = 2 * kRadius;
  const StartState s = start_state(bed, {sphere_at({0.0175, 0.0175, 0.015})}, h, spec);
  // expected: brute force over the bed, kept ids in bed order
  std::vector<std::uint32_t> id(n, 0xFFFFFFFFu);
  std::uint32_t next = 0;
  for (std::uint32_t i = 0; i < n; ++i)
    if (!overlaps(bed.position[i], bed.radius[i], s.spheres[0])) id[i] = next++;
  std::vector<dem::ContactHistory> expected;
  for (dem::ContactHistory r : h) {
    if (id[r.a] == 0xFFFFFFFFu || (dem::is_particle(r.b) && id[r.b] == 0xFFFFFFFFu)) continue;
    r.a = id[r.a];
    if (dem::is_particle(r.b)) r.b = id[r.b];
    expected.push_back(r);
  }
  CHECK(s.carved > 0);
  CHECK(expected.size() < h.size());
  REQUIRE(s.histories.size() == expected.size());
  bool same = true;
  for (std::size_t k = 0; k < expected.size(); ++k)
    same = same && s.histories[k].a == expected[k].a && s.histories[k].b == expected[k].b &&
           s.histories[k].xi.x == expected[k].xi.x && s.histories[k].xi.y == expected[k].xi.y &&
           s.histories[k].xi.z == expected[k].xi.z;
  CHECK(same);
  for (const dem::ContactHistory& r : s.histories) {  // every record names a kept particle
    CHECK(r.a < s.particles.size());
    if (dem::is_particle(r.b)) CHECK(r.b < s.particles.size());
  }
}
