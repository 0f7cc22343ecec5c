// Beds from other codes into packed-bed records (io/dem/bed_file.hpp), and back out as CSV.
//   liggghts-data  LIGGGHTS / LAMMPS `write_data`, atom style granular (= sphere): the header's
//                  "N atoms" and "xlo xhi" ... lines, then "Atoms [# granular]" rows
//                  "id type diameter density x y z [ix iy iz]" (image flags ignored)
//   liggghts-dump  a custom dump: "ITEM: ATOMS" names the columns; x y z and radius (or
//                  diameter) needed; id, type, density (or mass) used when present; the last
//                  snapshot of the file is read
//   csv            a header line naming the columns (x, y, z, diameter or radius; density,
//                  species and id optional), then one particle a line; no box: --box
// Particles are ordered by id (LIGGGHTS's atom id; CSV: file order unless an id column);
// species = LIGGGHTS type − 1 (CSV: as written, 0–255). A box that does not start at 0 is
// shifted there (ImportResult::notes says so). Every error names the file, the line and the
// column: missing columns, non-numbers, NaN, radius or density ≤ 0, particles outside the box,
// duplicate ids, fewer rows than announced, another atom style.
#pragma once
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/dem/bed_file.hpp"

namespace fictio::io {

struct BedImportError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class ImportFormat { Guess, LiggghtsData, LiggghtsDump, Csv };
ImportFormat import_format(const std::string& name);  // "liggghts-data" ...; throws
const char* format_name(ImportFormat f);

struct ImportOptions {
  ImportFormat format = ImportFormat::Guess;  // Guess: from the file's first line and name
  std::optional<dem::V3> box;                 // the box's size, replacing the file's [m]
  std::optional<double> density;              // every particle's density [kg/m³]
  bool cgs = false;                           // the file in cm, g/cm³, g (LIGGGHTS units cgs)
};

struct ImportResult {
  BedRecords bed;
  ImportFormat format = ImportFormat::Guess;  // the one read
  std::vector<std::string> notes;             // what was done beyond reading (shift, ...)
};

// Throws BedImportError (file:line: column: what was expected) on bad input.
ImportResult import_bed(const std::string& path, const ImportOptions& options);

// x,y,z,diameter,density,species, one particle a line in record order, %.17g (bit exact back
// through import_bed); written through a temporary file and a rename.
void export_bed_csv(const BedRecords& bed, const std::string& path);

}  // namespace fictio::io
