// Packed-bed files (.fbed), written by `fictio pack` and `fictio import`, loaded by scenes
// through bed.file:
//   text header   "fictio-bed 2\n" "particles N\n" "box Lx Ly Lz\n" ["histories M\n"]
//                 [key value lines] "data\n"
//   binary body   N records of 5 little-endian doubles: x, y, z [m], radius [m], density [kg/m³];
//   species       (version 2) N bytes, one per record in record order: ParticleStore::type
//   histories     (only with a "histories M" line) M records of 20 bytes, little-endian:
//                 uint32 a, uint32 b, 3 float32 ξ [m]: the tangential spring of contact (a, b),
//                 ξ as seen from a. a is a particle's record number (0 … N−1, its
//                 ParticleStore::id once loaded); b a record number, or kSphereTag + s (sphere s
//                 of the scene), or kWallTag + w (wall w). Contacts with ξ = 0 are not written.
// The file ends there: a body shorter or longer than the header says is refused. Version 1
// files ("fictio-bed 1", no species section) load with species 0; other versions are refused.
// Files without the histories line load with zero histories. The bed is at rest when loaded
// (velocities zero).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/dem/bodies.hpp"
#include "core/dem/dem_solver.hpp"
#include "core/dem/renumber.hpp"
#include "io/scene.hpp"

namespace fictio::io {

// A bed file's records as stored (import and export keep every bit of them).
struct BedRecord {
  dem::V3 position;                    // m
  double radius = 0.0, density = 0.0;  // m, kg/m³
  std::uint8_t species = 0;
};
struct BedRecords {
  std::vector<BedRecord> particles;
  dem::V3 box;
  std::vector<std::pair<std::string, std::string>> info;  // extra header lines
  std::vector<dem::ContactHistory> histories;             // particles named by record number
  int version = 2;                                        // as read; written: always 2
};
// Throws std::runtime_error naming the file: cannot open, not a bed file, a version other than
// 1 or 2, a bad header, a body truncated or longer than announced, a bad record or history.
BedRecords read_bed_records(const std::string& path);
// Writes version 2 through a temporary file and a rename (nothing half-written).
void write_bed_records(const std::string& path, const BedRecords& bed);
// What a bed holds, for messages: "N particles, diameter a–b m (mean c), density a–b kg/m3,
// species 0, 1".
std::string describe_bed(const BedRecords& bed);

struct BedFile {
  dem::ParticleStore particles;
  dem::V3 box;
  std::vector<std::pair<std::string, std::string>> info;  // extra header lines
  std::vector<dem::ContactHistory> histories;             // particles named by record number
};

// Writes through a temporary file and a rename. `histories` name particles by
// ParticleStore::id (DemSolver::contact_histories()); records naming an id not in `particles`
// are dropped.
void write_bed_file(const std::string& path, const dem::ParticleStore& particles,
                    const dem::V3& box,
                    const std::vector<std::pair<std::string, std::string>>& info = {},
                    std::vector<dem::ContactHistory> histories = {});
BedFile read_bed_file(const std::string& path);  // read_bed_records into a ParticleStore

// A bed file for a scene, read and checked in one place for every kind of run that loads one
// (frozen gas bed, DEM run, coupled run, the coupled run's pack cache): the file `path`, named
// by scene key `key` ("bed.file" or "bed.pack_cache"), must have been packed in grid.box
// (relative 1e-9), its particles' mean diameter within 1 % of bed.particle_diameter, and with
// `check_density` (DEM and coupled beds: the particles keep the file's mass) every particle's
// density within 1e-6 of bed.particle_density. Throws SceneError naming the key's origin, the
// key, the file, what was expected and what the file holds (describe_bed).
BedFile load_scene_bed(const Scene& scene, const std::string& key, const std::string& path,
                       bool check_density);

// The pack cache of a coupled scene: bed.pack_cache with "_N<particles>_<hash>" in place of
// ".fbed", the hash (64-bit FNV-1a, hex) of pack_cache_key_text(); `particles`: the number
// rained (for the reader of the name). "" when bed.pack_cache is empty.
std::string pack_cache_path(const Scene& scene, std::size_t particles);
// Every resolved key that shapes a rained and packed bed, "key = value" a line, in schema
// order: grid.box, bed.* (but bed.kind, bed.file, bed.pack_cache, bed.particle_fraction and
// bed.nominal_bulk_density), dem.* (but dem.steps, dem.output_every; dem.skin at its default,
// which the cache's beds are packed with: pack_cache_skin), every contact.* (the per-wall ones
// too) and pack.*.
// Gas, sphere, phase and output keys are not in it. Nor is the
// program's commit: a bed is deterministic per binary, but a cache keyed by the commit would be
// packed again after every commit (minutes to hours for the §8.3 bed); the file's header
// records the commit that packed it instead.
std::string pack_cache_key_text(const Scene& scene);
// The skin (× d_p) a bed for the pack cache is packed with: dem.skin's default whatever the
// scene's, so that a cache's name (pack_cache_key_text) says what it holds for every skin.
double pack_cache_skin();

// Renames the particles of history records (core/dem/renumber.hpp).
using dem::kRemoved;
using dem::renumber_histories;

}  // namespace fictio::io
