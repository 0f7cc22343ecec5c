// Packed-bed files (.fbed), written by `fictio pack`, loaded by scenes through bed.file:
//   text header   "fictio-bed 1\n" "particles N\n" "box Lx Ly Lz\n" ["histories M\n"]
//                 [key value lines] "data\n"
//   binary body   N records of 5 little-endian doubles: x, y, z [m], radius [m], density [kg/m³]
//   histories     (only with a "histories M" line) M records of 20 bytes, little-endian:
//                 uint32 a, uint32 b, 3 float32 ξ [m]: the tangential spring of contact (a, b),
//                 ξ as seen from a. a is a particle's record number (0 … N−1, its
//                 ParticleStore::id once loaded); b a record number, or kSphereTag + s (sphere s
//                 of the scene), or kWallTag + w (wall w). Contacts with ξ = 0 are not written.
// Files without the line (older files) load with zero histories; older readers take the line
// for an info line and ignore the section. The bed is at rest when loaded (velocities zero).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/dem/bodies.hpp"
#include "core/dem/dem_solver.hpp"
#include "core/dem/renumber.hpp"

namespace fictio::io {

struct BedFile {
  dem::ParticleStore particles;
  dem::V3 box;
  std::vector<std::pair<std::string, std::string>> info;  // extra header lines
  std::vector<dem::ContactHistory> histories;             // particles named by record number
};

// Writes through a temporary file and a rename. `histories` name particles by
// ParticleStore::id (DemSolver::contact_histories()); records naming an id not in `particles`
// are dropped.
void write_bed_file(const std::string& path, const dem::ParticleStore& particles, const dem::V3& box,
                    const std::vector<std::pair<std::string, std::string>>& info = {},
                    std::vector<dem::ContactHistory> histories = {});
BedFile read_bed_file(const std::string& path);  // throws std::runtime_error naming the file

// Renames the particles of history records (core/dem/renumber.hpp).
using dem::kRemoved;
using dem::renumber_histories;

}  // namespace fictio::io
