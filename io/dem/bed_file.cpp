#include "io/dem/bed_file.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>

#include "io/fnv1a.hpp"

namespace fictio::io {

static_assert(sizeof(dem::ContactHistory) == 20, "history records are 20 bytes on file");

namespace {
std::string tmp_name(const std::string& path) {
  // a temporary name of this process and thread: sweep members that pack the same missing
  // pack cache at once each rename their own complete file (the same bed) into place
  return path + ".tmp" + std::to_string(::getpid()) + "_" +
         std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
}
}  // namespace

void write_bed_records(const std::string& path, const BedRecords& bed) {
  const std::string tmp = tmp_name(path);
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write " + path);
    const std::size_t n = bed.particles.size();
    f.precision(17);
    f << "fictio-bed 2\nparticles " << n << "\nbox " << bed.box.x << " " << bed.box.y << " "
      << bed.box.z << "\n";
    if (!bed.histories.empty()) f << "histories " << bed.histories.size() << "\n";
    for (const auto& [k, v] : bed.info) f << k << " " << v << "\n";
    f << "data\n";
    std::vector<double> rec(5 * n);
    std::vector<std::uint8_t> species(n);
    for (std::size_t i = 0; i < n; ++i) {
      const BedRecord& r = bed.particles[i];
      rec[5 * i + 0] = r.position.x, rec[5 * i + 1] = r.position.y, rec[5 * i + 2] = r.position.z;
      rec[5 * i + 3] = r.radius, rec[5 * i + 4] = r.density;
      species[i] = r.species;
    }
    f.write(reinterpret_cast<const char*>(rec.data()),
            std::streamsize(rec.size() * sizeof(double)));
    f.write(reinterpret_cast<const char*>(species.data()), std::streamsize(n));
    f.write(reinterpret_cast<const char*>(bed.histories.data()),
            std::streamsize(bed.histories.size() * sizeof(dem::ContactHistory)));
    f.close();
    if (!f) {
      std::filesystem::remove(tmp);
      throw std::runtime_error("cannot write " + path);
    }
  }
  std::filesystem::rename(tmp, path);
}

void write_bed_file(const std::string& path, const dem::ParticleStore& p, const dem::V3& box,
                    const std::vector<std::pair<std::string, std::string>>& info,
                    std::vector<dem::ContactHistory> histories) {
  {  // ids → record numbers
    std::uint32_t max_id = 0;
    for (std::uint32_t id : p.id) max_id = std::max(max_id, id);
    std::vector<std::uint32_t> record(p.size() ? std::size_t(max_id) + 1 : 0, kRemoved);
    for (std::size_t i = 0; i < p.size(); ++i) record[p.id[i]] = std::uint32_t(i);
    renumber_histories(histories, record);
  }
  BedRecords bed;
  bed.box = box, bed.info = info, bed.histories = std::move(histories);
  bed.particles.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double m = p.mass(i), r = p.radius[i];
    bed.particles[i] = {p.position[i], r, m / (4.0 / 3.0 * M_PI * r * r * r), p.type[i]};
  }
  write_bed_records(path, bed);
}

