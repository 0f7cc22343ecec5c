#include "io/dem/bed_file.hpp"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace fictio::io {

void write_bed_file(const std::string& path, const dem::ParticleStore& p, const dem::V3& box,
                    const std::vector<std::pair<std::string, std::string>>& info) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write " + path);
    f.precision(17);
    f << "fictio-bed 1\nparticles " << p.size() << "\nbox " << box.x << " " << box.y << " " << box.z << "\n";
    for (const auto& [k, v] : info) f << k << " " << v << "\n";
    f << "data\n";
    std::vector<double> rec(5 * p.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double m = p.mass(i), r = p.radius[i];
      rec[5 * i + 0] = p.position[i].x, rec[5 * i + 1] = p.position[i].y, rec[5 * i + 2] = p.position[i].z;
      rec[5 * i + 3] = r;
      rec[5 * i + 4] = m / (4.0 / 3.0 * M_PI * r * r * r);
    }
    f.write(reinterpret_cast<const char*>(rec.data()), std::streamsize(rec.size() * sizeof(double)));
    if (!f) throw std::runtime_error("cannot write " + path);
  }
  std::filesystem::rename(tmp, path);
}

BedFile read_bed_file(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw std::runtime_error("cannot open packed-bed file " + path);
  BedFile b;
  std::string line;
  if (!std::getline(f, line) || line != "fictio-bed 1") throw std::runtime_error(path + ": not a fictio packed-bed file");
  std::size_t n = 0;
  bool has_n = false;
  while (std::getline(f, line) && line != "data") {
    std::istringstream in(line);
    std::string key;
    in >> key;
    if (key == "particles") in >> n, has_n = true;
    else if (key == "box") in >> b.box.x >> b.box.y >> b.box.z;
    else {
      std::string rest;
      std::getline(in, rest);
      b.info.emplace_back(key, rest.empty() ? rest : rest.substr(1));
    }
  }
  if (!has_n || line != "data") throw std::runtime_error(path + ": header without particles/data");
  std::vector<double> rec(5 * n);
  f.read(reinterpret_cast<char*>(rec.data()), std::streamsize(rec.size() * sizeof(double)));
  if (!f) throw std::runtime_error(path + ": truncated (expected " + std::to_string(n) + " particles)");
  b.particles.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double* r = &rec[5 * i];
    if (!(r[3] > 0.0) || !(r[4] > 0.0) || !std::isfinite(r[0] + r[1] + r[2]))
      throw std::runtime_error(path + ": bad record " + std::to_string(i));
    b.particles.add({r[0], r[1], r[2]}, r[3], r[4]);
  }
  return b;
}

}  // namespace fictio::io
