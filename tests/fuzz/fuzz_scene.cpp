// libFuzzer target: the scene reader (io/scene.hpp load_scene, then the DEM and coupled parts of
// a scene, io/dem/dem_scene.hpp and io/coupled_scene.hpp), as `fictio check` reads a scene.
// Input: TOML text, optionally followed by a line "%%set" and one `--set` override
// (key=value) per line. Bad input must throw io::SceneError (exit status 2 in `fictio`); any
// other exception escapes and libFuzzer reports it, as it reports a crash or a sanitizer error.
// Built with -DFICTIO_FUZZ=ON (tools/fuzz.sh).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/coupled_scene.hpp"
#include "io/dem/dem_scene.hpp"
#include "io/scene.hpp"

namespace {
const std::string& scene_path() {  // one file per process (fuzz jobs run side by side)
  static const std::string p = (std::filesystem::temp_directory_path() /
                                ("fictio_fuzz_scene_" + std::to_string(::getpid()) + ".toml"))
                                   .string();
  return p;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in(reinterpret_cast<const char*>(data), size);
  const std::string marker = "\n%%set\n";
  const std::size_t cut = in.find(marker);
  std::vector<std::string> sets;
  if (cut != std::string::npos) {
    std::size_t at = cut + marker.size();
    while (at <= in.size() && sets.size() < 16) {
      std::size_t end = in.find('\n', at);
      if (end == std::string::npos) end = in.size();
      if (end > at) sets.push_back(in.substr(at, end - at));
      at = end + 1;
    }
  }
  {
    std::ofstream f(scene_path(), std::ios::binary | std::ios::trunc);
    f.write(in.data(), std::streamsize(cut == std::string::npos ? in.size() : cut));
  }
  try {
    const fictio::io::Scene scene = fictio::io::load_scene(scene_path(), sets);
    if (fictio::io::is_coupled_scene(scene))
      (void)fictio::io::coupled_scene(scene);
    else if (fictio::io::is_dem_scene(scene))
      (void)fictio::io::dem_scene(scene);
  } catch (const fictio::io::SceneError&) {
    // a clear error: what the readers must give for bad input
  }
  return 0;
}