BedRecords read_bed_records(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open packed-bed file " + path);
  BedRecords b;
  std::string line;
  if (!std::getline(f, line) || line.rfind("fictio-bed ", 0) != 0)
    throw std::runtime_error(path + ": not a fictio packed-bed file");
  if (line == "fictio-bed 1")
    b.version = 1;
  else if (line == "fictio-bed 2")
    b.version = 2;
  else
    throw std::runtime_error(path + ": packed-bed file version '" + line.substr(11) +
                             "'; this build reads versions 1 and 2");
  std::size_t n = 0, m = 0;
  bool has_n = false;
  while (std::getline(f, line) && line != "data") {
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (key == "particles")
      in >> n, has_n = true;
    else if (key == "box")
      in >> b.box.x >> b.box.y >> b.box.z;
    else if (key == "histories")
      in >> m;
    else {
      std::string rest;
      std::getline(in, rest);
      b.info.emplace_back(key, rest.empty() ? rest : rest.substr(1));
    }
  }
  if (!has_n || line != "data") throw std::runtime_error(path + ": header without particles/data");
  // the body's size is known from the header: check it before allocating
  const auto here = f.tellg();
  f.seekg(0, std::ios::end);
  const std::size_t left = std::size_t(f.tellg() - here);
  f.seekg(here);
  const std::size_t per = 5 * sizeof(double) + (b.version >= 2 ? 1 : 0);
  const std::size_t hist = sizeof(dem::ContactHistory);
  if (n > left / per)
    throw std::runtime_error(path + ": truncated (expected " + std::to_string(n) + " particles)");
  if (m > (left - n * per) / hist)
    throw std::runtime_error(path + ": truncated (expected " + std::to_string(m) +
                             " contact histories)");
  if (left != n * per + m * hist)
    throw std::runtime_error(path + ": body of " + std::to_string(left) + " bytes; the header (" +
                             std::to_string(n) + " particles, " + std::to_string(m) +
                             " histories, version " + std::to_string(b.version) + ") says " +
                             std::to_string(n * per + m * hist));
  std::vector<double> rec(5 * n);
  std::vector<std::uint8_t> species(n, 0);
  f.read(reinterpret_cast<char*>(rec.data()), std::streamsize(rec.size() * sizeof(double)));
  if (b.version >= 2) f.read(reinterpret_cast<char*>(species.data()), std::streamsize(n));
  b.histories.resize(m);
  f.read(reinterpret_cast<char*>(b.histories.data()), std::streamsize(m * hist));
  if (!f) throw std::runtime_error(path + ": cannot read its body");
  b.particles.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = &rec[5 * i];
    // a body the DEM can move: finite position, a mass and a moment of inertia that are
    // positive normal numbers (a radius of 1e-120 m has none)
    const double mass = r[4] * 4.0 / 3.0 * M_PI * r[3] * r[3] * r[3];
    if (!(r[3] > 0.0) || !(r[4] > 0.0) || !std::isfinite(r[0] + r[1] + r[2] + r[3] + r[4]) ||
        !std::isnormal(mass) || !std::isnormal(0.4 * mass * r[3] * r[3]))
      throw std::runtime_error(path + ": bad record " + std::to_string(i));
    b.particles[i] = {{r[0], r[1], r[2]}, r[3], r[4], species[i]};
  }
  for (std::size_t k = 0; k < m; ++k) {
    const dem::ContactHistory& h = b.histories[k];
    const bool wall_ok = !dem::is_wall(h.b) || h.b - dem::kWallTag < std::uint32_t(dem::kWalls);
    if (h.a >= n || (dem::is_particle(h.b) && (h.b >= n || h.b == h.a)) || !wall_ok ||
        !std::isfinite(h.xi.x + h.xi.y + h.xi.z))
      throw std::runtime_error(path + ": bad contact history " + std::to_string(k));
  }
  return b;
}

namespace {
BedFile bed_file_of(BedRecords&& r) {
  BedFile b;
  b.box = r.box, b.info = std::move(r.info), b.histories = std::move(r.histories);
  b.particles.reserve(r.particles.size());
  for (const BedRecord& p : r.particles)
    b.particles.add(p.position, p.radius, p.density, {}, false, p.species);
  return b;
}
}  // namespace

BedFile read_bed_file(const std::string& path) { return bed_file_of(read_bed_records(path)); }

