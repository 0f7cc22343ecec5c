#include "app/resources.hpp"

#include <algorithm>
#include <system_error>

namespace fictio::app {

namespace fs = std::filesystem;

fs::path executable_path() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path() : p;
}

namespace {
// true when `p` lies inside `dir` (both made canonical; false if either does not exist)
bool inside(const fs::path& p, const fs::path& dir) {
  std::error_code ec1, ec2;
  const fs::path a = fs::canonical(p, ec1), b = fs::canonical(dir, ec2);
  if (ec1 || ec2) return false;
  const auto [end, _] = std::mismatch(b.begin(), b.end(), a.begin(), a.end());
  return end == b.end();
}
}  // namespace

fs::path find_data_file(const std::string& relative, std::string* searched) {
  const fs::path exe = executable_path();
  std::string looked;
  if (!exe.empty()) {
    // installed: <prefix>/bin/fictio → <prefix>/share/fictio (FICTIO_DATA_FROM_BIN, CMakeLists.txt)
    const fs::path installed =
        (exe.parent_path() / FICTIO_DATA_FROM_BIN / relative).lexically_normal();
    if (fs::is_regular_file(installed)) return installed;
    looked = installed.string();
    // run from the build tree: the source tree it was built from
    if (inside(exe, FICTIO_BINARY_DIR)) {
      const fs::path source = fs::path(FICTIO_SOURCE_DIR) / relative;
      if (fs::is_regular_file(source)) return source;
      looked += ", " + source.string();
    }
  } else {
    looked = "(/proc/self/exe unreadable)";
  }
  if (searched) *searched = looked;
  return {};
}

}  // namespace fictio::app
