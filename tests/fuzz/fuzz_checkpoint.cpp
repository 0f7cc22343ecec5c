// libFuzzer target: the checkpoint reader (io/checkpoint.hpp parse_checkpoint) on the input's
// bytes, the checksum not verified, so that changed bytes reach every section's checks. Bad
// input must throw CheckpointError (`fictio run --restart` turns it into exit status 2, after
// trying the older checkpoints); any other exception escapes and libFuzzer reports it, as it
// reports a crash, a sanitizer error or an allocation above -malloc_limit_mb. What a restart
// does next with a checkpoint it read is checked too: the neighbour list names bodies that
// exist, its ranges lie inside the particles. Built with -DFICTIO_FUZZ=ON (tools/fuzz.sh).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "io/checkpoint.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    const fictio::io::Checkpoint c = fictio::io::parse_checkpoint(
        std::string_view(reinterpret_cast<const char*>(data), size), "fuzz", false);
    const auto& d = c.state.dem;
    const std::size_t n = d.particles.size();
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t k = d.list.offset[i]; k < d.list.offset[i + 1]; ++k)
        if (k >= d.list.other.size() ||
            (fictio::dem::is_particle(d.list.other[k]) && d.list.other[k] >= n))
          __builtin_trap();
    for (std::uint32_t s : d.list.layer_start)
      if (s > n) __builtin_trap();
  } catch (const fictio::io::CheckpointError&) {
  }
  return 0;
}
