// FNV-1a, 64 bit: the same hash in every build and on every machine (checkpoint checksums, the
// pack cache's key), fed piece by piece.
#pragma once
#include <cstdint>
#include <string_view>

namespace fictio::io {

struct Fnv1a {
  std::uint64_t value = 14695981039346656037ull;
  void add(std::string_view bytes) {
    for (unsigned char c : bytes) value = (value ^ c) * 1099511628211ull;
  }
};

inline std::uint64_t fnv1a(std::string_view bytes) {
  Fnv1a h;
  h.add(bytes);
  return h.value;
}

}  // namespace fictio::io
