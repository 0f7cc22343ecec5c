#include "io/dem/dem_scene.hpp"

#include <algorithm>
#include <cmath>

namespace fictio::io {

namespace {
const SceneEntry& at(const Scene& s, const std::string& key) { return s.entries.at(key); }
double num(const Scene& s, const std::string& k) { return std::get<double>(at(s, k).value); }
long long integer(const Scene& s, const std::string& k) {
  return std::get<long long>(at(s, k).value);
}
const std::string& str(const Scene& s, const std::string& k) {
  return std::get<std::string>(at(s, k).value);
}
dem::V3 vec(const Scene& s, const std::string& k) {
  return dem::V3(std::get<Vec3>(at(s, k).value));
}
[[noreturn]] void fail(const Scene& s, const std::string& key, const std::string& what) {
  throw SceneError(at(s, key).origin + ": key '" + key + "': " + what);
}
dem::ContactLaw law(const Scene& s, const std::string& pair) {
  const std::string p = "contact." + pair + ".";
  return dem::ContactLaw::from(num(s, p + "stiffness_normal"), num(s, p + "stiffness_tangential"),
                               num(s, p + "restitution"), num(s, p + "friction"));
}
}  // namespace

bool is_dem_scene(const Scene& scene) { return str(scene, "bed.kind") == "particles"; }

DemScene dem_scene(const Scene& s) {
  using namespace dem;
  DemScene d;
  if (!is_dem_scene(s)) fail(s, "bed.kind", "a DEM scene needs bed.kind = \"particles\"");
  const Grid& g = s.config.grid;
  const V3 box{g.n[0] * g.cell_size_m, g.n[1] * g.cell_size_m, g.n[2] * g.cell_size_m};
  DemParameters& p = d.params;
  p.domain.box = box;
  try {
    p.domain.walls = parse_walls(str(s, "dem.walls"));
  } catch (const std::exception& e) {
    fail(s, "dem.walls", e.what());
  }
  try {
    p.domain.periodic = parse_periodic(str(s, "dem.periodic"));
  } catch (const std::exception& e) {
    fail(s, "dem.periodic", e.what());
  }
  p.gravity = vec(s, "dem.gravity");
  p.dt_s = num(s, "dem.dt");
  d.particle_diameter_m = s.config.bed.particle_diameter_m;  // d_32 with a distribution
  d.particle_density_kg_m3 = num(s, "bed.particle_density");
  const SizeDistribution size = scene_size_distribution(s);
  d.species = scene_species(s);
  p.skin_m = num(s, "dem.skin") * d.particle_diameter_m;
  p.laws.set(BodyKind::Particle, BodyKind::Particle, law(s, "particle_particle"));
  // several species: the flat per-pair table (like pairs: the species' own law)
  for (std::size_t a = 0; d.species.size() > 1 && a < d.species.size(); ++a)
    for (std::size_t b = a; b < d.species.size(); ++b)
      p.laws.set_species(int(a), int(b),
                         a == b ? d.species[a].law : mixed_law(d.species[a].law, d.species[b].law));
  p.laws.set(BodyKind::Particle, BodyKind::Sphere, law(s, "particle_sphere"));
  p.laws.set(BodyKind::Sphere, BodyKind::Sphere, law(s, "sphere_sphere"));
  p.laws.set(BodyKind::Particle, BodyKind::Wall, law(s, "particle_wall"));
  p.laws.set(BodyKind::Sphere, BodyKind::Wall, law(s, "sphere_wall"));
  // per wall: [contact.wall_<name>] keys, each inheriting contact.particle_wall / sphere_wall
  static const char* const wall_names[kWalls] = {"x0", "x1", "y0", "y1", "z0", "z1"};
  auto wall_law = [&](const std::string& k) {
    return ContactLaw::from(num(s, k + "stiffness_normal"), num(s, k + "stiffness_tangential"),
                            num(s, k + "restitution"), num(s, k + "friction"));
  };
  for (int w = 0; w < kWalls; ++w) {
    const std::string t = std::string("contact.wall_") + wall_names[w] + ".";
    p.walls[w].particle_law = wall_law(t);
    p.walls[w].sphere_law = wall_law(t + "sphere_");
  }
  // stability of the explicit step: ~ 20 steps per contact is comfortable, fewer than 3 is
  // refused (the §8.3 bed has 4.5 per particle–particle contact); every law a particle meets:
  // particle–particle (m_eff = m/2), particle–sphere and each enabled wall's (m_eff ≈ m)
  // the lightest particle (the smallest of the lightest species) sets the shortest contact
  double rho_min = d.particle_density_kg_m3;
  if (!d.species.empty()) {
    rho_min = d.species[0].density_kg_m3;
    for (const SpeciesConfig& c : d.species) rho_min = std::min(rho_min, c.density_kg_m3);
  }
  const double d_min = size.uniform() ? d.particle_diameter_m : size.min_diameter();
  const double m = rho_min * M_PI / 6.0 * std::pow(d_min, 3);
  auto check_dt = [&](const ContactLaw& law, double m_eff, const std::string& which) {
    const double tc = law.contact_time(m_eff);
    if (tc / p.dt_s < 3.0)
      fail(s, "dem.dt",
           "expected at most t_c/3 = " + format_value(tc / 3) +
               " s (contact time t_c = " + format_value(tc) + " s of the " + which + " contacts)");
  };
  check_dt(p.laws(BodyKind::Particle, BodyKind::Particle), m / 2, "particle–particle");
  for (std::size_t a = 0; d.species.size() > 1 && a < d.species.size(); ++a)
    for (std::size_t b = a; b < d.species.size(); ++b)
      check_dt(p.laws.species(int(a), int(b)), m / 2,
               "particle–particle " + d.species[a].name + "–" + d.species[b].name);
  if (!s.config.spheres.empty())
    check_dt(p.laws(BodyKind::Particle, BodyKind::Sphere), m, "particle–sphere");
  for (int w = 0; w < kWalls; ++w) {
    const std::string wall = wall_names[w];
    if (p.domain.walls[w])
      check_dt(p.walls[w].particle_law, m,
               "particle–wall " + wall + " (contact.wall_" + wall + ")");
  }

  for (const SphereConfig& sc : s.config.spheres) {  // in scene order: sphere j is spheres[j]
    SphereBody b =
        SphereBody::make(V3(sc.position_m), 0.5 * sc.diameter_m, sc.density_kg_m3, sc.fixed);
    if (!sc.fixed) b.velocity = V3(sc.velocity_m_s), b.omega = V3(sc.angular_velocity_rad_s);
    d.spheres.push_back(b);
  }

  d.bed_file = str(s, "bed.file");
  RainSpec& r = d.rain;
  r.radius_m = 0.5 * d.particle_diameter_m;
  r.density_kg_m3 = d.particle_density_kg_m3;
  r.box = box;
  r.seed = std::uint64_t(integer(s, "bed.seed"));
  r.loose_fraction = num(s, "pack.loose_fraction");
  r.size = size;
  for (const SpeciesConfig& c : d.species)
    r.species_density_kg_m3.push_back(c.density_kg_m3), r.species_fraction.push_back(c.fraction);
  r.count = std::size_t(integer(s, "bed.particle_count"));
  if (r.count == 0) {
    const double h = num(s, "bed.height");
    if (h > 0.0) r.count = count_for_height(h, size, box);
  }
  if (r.count == 0 && d.bed_file.empty())
    fail(s, "bed.particle_count",
         "a DEM bed needs bed.particle_count > 0, bed.height > 0 or bed.file");
  if (d.bed_file.empty()) {
    const double vp =
        size.uniform() ? 4.0 / 3.0 * M_PI * std::pow(r.radius_m, 3) : size.mean_volume();
    const double rmax = size.uniform() ? r.radius_m : 0.5 * size.max_diameter();
    const double column =
        r.count * vp / (r.loose_fraction * (box.x - 2 * rmax) * (box.y - 2 * rmax));
    if (column + 2 * rmax > box.z)
      fail(s, "bed.particle_count",
           "the raining column (" + format_value(column) + " m at solid fraction " +
               format_value(r.loose_fraction) + ") does not fit in the box height " +
               format_value(box.z) + " m");
  }

  PackSpec& k = d.pack;
  k.ke_per_particle_J = num(s, "pack.kinetic_energy_per_particle");
  k.max_steps = long(integer(s, "pack.max_steps"));
  k.final_steps = long(integer(s, "pack.final_steps"));
  k.check_every = long(integer(s, "pack.check_every"));
  const double es = num(s, "pack.settle_restitution"), mus = num(s, "pack.settle_friction");
  for (int a = 0; a < kBodyKinds; ++a)
    for (int b = 0; b < kBodyKinds; ++b) {
      const ContactLaw& l = p.laws(BodyKind(a), BodyKind(b));
      k.settle_laws.set(BodyKind(a), BodyKind(b), ContactLaw::from(l.kn, l.kt, es, mus));
    }
  for (int a = 0; p.laws.species_count() > 1 && a < p.laws.species_count(); ++a)
    for (int b = a; b < p.laws.species_count(); ++b) {
      const ContactLaw& l = p.laws.species(a, b);
      k.settle_laws.set_species(a, b, ContactLaw::from(l.kn, l.kt, es, mus));
    }
  for (int w = 0; w < kWalls; ++w) {
    const Wall& src = p.walls[w];
    k.settle_walls[w].particle_law =
        ContactLaw::from(src.particle_law.kn, src.particle_law.kt, es, mus);
    k.settle_walls[w].sphere_law = ContactLaw::from(src.sphere_law.kn, src.sphere_law.kt, es, mus);
  }
  d.steps = long(integer(s, "dem.steps"));
  d.output_every = long(integer(s, "dem.output_every"));
  return d;
}

}  // namespace fictio::io
