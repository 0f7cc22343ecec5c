// Size distributions and species (issue 12, item 2): the Sauter mean of a distribution (its
// definition, d_32 = Σ n d³ / Σ n d² = 1 / Σ x_k / d_k for volume fractions x_k) and of its
// samples; the pair law of two species measured from a head-on collision; a binary frozen bed's
// pressure drop against Ergun (1952) with the bed's Sauter mean; a polydisperse bed packing
// denser than a monodisperse one; a bed file's densities and species kept by the scene.
#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <string>

#include "core/dem/packing.hpp"
#include "core/step/simulation.hpp"
#include "io/dem/bed_file.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/scene.hpp"
#include "tests/frozen_bed_ergun.hpp"
#include "tests/relative.hpp"
#include "tests/scene_files.hpp"

using namespace fictio;
using fictio::test::relative;

namespace {

dem::SizeDistribution binary_by_volume() {  // 1.5 and 3 mm, half of the volume each
  dem::SizeDistribution s;
  s.kind = dem::SizeDistribution::Kind::List;
  s.diameters = {1.5e-3, 3.0e-3}, s.fractions = {0.5, 0.5};
  return s;
}

double sample_sauter(const dem::SizeDistribution& s, int n) {
  std::mt19937_64 rng(11);
  double m3 = 0.0, m2 = 0.0;
  for (int i = 0; i < n; ++i) {
    const double d = s.sample(rng);
    m3 += d * d * d, m2 += d * d;
  }
  return m3 / m2;
}

// A DEM scene of a bed in a 30 mm periodic (x, y) box: SIZES the [bed.size_distribution] lines
// or a particle_diameter line, SPECIES extra tables.
std::string bed_scene(const std::string& name, const std::string& bed_lines,
                      const std::string& extra) {
  return test::write_scene("fictio_species", name,
                           "[grid]\nbox = [0.03, 0.03, 0.12]\ncell_size = 0.005\n"
                           "[bed]\nkind = \"particles\"\nparticle_density = 2500.0\nheight = 0.03\n"
                           "seed = 5\n" +
                               bed_lines +
                               "[dem]\ndt = 3.5e-5\nwalls = \"z0\"\nperiodic = \"xy\"\n"
                               "[contact.particle_particle]\nfriction = 0.1\n"
                               "[pack]\nsettle_friction = 0.1\nfinal_steps = 2000\n" +
                               extra);
}
const std::string kBinary =
    "[bed.size_distribution]\nkind = \"list\"\ndiameters = [1.5e-3, 3.0e-3]\n"
    "fractions = [0.5, 0.5]\nbasis = \"volume\"\n";

}  // namespace

TEST_CASE("unit: size distribution, Sauter mean by its definition and from samples") {
  const dem::SizeDistribution b = binary_by_volume();
  // by volume fractions x_k: d_32 = 1 / Σ x_k / d_k = 2 mm exactly
  CHECK(b.sauter_mean() == relative(1.0 / (0.5 / 1.5e-3 + 0.5 / 3.0e-3), 1e-12));
  CHECK(sample_sauter(b, 200000) == relative(2.0e-3, 0.01));
  dem::SizeDistribution by_number = b;
  by_number.by_volume = false;  // equal numbers: Σ d³ / Σ d² = (1.5³ + 3³) / (1.5² + 3²) mm
  CHECK(by_number.sauter_mean() == relative((3.375 + 27.0) / (2.25 + 9.0) * 1e-3, 1e-12));
  for (auto kind : {dem::SizeDistribution::Kind::Normal, dem::SizeDistribution::Kind::LogNormal})
    for (bool volume : {true, false}) {
      CAPTURE(int(kind));
      CAPTURE(volume);
      dem::SizeDistribution law;
      law.kind = kind, law.by_volume = volume;
      law.mean = 2.2e-3, law.sd = 0.4e-3, law.min = 1.5e-3, law.max = 3.0e-3;
      law.validate();
      // the quadrature's d_32 and the samples' agree within the sampling error (~0.2 %)
      CHECK(sample_sauter(law, 200000) == relative(law.sauter_mean(), 0.01));
      CHECK(law.sauter_mean() > law.min);
      CHECK(law.sauter_mean() < law.max);
    }
}

