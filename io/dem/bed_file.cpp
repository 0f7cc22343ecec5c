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

namespace fictio::io {

static_assert(sizeof(dem::ContactHistory) == 20, "history records are 20 bytes on file");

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
  // a temporary name of this process and thread: sweep members that pack the same missing
  // pack cache at once each rename their own complete file (the same bed) into place
  const std::string tmp = path + ".tmp" + std::to_string(::getpid()) + "_" +
                          std::to_string(std::hash<std::thread::id>{}(std::this_thread::get_id()));
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write " + path);
    f.precision(17);
    f << "fictio-bed 1\nparticles " << p.size() << "\nbox " << box.x << " " << box.y << " " << box.z
      << "\n";
    if (!histories.empty()) f << "histories " << histories.size() << "\n";
    for (const auto& [k, v] : info) f << k << " " << v << "\n";
    f << "data\n";
    std::vector<double> rec(5 * p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double m = p.mass(i), r = p.radius[i];
      rec[5 * i + 0] = p.position[i].x, rec[5 * i + 1] = p.position[i].y,
                  rec[5 * i + 2] = p.position[i].z;
      rec[5 * i + 3] = r;
      rec[5 * i + 4] = m / (4.0 / 3.0 * M_PI * r * r * r);
    }
    f.write(reinterpret_cast<const char*>(rec.data()),
            std::streamsize(rec.size() * sizeof(double)));
    f.write(reinterpret_cast<const char*>(histories.data()),
            std::streamsize(histories.size() * sizeof(dem::ContactHistory)));
    if (!f) throw std::runtime_error("cannot write " + path);
  }
  std::filesystem::rename(tmp, path);
}

BedFile read_bed_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open packed-bed file " + path);
  BedFile b;
  std::string line;
  if (!std::getline(f, line) || line != "fictio-bed 1")
    throw std::runtime_error(path + ": not a fictio packed-bed file");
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
  const auto body = f.tellg();  // a count beyond the file is truncated, not allocated
  f.seekg(0, std::ios::end);
  const auto bytes = std::size_t(f.tellg() - body);
  f.seekg(body);
  if (n > bytes / (5 * sizeof(double)))
    throw std::runtime_error(path + ": truncated (expected " + std::to_string(n) + " particles)");
  std::vector<double> rec(5 * n);
  f.read(reinterpret_cast<char*>(rec.data()), std::streamsize(rec.size() * sizeof(double)));
  if (!f)
    throw std::runtime_error(path + ": truncated (expected " + std::to_string(n) + " particles)");
  b.particles.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = &rec[5 * i];
    // a body the DEM can move: finite position, a mass and a moment of inertia that are
    // positive normal numbers (a radius of 1e-120 m has none)
    const double mass = r[4] * 4.0 / 3.0 * M_PI * r[3] * r[3] * r[3];
    if (!(r[3] > 0.0) || !(r[4] > 0.0) || !std::isfinite(r[0] + r[1] + r[2]) ||
        !std::isnormal(mass) || !std::isnormal(0.4 * mass * r[3] * r[3]))
      throw std::runtime_error(path + ": bad record " + std::to_string(i));
    b.particles.add({r[0], r[1], r[2]}, r[3], r[4]);
  }
  const auto here = f.tellg();  // a section longer than the file is truncated, not allocated
  f.seekg(0, std::ios::end);
  const auto left = std::size_t(f.tellg() - here);
  f.seekg(here);
  if (m > left / sizeof(dem::ContactHistory))
    throw std::runtime_error(path + ": truncated (expected " + std::to_string(m) +
                             " contact histories)");
  b.histories.resize(m);
  f.read(reinterpret_cast<char*>(b.histories.data()),
         std::streamsize(m * sizeof(dem::ContactHistory)));
  if (!f)
    throw std::runtime_error(path + ": truncated (expected " + std::to_string(m) +
                             " contact histories)");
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
std::string box_text(const dem::V3& b) {
  char t[96];
  std::snprintf(t, sizeof t, "%f x %f x %f m", b.x, b.y, b.z);
  return t;
}
}  // namespace

BedFile load_scene_bed(const Scene& scene, const std::string& key, const std::string& path,
                       bool check_density) {
  const std::string where = scene.entries.at(key).origin + ": key '" + key + "' = " + path;
  BedFile b;
  try {
    b = read_bed_file(path);
  } catch (const std::exception& e) {
    throw SceneError(where + ": " + e.what());
  }
  const Vec3 box = scene.config.grid.box_m();
  const SceneEntry& box_entry = scene.entries.at("grid.box");
  for (int d = 0; d < 3; ++d)
    if (std::abs(b.box[d] - box[d]) > 1e-9 * box[d])
      throw SceneError(where + ": packed in a box of " + box_text(b.box) +
                       "; grid.box must be the same (grid.box = " + format_value(box_entry.value) +
                       ", " + box_entry.origin + ")");
  const dem::ParticleStore& p = b.particles;
  if (p.size() == 0) throw SceneError(where + ": the bed has no particles");
  const SceneEntry& d_entry = scene.entries.at("bed.particle_diameter");
  const double d_p = std::get<double>(d_entry.value);
  double mean_d = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) mean_d += 2.0 * p.radius[i] / double(p.size());
  if (std::abs(mean_d - d_p) > 0.01 * d_p)
    throw SceneError(where + ": its particles have a mean diameter of " +
                     format_value(SceneValue(mean_d)) + " m; expected bed.particle_diameter = " +
                     format_value(d_entry.value) + " m (" + d_entry.origin + ") within 1 %");
  if (check_density) {
    const SceneEntry& rho_entry = scene.entries.at("bed.particle_density");
    const double rho = std::get<double>(rho_entry.value);
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double r = p.radius[i], rho_i = p.mass(i) / (4.0 / 3.0 * M_PI * r * r * r);
      if (std::abs(rho_i - rho) > 1e-6 * rho)
        throw SceneError(where + ": particle " + std::to_string(i) + " has a density of " +
                         format_value(SceneValue(rho_i)) +
                         " kg/m3; expected bed.particle_density = " +
                         format_value(rho_entry.value) + " kg/m3 (" + rho_entry.origin + ")");
    }
  }
  return b;
}

std::string pack_cache_key_text(const Scene& scene) {
  auto shapes_bed = [](const std::string& k) {
    auto starts = [&](const char* p) { return k.rfind(p, 0) == 0; };
    if (k == "grid.box") return true;
    if (starts("bed."))
      return k != "bed.kind" && k != "bed.file" && k != "bed.pack_cache" &&
             k != "bed.particle_fraction" && k != "bed.nominal_bulk_density";
    if (starts("dem.")) return k != "dem.steps" && k != "dem.output_every";
    return starts("contact.") || starts("pack.");
  };
  std::string text;
  for (const KeyInfo& k : scene_keys())
    if (shapes_bed(k.key))
      text += k.key + " = " + format_value(scene.entries.at(k.key).value) + "\n";
  return text;
}

std::string pack_cache_path(const Scene& scene, std::size_t particles) {
  const std::string cache = std::get<std::string>(scene.entries.at("bed.pack_cache").value);
  if (cache.empty()) return "";
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bit
  for (unsigned char c : pack_cache_key_text(scene)) h = (h ^ c) * 1099511628211ull;
  const std::string stem =
      cache.size() > 5 && cache.ends_with(".fbed") ? cache.substr(0, cache.size() - 5) : cache;
  char tag[64];
  std::snprintf(tag, sizeof tag, "_N%zu_%016llx.fbed", particles,
                static_cast<unsigned long long>(h));
  return stem + tag;
}

}  // namespace fictio::io
