// Inputs that tests/fuzz (tools/fuzz.sh) found or that its findings pointed at, kept as unit
// tests: bad input must give the reader's clear error, never a crash, a huge allocation or a
// body the DEM cannot move (docs/stability.md, fuzzing).
#include <doctest/doctest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "io/dem/bed_file.hpp"

namespace {
// A packed-bed file: `header` (up to "data\n") and `records` (x, y, z, radius, density each)
std::string bed(const std::string& name, const std::string& header,
                const std::vector<double>& records) {
  const auto path = std::filesystem::temp_directory_path() / ("fictio_fuzzreg_" + name + ".fbed");
  std::ofstream f(path, std::ios::binary);
  f << header;
  f.write(reinterpret_cast<const char*>(records.data()),
          std::streamsize(records.size() * sizeof(double)));
  return path.string();
}

std::string error_of(const std::string& path) {
  try {
    (void)fictio::io::read_bed_file(path);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST_CASE("unit: fuzz: a bed file's particle count beyond its size is truncated, not allocated") {
  const std::vector<double> one{0.01, 0.01, 0.01, 0.00115, 2500.0};
  // 10^15 particles: 40 PB to allocate before the fix (std::bad_alloc, exit 1, not 2)
  const std::string big =
      bed("big", "fictio-bed 1\nparticles 1000000000000000\nbox 0.035 0.035 0.12\ndata\n", one);
  CHECK(error_of(big).find("truncated (expected 1000000000000000 particles)") != std::string::npos);
  // 5 n wraps around to 4 doubles: before the fix the records were read past the buffer
  const std::string wrap =
      bed("wrap", "fictio-bed 1\nparticles 3689348814741910324\nbox 0.035 0.035 0.12\ndata\n", one);
  CHECK(error_of(wrap).find("truncated") != std::string::npos);
}

TEST_CASE("unit: fuzz: a bed file's particle without a usable mass is a bad record") {
  // found by fuzz_bed_file (crash-f84688e5, its record 2): radius 1.36e-312 m and density
  // 4.3e-117 kg/m3, both > 0, mass 0 (underflow): the DEM gets 1/m = inf
  const std::string header = "fictio-bed 1\nparticles 1\nbox 0.035 0.035 0.12\ndata\n";
  CHECK(error_of(bed("tiny", header,
                     {0.011, 0.012, 0.0033, 1.36014837411e-312, 4.297027988716984e-117})) ==
        std::filesystem::temp_directory_path().string() +
            "/fictio_fuzzreg_tiny.fbed: bad record 0");
  CHECK(error_of(bed("heavy", header, {0.01, 0.01, 0.01, 0.00115, 1e308})).find("bad record 0") !=
        std::string::npos);  // mass inf
  CHECK(error_of(bed("fine", header, {0.01, 0.01, 0.01, 0.00115, 2500.0})).empty());
}