TEST_CASE("physics: two species collide head-on with the restitution of their mixed law") {
  // sand (e = 0.9) meets char (e = 0.5): the pair's law has e = 0.7 (dem::mixed_law); the
  // linear spring–dash-pot gives v_out / v_in = e exactly at contact end (contact_law.hpp)
  dem::DemParameters p;
  p.domain.box = {0.02, 0.02, 0.02};
  p.domain.walls = {};
  p.gravity = {};
  p.dt_s = 1e-6;
  p.skin_m = 1e-3;
  const dem::ContactLaw sand = dem::ContactLaw::from(800, 200, 0.9, 0.5),
                        char_ = dem::ContactLaw::from(400, 100, 0.5, 0.3);
  p.laws.set_species(0, 0, sand), p.laws.set_species(1, 1, char_);
  p.laws.set_species(0, 1, dem::mixed_law(sand, char_));
  CHECK(p.laws.species(1, 0).restitution == relative(0.7, 1e-15));
  CHECK(p.laws.species(0, 1).kn == relative(2 * 800.0 * 400.0 / 1200.0, 1e-15));
  dem::ParticleStore s;
  const double v0 = 0.2;
  s.add({0.008, 0.01, 0.01}, 1e-3, 2500.0, {v0, 0, 0}, false, 0);
  s.add({0.0121, 0.01, 0.01}, 1e-3, 1200.0, {-v0, 0, 0}, false, 1);
  dem::DemSolver solver(p, s, {});
  solver.run(20000);  // 20 ms: the contact (~0.2 ms) is long over
  const auto& q = solver.particles();
  const double v_rel = q.velocity[1].x - q.velocity[0].x;  // separating
  CHECK(v_rel / (2 * v0) == relative(0.7, 0.01));
  // the one-species law (sand on sand) is not what acted: its e = 0.9 is 30 % off
  CHECK(std::abs(v_rel / (2 * v0) - 0.9) > 0.1);
}

TEST_CASE("physics: binary frozen bed, pressure drop equals Ergun with the Sauter mean diameter") {
  // 1.5 and 3 mm particles, half of the solids volume each (d_32 = 2 mm), placed at random
  // without overlap (the rain's random sequential addition, solid fraction 0.39) in a 35 mm
  // box, frozen; the gas through it against Ergun (1952),
  //   dp/dz = 150 μ (1−ε)² u0 / (ε³ d²) + 1.75 ρ (1−ε) u0² / (ε³ d),
  // with d the bed's Sauter mean and ε each plane's measured one
  dem::RainSpec rain;
  rain.size = binary_by_volume();
  rain.box = {0.035, 0.035, 0.12};
  rain.loose_fraction = 0.39;
  rain.seed = 3;
  rain.count = dem::count_for_height(0.06, rain.size, rain.box, 0.39);
  const dem::ParticleStore bed = dem::rain(rain);
  double m3 = 0.0, m2 = 0.0, top = 0.0;
  for (std::size_t i = 0; i < bed.size(); ++i) {
    const double r = bed.radius[i];
    m3 += r * r * r, m2 += r * r, top = std::max(top, bed.position[i].z + r);
  }
  const double d32 = 2.0 * m3 / m2;  // the bed's own Sauter mean
  CHECK(d32 == relative(2.0e-3, 0.02));
  const double u0 = 0.5;
  const std::string src = FICTIO_SOURCE_DIR;
  io::Scene gas =
      io::load_scene(src + "/cases/fixed_sphere_ideal.toml",
                     {"sphere.enabled=false", "grid.box=[0.035, 0.035, 0.12]",
                      "grid.cell_size=0.005", "bed.particle_diameter=" + std::to_string(d32),
                      "gas.superficial_velocity=" + std::to_string(u0), "output.fields=false"});
  SimulationConfig config = gas.config;
  config.bed.kind = BedKind::Frozen;
  config.bed.file = "(in memory)";
  for (std::size_t i = 0; i < bed.size(); ++i) {
    config.bed.frozen_centres_m.push_back(bed.position[i].array());
    config.bed.frozen_radii_m.push_back(bed.radius[i]);
  }
  Simulation sim(config);
  const RunResult r = sim.run();
  REQUIRE(r.converged);
  const fictio::test::ErgunComparison c = fictio::test::ergun_between(sim, top, d32, u0, 3);
  MESSAGE("binary frozen bed: " << bed.size() << " particles, d_32 " << d32 << " m, dp "
                                << c.measured_Pa << " Pa, Ergun " << c.expected_Pa << " Pa, mid ε "
                                << c.mid_void_fraction);
  CHECK(c.measured_Pa == relative(c.expected_Pa, 0.05));
  // the bed's number mean diameter is more than 10 % from d_32: the test tells the two apart
  double mean_d = 0.0;
  for (double rr : config.bed.frozen_radii_m) mean_d += 2.0 * rr / double(bed.size());
  CAPTURE(mean_d);
  CHECK(std::abs(mean_d - d32) > 0.1 * d32);
}