std::string describe_bed(const BedRecords& bed) {
  const std::size_t n = bed.particles.size();
  if (n == 0) return "no particles";
  double d_lo = INFINITY, d_hi = 0.0, d_sum = 0.0, rho_lo = INFINITY, rho_hi = 0.0;
  bool species[256] = {};
  for (const BedRecord& p : bed.particles) {
    d_lo = std::min(d_lo, 2 * p.radius), d_hi = std::max(d_hi, 2 * p.radius);
    d_sum += 2 * p.radius;
    rho_lo = std::min(rho_lo, p.density), rho_hi = std::max(rho_hi, p.density);
    species[p.species] = true;
  }
  auto range = [](double lo, double hi) {
    char t[64];
    if (lo == hi)
      std::snprintf(t, sizeof t, "%.6g", lo);
    else
      std::snprintf(t, sizeof t, "%.6g-%.6g", lo, hi);
    return std::string(t);
  };
  char mean[32];
  std::snprintf(mean, sizeof mean, "%.6g", d_sum / double(n));
  std::string s = std::to_string(n) + " particles, diameter " + range(d_lo, d_hi) + " m (mean " +
                  mean + "), density " + range(rho_lo, rho_hi) + " kg/m3, species";
  const char* sep = " ";
  for (int k = 0; k < 256; ++k)
    if (species[k]) s += sep + std::to_string(k), sep = ", ";
  return s;
}

namespace {
std::string box_text(const dem::V3& b) {
  char t[96];
  std::snprintf(t, sizeof t, "%f x %f x %f m", b.x, b.y, b.z);
  return t;
}
}  // namespace

BedFile load_scene_bed(const Scene& scene, const std::string& key, const std::string& path,
                       bool check_density) {
  const std::string where = scene.entries.at(key).origin + ": key '" + key + "' = " + path;
  BedRecords r;
  try {
    r = read_bed_records(path);
  } catch (const std::exception& e) {
    throw SceneError(where + ": " + e.what());
  }
  const std::string holds = " (the file holds " + describe_bed(r) + ")";
  const Vec3 box = scene.config.grid.box_m();
  const SceneEntry& box_entry = scene.entries.at("grid.box");
  for (int d = 0; d < 3; ++d)
    if (std::abs(r.box[d] - box[d]) > 1e-9 * box[d])
      throw SceneError(where + ": packed in a box of " + box_text(r.box) +
                       "; grid.box must be the same (grid.box = " + format_value(box_entry.value) +
                       ", " + box_entry.origin + ")");
  const std::vector<BedRecord>& p = r.particles;
  if (p.empty()) throw SceneError(where + ": the bed has no particles");
  if (!has_size_distribution(scene)) {
    const SceneEntry& d_entry = scene.entries.at("bed.particle_diameter");
    const double d_p = std::get<double>(d_entry.value);
    double mean_d = 0.0;
    for (const BedRecord& q : p) mean_d += 2.0 * q.radius / double(p.size());
    if (std::abs(mean_d - d_p) > 0.01 * d_p)
      throw SceneError(where + ": its particles have a mean diameter of " +
                       format_value(SceneValue(mean_d)) +
                       " m; expected bed.particle_diameter = " + format_value(d_entry.value) +
                       " m (" + d_entry.origin + ") within 1 %" + holds);
  } else {  // a size distribution: the bed's Sauter mean Σ d³ / Σ d² against the law's
    const double d32 = scene_size_distribution(scene).sauter_mean();
    double m3 = 0.0, m2 = 0.0;
    for (const BedRecord& q : p) m3 += std::pow(q.radius, 3), m2 += q.radius * q.radius;
    const double bed_d32 = 2.0 * m3 / m2;
    if (std::abs(bed_d32 - d32) > 0.01 * d32)
      throw SceneError(where + ": its particles' Sauter mean diameter is " +
                       format_value(SceneValue(bed_d32)) + " m; expected the " +
                       "bed.size_distribution's, " + format_value(SceneValue(d32)) +
                       " m, within 1 %" + holds);
  }
  if (check_density) {  // each particle's density: its species' (bed.particle_density: one)
    const std::vector<SpeciesConfig> species = scene_species(scene);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const std::size_t t = p[i].species;
      const std::string key = species.empty() ? "bed.particle_density"
                                              : "bed.species." + std::to_string(t) + ".density";
      if (!species.empty() && t >= species.size())
        throw SceneError(where + ": particle " + std::to_string(i) + " is of species " +
                         std::to_string(t) + "; the scene has " + std::to_string(species.size()) +
                         " [[bed.species]] table(s)" + holds);
      if (species.empty() && t != 0)
        throw SceneError(where + ": particle " + std::to_string(i) + " is of species " +
                         std::to_string(t) +
                         "; a scene without [[bed.species]] tables has species 0 alone" + holds);
      const SceneEntry& rho_entry = scene.entries.at(key);
      const double rho = std::get<double>(rho_entry.value);
      if (std::abs(p[i].density - rho) > 1e-6 * rho)
        throw SceneError(where + ": particle " + std::to_string(i) + " has a density of " +
                         format_value(SceneValue(p[i].density)) + " kg/m3; expected " + key +
                         " = " + format_value(rho_entry.value) + " kg/m3 (" + rho_entry.origin +
                         ") within 1e-6" + holds);
    }
    // the particles get their species' density itself: the file's (m / V, written from the
    // mass) can differ in its last bits, and a bubbling bed is chaotic
    for (BedRecord& q : r.particles)
      q.density = species.empty() ? std::get<double>(scene.entries.at("bed.particle_density").value)
                                  : species[q.species].density_kg_m3;
  }
  return bed_file_of(std::move(r));
}

