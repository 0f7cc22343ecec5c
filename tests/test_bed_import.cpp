// Beds from elsewhere (issue 12, item 3): import → export → import keeps every bit; a bed
// written by LIGGGHTS 3.8 itself (tests/data) imports from its data file and its dump with the
// same particles at the digits LIGGGHTS printed; bed-file version 2 keeps the species, version
// 1 still loads; bad input names the file, line and column; a bed that does not fit a scene
// says what it holds.
#include <doctest/doctest.h>

#include <bit>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "io/dem/bed_import.hpp"
#include "io/scene.hpp"
#include "tests/relative.hpp"

using namespace fictio;

namespace {

const std::string kData = std::string(FICTIO_SOURCE_DIR) + "/tests/data/liggghts_bed_200.data";
const std::string kDump = std::string(FICTIO_SOURCE_DIR) + "/tests/data/liggghts_bed_200.dump";

std::string tmp(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "fictio_bed_import_tests";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

std::string write(const std::string& name, const std::string& text) {
  const std::string p = tmp(name);
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string slurp(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Records equal to the bit; the first difference in `why`.
bool same_records(const io::BedRecords& a, const io::BedRecords& b, std::string& why) {
  if (a.particles.size() != b.particles.size()) {
    why = "counts " + std::to_string(a.particles.size()) + " vs " +
          std::to_string(b.particles.size());
    return false;
  }
  for (int d = 0; d < 3; ++d)
    if (!same_bits(a.box[d], b.box[d])) return why = "box", false;
  for (std::size_t i = 0; i < a.particles.size(); ++i) {
    const io::BedRecord &p = a.particles[i], &q = b.particles[i];
    const bool same = same_bits(p.position.x, q.position.x) &&
                      same_bits(p.position.y, q.position.y) &&
                      same_bits(p.position.z, q.position.z) && same_bits(p.radius, q.radius) &&
                      same_bits(p.density, q.density) && p.species == q.species;
    if (!same) return why = "record " + std::to_string(i), false;
  }
  return true;
}

std::string import_error(const std::string& path, const io::ImportOptions& o = {}) {
  try {
    io::import_bed(path, o);
  } catch (const io::BedImportError& e) {
    return e.what();
  }
  return "";
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

// The fixture's rows as LIGGGHTS printed them, by id: the text of each number
struct Printed {
  std::map<long, std::vector<std::string>> rows;
  std::size_t announced = 0;
};

Printed printed_data() {  // Atoms: id type diameter density x y z ix iy iz
  std::ifstream f(kData);
  Printed p;
  std::string line;
  while (std::getline(f, line) && line.rfind("Atoms", 0) != 0)
    if (line.find(" atoms") != std::string::npos) p.announced = std::stoul(line);
  std::getline(f, line);  // blank
  while (std::getline(f, line) && !line.empty()) {
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string t; in >> t;) w.push_back(t);
    p.rows[std::stol(w[0])] = w;
  }
  return p;
}

Printed printed_dump() {  // id type x y z radius mass vx vy vz
  std::ifstream f(kDump);
  Printed p;
  std::string line;
  while (std::getline(f, line) && line.rfind("ITEM: ATOMS", 0) != 0)
    if (line == "ITEM: NUMBER OF ATOMS") std::getline(f, line), p.announced = std::stoul(line);
  while (std::getline(f, line) && !line.empty()) {
    std::istringstream in(line);
    std::vector<std::string> w;
    for (std::string t; in >> t;) w.push_back(t);
    p.rows[std::stol(w[0])] = w;
  }
  return p;
}

}  // namespace

TEST_CASE("unit: bed import: import -> export -> import equal to the bit") {
  // awkward doubles: full mantissas, an edge of the box, -0, every species
  io::BedRecords bed;
  bed.box = {0.15, 0.1, 0.6};
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 500; ++k)
    bed.particles.push_back({{u(rng) * bed.box.x, u(rng) * bed.box.y, u(rng) * bed.box.z},
                             1e-4 + u(rng) * 2e-3,
                             500.0 + u(rng) * 8000.0,
                             std::uint8_t(k % 256)});
  bed.particles[0].position = {-0.0, bed.box.y, 0.0};
  bed.particles[1].radius = std::nextafter(1.15e-3, 1.0);  // one ulp above a round number
  const std::string csv1 = tmp("rt1.csv"), csv2 = tmp("rt2.csv"), fbed = tmp("rt.fbed");
  io::export_bed_csv(bed, csv1);
  io::ImportOptions o;
  o.box = bed.box;
  io::ImportResult a = io::import_bed(csv1, o);
  CHECK(a.format == io::ImportFormat::Csv);
  std::string why;
  CHECK_MESSAGE(same_records(bed, a.bed, why), why);
  // through a .fbed and back: the file keeps every bit and the species
  io::write_bed_records(fbed, a.bed);
  const io::BedRecords back = io::read_bed_records(fbed);
  CHECK(back.version == 2);
  CHECK_MESSAGE(same_records(bed, back, why), why);
  io::export_bed_csv(back, csv2);
  CHECK(slurp(csv1) == slurp(csv2));
  CHECK_MESSAGE(same_records(bed, io::import_bed(csv2, o).bed, why), why);

  // the LIGGGHTS bed: data file → .fbed → CSV → .fbed, equal to the bit
  const io::ImportResult lig = io::import_bed(kData, {});
  io::write_bed_records(fbed, lig.bed);
  io::export_bed_csv(io::read_bed_records(fbed), csv1);
  o.box = lig.bed.box;
  const io::ImportResult again = io::import_bed(csv1, o);
  CHECK_MESSAGE(same_records(lig.bed, again.bed, why), why);
  io::write_bed_records(fbed, again.bed);
  io::export_bed_csv(io::read_bed_records(fbed), csv2);
  CHECK(slurp(csv1) == slurp(csv2));
}

TEST_CASE("unit: bed import of a bed written by LIGGGHTS 3.8: data file and dump agree") {
  const Printed data = printed_data(), dump = printed_dump();
  REQUIRE(data.rows.size() == data.announced);
  REQUIRE(dump.rows.size() == dump.announced);
  const io::ImportResult a = io::import_bed(kData, {});
  io::ImportOptions o;
  o.density = 2500.0;  // the dump's mass has 6 digits
  const io::ImportResult b = io::import_bed(kDump, o);
  CHECK(a.format == io::ImportFormat::LiggghtsData);
  CHECK(b.format == io::ImportFormat::LiggghtsDump);
  REQUIRE(a.bed.particles.size() == data.announced);
  REQUIRE(b.bed.particles.size() == data.announced);
  MESSAGE(a.bed.particles.size() << " particles; " << io::describe_bed(a.bed));
  CHECK(a.bed.box.x == 0.15);
  CHECK(a.bed.box.z == 0.6);
  CHECK(b.bed.box.x == 0.15);
  // in id order, each coordinate the double of the digits printed; the dump's digits are the
  // data file's value printed with %g (LIGGGHTS's dump format)
  std::size_t i = 0, digits_equal = 0;
  for (const auto& [id, dw] : data.rows) {
    const std::vector<std::string>& pw = dump.rows.at(id);
    const io::BedRecord &p = a.bed.particles[i], &q = b.bed.particles[i];
    for (int d = 0; d < 3; ++d) {
      CHECK(same_bits(p.position[d], std::strtod(dw[4 + d].c_str(), nullptr)));
      CHECK(same_bits(q.position[d], std::strtod(pw[2 + d].c_str(), nullptr)));
      char g[32];
      std::snprintf(g, sizeof g, "%g", p.position[d]);
      digits_equal += pw[2 + d] == g;
    }
    CHECK(same_bits(2 * p.radius, std::strtod(dw[2].c_str(), nullptr)));
    CHECK(same_bits(q.radius, std::strtod(pw[5].c_str(), nullptr)));
    CHECK(p.density == std::strtod(dw[3].c_str(), nullptr));
    CHECK(int(p.species) == std::stoi(dw[1]) - 1);
    CHECK(p.species == q.species);
    ++i;
  }
  CHECK(digits_equal == 3 * data.rows.size());
  // the dump's densities from its 6-digit mass: near 2500, not exact (hence --density above)
  const io::ImportResult m = io::import_bed(kDump, {});
  CHECK(m.bed.particles[0].density == doctest::Approx(2500.0).epsilon(1e-5));
  CHECK(has(m.notes.at(0), "mass"));
}

TEST_CASE("unit: bed file version 2 keeps the species; version 1 loads; bad files refused") {
  io::BedRecords bed;
  bed.box = {0.1, 0.1, 0.2};
  bed.particles = {{{0.01, 0.02, 0.03}, 1e-3, 2500.0, 0}, {{0.04, 0.05, 0.06}, 2e-3, 1500.0, 7}};
  const std::string path = tmp("v2.fbed");
  io::write_bed_records(path, bed);
  const std::string text = slurp(path);
  CHECK(text.rfind("fictio-bed 2\n", 0) == 0);
  CHECK(text.size() == text.find("data\n") + 5 + 2 * (5 * sizeof(double) + 1));
  const io::BedFile loaded = io::read_bed_file(path);
  REQUIRE(loaded.particles.size() == 2);
  CHECK(loaded.particles.type[1] == 7);
  CHECK(io::describe_bed(bed) ==
        "2 particles, diameter 0.002-0.004 m (mean 0.003), density 1500-2500 kg/m3, species 0, 7");
  // version 1: the same records without the species section
  std::string v1 = text;
  v1.replace(0, 12, "fictio-bed 1");
  v1.erase(v1.size() - 2);
  const io::BedRecords old = io::read_bed_records(write("v1.fbed", v1));
  CHECK(old.version == 1);
  CHECK(old.particles[1].species == 0);
  CHECK(old.particles[1].density == 1500.0);
  auto error = [](const std::string& name, const std::string& t) {
    try {
      io::read_bed_records(write(name, t));
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string v3 = text;
  v3.replace(0, 12, "fictio-bed 3");
  CHECK(has(error("v3.fbed", v3), "version '3'"));
  CHECK(has(error("short.fbed", text.substr(0, text.size() - 1)), "short.fbed: truncated"));
  CHECK(has(error("long.fbed", text + "x"), "body of"));
  CHECK(has(error("cut.fbed", text.substr(0, text.find("data\n") + 20)), "truncated"));
  std::string v1long = text;
  v1long[11] = '1';  // a version 2 body under a version 1 header
  CHECK(has(error("v1long.fbed", v1long), "body of"));
}

TEST_CASE("unit: bed import: bad input names the file, the line and the column") {
  const std::string data = slurp(kData);
  auto csv = [&](const std::string& name, const std::string& t) {
    io::ImportOptions o;
    o.box = dem::V3{1, 1, 1};
    return import_error(write(name, t), o);
  };
  std::string e = csv("missing.csv", "x,y,diameter\n0.1,0.1,0.01\n");
  CHECK(has(e, "missing.csv:1: missing column z"));
  e = csv("word.csv", "x,y,z,diameter,density\n0.1,0.1,0.1,0.01,2500\n0.1,abc,0.1,0.01,2500\n");
  CHECK(has(e, "word.csv:3: column 2 ('y'): expected a number, got 'abc'"));
  e = csv("nan.csv", "x,y,z,diameter,density\n0.1,0.1,nan,0.01,2500\n");
  CHECK(has(e, "nan.csv:2: column 3 ('z'): expected a finite number"));
  e = csv("neg.csv", "x,y,z,radius,density\n0.1,0.1,0.1,-0.01,2500\n");
  CHECK(has(e, "neg.csv:2: column 4 ('radius'): expected a value > 0"));
  e = csv("out.csv", "x,y,z,diameter,density\n0.1,0.1,0.1,0.01,2500\n0.1,1.5,0.1,0.01,2500\n");
  CHECK(has(e, "out.csv:3: particle at (0.1, 1.5, 0.1) m is outside the box"));
  e = csv("dup.csv",
          "id,x,y,z,diameter,density\n4,0.1,0.1,0.1,0.01,2500\n4,0.2,0.1,0.1,0.01,2500\n");
  CHECK(has(e, "dup.csv:3: id 4 again (also at line 2)"));
  e = csv("short.csv", "x,y,z,diameter,density\n0.1,0.1,0.1,0.01,2500\n0.1,0.1,0.1\n");
  CHECK(has(e, "short.csv:3: expected 5 columns (x y z diameter density), got 3"));
  e = csv("rho.csv", "x,y,z,diameter\n0.1,0.1,0.1,0.01\n");
  CHECK(has(e, "rho.csv:1: no density or mass column"));
  CHECK(has(e, "--density"));
  e = import_error(write("nobox.csv", "x,y,z,diameter,density\n0.1,0.1,0.1,0.01,2500\n"));
  CHECK(has(e, "nobox.csv: a csv file has no box: give --box"));
  // the data file cut short, of another atom style, with a box not from 0
  e = import_error(write("cut.data", data.substr(0, data.find("\n", data.find("Atoms") + 2000))));
  CHECK(has(e, "cut.data:"));
  CHECK(has(e, "truncated: the file ends after"));
  std::string atomic = data;
  atomic.replace(atomic.find("Atoms"), 5, "Atoms # atomic");
  e = import_error(write("atomic.data", atomic));
  CHECK(has(e, "atomic.data:10: Atoms of atom style 'atomic'; expected granular"));
  e = import_error(write("five.data",
                         "LAMMPS data file\n\n1 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
                         "Atoms\n\n1 1 0.5 0.5 0.5\n"));
  CHECK(has(e, "five.data:10: 5 columns; atom style granular has 7"));
  e = import_error(write("shift.data",
                         "LAMMPS data file\n\n2 atoms\n-1 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
                         "Atoms # granular\n\n2 1 0.1 2500 0.5 0.5 0.5\n1 2 0.1 2500 -0.5 0.5 "
                         "0.5 0 0 0\n"));
  CHECK(has(e, "shift.data:11: expected 7 columns"));  // rows of one width
  const io::ImportResult s =
      io::import_bed(write("shift.data",
                           "LAMMPS data file\n\n2 atoms\n-1 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\n"
                           "Atoms # granular\n\n2 1 0.1 2500 0.5 0.5 0.5\n1 2 0.1 2500 -0.5 0.5 "
                           "0.5\n"),
                     {});
  CHECK(s.bed.box.x == 2.0);
  CHECK(s.bed.particles[0].position.x == 0.5);  // id 1 first, shifted by +1
  CHECK(s.bed.particles[0].species == 1);
  CHECK(has(s.notes.at(0), "shifted by (1, 0, 0)"));
  // a dump cut in its rows; a file of no known format
  const std::string dump = slurp(kDump);
  e = import_error(write("cut.dump", dump.substr(0, dump.find('\n', dump.size() / 2) + 1)));
  CHECK(has(e, "cut.dump:"));
  CHECK(has(e, "truncated: the file ends in the snapshot of timestep 4000"));
  e = import_error(write("what.txt", "hello\n"));
  CHECK(has(e, "what.txt: cannot tell the format"));
  CHECK_THROWS_AS(io::import_format("xyz"), io::BedImportError);
}

TEST_CASE("unit: a bed that does not fit the scene says what the file holds") {
  const io::Scene scene =
      io::load_scene(std::string(FICTIO_SOURCE_DIR) + "/cases/dem_small_bed.toml",
                     {"grid.box=[0.15, 0.15, 0.6]", "grid.cell_size=0.005"});
  io::ImportOptions o;
  const std::string path = tmp("lig.fbed");
  io::write_bed_records(path, io::import_bed(kDump, o).bed);  // densities from the 6-digit mass
  std::string e;
  try {
    io::load_scene_bed(scene, "bed.file", path, true);
  } catch (const io::SceneError& x) {
    e = x.what();
  }
  CHECK(has(e, "expected bed.particle_density = 2500"));
  CHECK(has(e, "the file holds 200 particles, diameter 0.0023 m"));
  o.density = 2500.0;
  io::write_bed_records(path, io::import_bed(kDump, o).bed);
  CHECK(io::load_scene_bed(scene, "bed.file", path, true).particles.size() == 200);
}

TEST_CASE("unit: bed import --units cgs: cm, g/cm3 and g to SI; an unlikely density warned about") {
  const std::string data = write("cgs.data",
                                 "LAMMPS data file\n\n1 atoms\n0 15 xlo xhi\n0 15 ylo yhi\n"
                                 "0 60 zlo zhi\n\nAtoms # granular\n\n1 1 0.23 2.5 1 2 3\n");
  io::ImportOptions o;
  const io::ImportResult si = io::import_bed(data, o);  // read as SI: 2.5 kg/m3 is unlikely
  CHECK(si.bed.particles[0].density == 2.5);
  CHECK(has(si.notes.back(), "warning: densities of 2.5 to 2.5 kg/m3"));
  o.cgs = true;
  const io::ImportResult cgs = io::import_bed(data, o);
  const io::BedRecord& p = cgs.bed.particles[0];
  CHECK(cgs.bed.box.x == doctest::Approx(0.15).epsilon(1e-15));
  CHECK(cgs.bed.box.z == doctest::Approx(0.6).epsilon(1e-15));
  CHECK(p.radius == doctest::Approx(1.15e-3).epsilon(1e-15));
  CHECK(p.density == doctest::Approx(2500.0).epsilon(1e-15));
  CHECK(p.position.z == doctest::Approx(0.03).epsilon(1e-15));
  for (const std::string& n : cgs.notes) CHECK(!has(n, "warning"));
  // a mass column in g
  const std::string csv = write("cgs.csv", "x,y,z,radius,mass\n1,2,3,0.5,0.5236\n");
  o.box = dem::V3{10, 10, 10};
  const double rho = io::import_bed(csv, o).bed.particles[0].density;
  CHECK(rho ==
        fictio::test::relative(0.5236e-3 / (4.0 / 3.0 * M_PI * 0.005 * 0.005 * 0.005), 1e-12));
  // a diameter wider than the box: another unit
  o.cgs = false;
  o.box = dem::V3{5, 5, 5};
  CHECK(has(import_error(write("wide.csv", "x,y,z,radius,density\n1,2,3,3,2500\n"), o),
            "wide.csv:2: particle: diameter 6 m larger than the box"));
}
