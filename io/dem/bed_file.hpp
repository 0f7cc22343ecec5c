// Packed-bed files (.fbed), written by `fictio pack`, loaded by scenes through bed.file:
//   text header   "fictio-bed 1\n" "particles N\n" "box Lx Ly Lz\n" [key value lines] "data\n"
//   binary body   N records of 5 little-endian doubles: x, y, z [m], radius [m], density [kg/m³]
// The bed is at rest when loaded (velocities zero).
#pragma once
#include <string>
#include <vector>

#include "core/dem/bodies.hpp"

namespace fictio::io {

struct BedFile {
  dem::ParticleStore particles;
  dem::V3 box;
  std::vector<std::pair<std::string, std::string>> info;  // extra header lines
};

// Writes through a temporary file and a rename.
void write_bed_file(const std::string& path, const dem::ParticleStore& particles, const dem::V3& box,
                    const std::vector<std::pair<std::string, std::string>>& info = {});
BedFile read_bed_file(const std::string& path);  // throws std::runtime_error naming the file

}  // namespace fictio::io