std::string pack_cache_key_text(const Scene& scene) {
  auto shapes_bed = [](const std::string& k) {
    auto starts = [&](const char* p) { return k.rfind(p, 0) == 0; };
    if (k == "grid.box") return true;
    if (starts("bed.size_distribution.") || starts("bed.species.")) return false;  // below
    if (starts("bed."))
      return k != "bed.kind" && k != "bed.file" && k != "bed.pack_cache" &&
             k != "bed.particle_fraction" && k != "bed.nominal_bulk_density";
    if (starts("dem.")) return k != "dem.steps" && k != "dem.output_every";
    return starts("contact.") || starts("pack.");
  };
  std::string text;
  for (const KeyInfo& k : scene_keys())
    if (shapes_bed(k.key))
      // dem.skin at its default whatever the scene's: the cache's beds are packed with it
      // (pack_cache_skin), so one cache serves every skin and keeps its name
      text +=
          k.key + " = " +
          (k.key == "dem.skin" ? k.default_value : format_value(scene.entries.at(k.key).value)) +
          "\n";
  // sizes and species only when the scene has them (the name of a one-size, one-species bed's
  // cache is the one it had before these keys existed)
  for (const KeyInfo& k : resolved_keys(scene)) {
    const bool sizes = k.key.rfind("bed.size_distribution.", 0) == 0;
    const bool species = k.key.rfind("bed.species.", 0) == 0 && sphere_template_key(k.key) != "";
    if ((sizes && has_size_distribution(scene)) || species)
      text += k.key + " = " + format_value(scene.entries.at(k.key).value) + "\n";
  }
  return text;
}

double pack_cache_skin() {
  for (const KeyInfo& k : scene_keys())
    if (k.key == "dem.skin") return std::stod(k.default_value);
  throw std::logic_error("the schema has no dem.skin");
}

std::string pack_cache_path(const Scene& scene, std::size_t particles) {
  const std::string cache = std::get<std::string>(scene.entries.at("bed.pack_cache").value);
  if (cache.empty()) return "";
  const std::uint64_t h = fnv1a(pack_cache_key_text(scene));
  const std::string stem =
      cache.size() > 5 && cache.ends_with(".fbed") ? cache.substr(0, cache.size() - 5) : cache;
  char tag[64];
  std::snprintf(tag, sizeof tag, "_N%zu_%016llx.fbed", particles,
                static_cast<unsigned long long>(h));
  return stem + tag;
}

}  // namespace fictio::io
