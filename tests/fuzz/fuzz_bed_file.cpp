// libFuzzer target: the packed-bed reader (io/dem/bed_file.hpp read_bed_file), on a file holding
// the input. Bad input must throw std::runtime_error naming the file (load_scene_bed turns it
// into a SceneError, exit status 2 in `fictio`); any other exception escapes and libFuzzer
// reports it, as it reports a crash, a sanitizer error or an allocation above -malloc_limit_mb.
// Built with -DFICTIO_FUZZ=ON (tools/fuzz.sh).
#include <unistd.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "io/dem/bed_file.hpp"

namespace {
const std::string& bed_path() {  // one file per process (fuzz jobs run side by side)
  static const std::string p = (std::filesystem::temp_directory_path() /
                                ("fictio_fuzz_bed_" + std::to_string(::getpid()) + ".fbed"))
                                   .string();
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream f(bed_path(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), std::streamsize(size));
  }
  try {
    const fictio::io::BedFile b = fictio::io::read_bed_file(bed_path());
    // what a run does next with a bed it read: every record is a usable particle, every
    // history names one of them
    for (std::size_t i = 0; i < b.particles.size(); ++i)
      if (!(b.particles.radius[i] > 0.0) || !(b.particles.inv_mass[i] > 0.0) ||
          !std::isfinite(b.particles.inv_mass[i]) || !std::isfinite(b.particles.inv_inertia[i]))
        __builtin_trap();
    for (const auto& h : b.histories)
      if (h.a >= b.particles.size()) __builtin_trap();
  } catch (const std::runtime_error&) {
    // a clear error naming the file
  }
  return 0;
}