TEST_CASE("physics: a polydisperse bed packs denser than a monodisperse one") {
  // the same box, laws and pack, 2 mm particles against 1.5 and 3 mm ones of the same Sauter
  // mean: the small ones fill the gaps between the large ones (random close packing rises with
  // the size spread: Farr & Groot, J. Chem. Phys. 131, 244104, 2009)
  auto packing = [](const std::string& path) {
    const io::Scene s = io::load_scene(path, {});
    const io::DemScene d = io::dem_scene(s);
    dem::DemSolver solver(d.params, dem::rain(d.rain), d.spheres);
    const dem::PackResult r = dem::pack(solver, d.pack);
    REQUIRE(r.settled);
    MESSAGE(path << ": " << solver.particles().size() << " particles, packing fraction "
                 << r.metrics.packing_fraction);
    return r.metrics.packing_fraction;
  };
  const double mono = packing(bed_scene("mono.toml", "particle_diameter = 2.0e-3\n", ""));
  const double poly = packing(bed_scene("poly.toml", "", kBinary));
  CHECK(poly > mono);
}

TEST_CASE("unit: species and size keys, the pack cache key and a bed file's species kept") {
  const std::string two =
      kBinary +
      "[[bed.species]]\nname = \"sand\"\ndensity = 2650.0\nfraction = 0.8\n"
      "[[bed.species]]\nname = \"char\"\ndensity = 1200.0\nfraction = 0.2\nrestitution = 0.5\n";
  const io::Scene s = io::load_scene(bed_scene("two.toml", "", two), {});
  REQUIRE(s.species_count == 2);
  const auto species = io::scene_species(s);
  CHECK(species[1].name == "char");
  CHECK(species[1].law.restitution == 0.5);
  CHECK(species[0].law.restitution == 0.9);  // inherited from contact.particle_particle
  CHECK(s.config.bed.particle_diameter_m == relative(2.0e-3, 1e-12));  // d_32
  const io::DemScene d = io::dem_scene(s);
  CHECK(d.params.laws.species_count() == 2);
  CHECK(d.params.laws.species(0, 1).restitution == relative(0.7, 1e-15));
  CHECK(io::pack_cache_key_text(s).find("bed.species.1.density = 1200") != std::string::npos);
  // a one-size, one-species scene's cache key has none of the new keys (the same cache name)
  const io::Scene one = io::load_scene(FICTIO_SOURCE_DIR "/cases/bubbling_bed_sphere_quick.toml");
  CHECK(io::pack_cache_key_text(one).find("size_distribution") == std::string::npos);
  CHECK(io::pack_cache_key_text(one).find("species") == std::string::npos);

  // errors name the key
  auto err = [](const std::string& name, const std::string& text) {
    return test::error_of(bed_scene(name, "", text));
  };
  CHECK(err("e1.toml", kBinary + "[[bed.species]]\nfraction = 0.5\n")
            .find("bed.species.0.fraction") != std::string::npos);
  CHECK(err("e2.toml",
            "[bed.size_distribution]\nkind = \"list\"\ndiameters = [1e-3, 2e-3]\n"
            "fractions = [1.0]\n")
            .find("bed.size_distribution.diameters") != std::string::npos);
  CHECK(err("e3.toml", "[bed.size_distribution]\nkind = \"normal\"\nmin = 3e-3\nmax = 2e-3\n")
            .find("bed.size_distribution.max") != std::string::npos);
  // bed.particle_diameter beside a distribution is not used: d_p is the d_32
  CHECK(io::load_scene(bed_scene("e4.toml", "particle_diameter = 3e-3\n", kBinary))
            .config.bed.particle_diameter_m == relative(2.0e-3, 1e-12));

  // a bed file keeps each particle's density and species, a run loads them as they are
  dem::RainSpec rain = d.rain;
  rain.count = 6000;  // its d_32 within the 1 % the scene allows (sampling: ~0.4 %)
  const dem::ParticleStore bed = dem::rain(rain);
  std::size_t chars = 0;
  for (auto t : bed.type) chars += t == 1;
  CHECK(chars > 0);
  CHECK(chars < bed.size());
  const std::string file = test::write_scene("fictio_species", "two.fbed", "");
  io::write_bed_file(file, bed, rain.box);
  const io::BedFile loaded = io::load_scene_bed(s, "bed.file", file, true);
  REQUIRE(loaded.particles.size() == bed.size());
  bool same = true;
  for (std::size_t i = 0; i < bed.size(); ++i)
    same = same && loaded.particles.type[i] == bed.type[i] &&
           loaded.particles.radius[i] == bed.radius[i] &&
           loaded.particles.inv_mass[i] == bed.inv_mass[i];
  CHECK(same);  // to the bit: the mass of the species' density, not of the file's m / V
  // the same file for a scene whose char is denser: refused, naming the key
  const io::Scene other =
      io::load_scene(bed_scene("other.toml", "", two + ""), {"bed.species.1.density=1300"});
  try {
    io::load_scene_bed(other, "bed.file", file, true);
    FAIL("a bed of other densities was accepted");
  } catch (const io::SceneError& e) {
    CHECK(std::string(e.what()).find("bed.species.1.density") != std::string::npos);
  }
}
