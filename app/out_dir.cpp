#include "app/out_dir.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <regex>
#include <system_error>
#include <vector>

#include "io/scene.hpp"

namespace fictio::app {

namespace {
namespace fs = std::filesystem;

// The names a run writes into its folder (app/run.cpp, app/coupled_run.cpp,
// app/dem/dem_commands.cpp).
bool is_run_file(const std::string& name) {
  static const std::regex run_files(
      "summary\\.json|run\\.log|history\\.csv|[a-z_]+\\.pvd|packed_bed\\.fbed|"
      "(fields|void_iso|particles|spheres)_[A-Za-z0-9_]+\\.(vti|vtp)|"
      "trajectory_sphere[0-9]+\\.(csv|vtp)|.*\\.tmp(\\.vt[ip])?");
  return std::regex_match(name, run_files);
}
bool is_sweep_file(const std::string& name) {
  static const std::regex sweep_files(
      "members\\.toml|sweep\\.csv|series\\.csv|series_[a-z_0-9]+\\.png|.*\\.tmp");
  return std::regex_match(name, sweep_files);
}
bool is_member_dir(const fs::directory_entry& e) {
  static const std::regex member("member_[0-9]+");
  return e.is_directory() && std::regex_match(e.path().filename().string(), member);
}

// What in dir says a run (or a sweep) was there; "" when nothing.
std::string previous_run(const fs::path& dir, OutKind kind) {
  static const std::regex marks("summary\\.json|run\\.log");  // (a regex: not a key literal)
  std::vector<std::string> found;
  bool members = false;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, marks) || (kind == OutKind::Sweep && name == "members.toml"))
      found.push_back(name);
    members = members || (kind == OutKind::Sweep && is_member_dir(e));
  }
  std::sort(found.begin(), found.end(), [](const std::string& a, const std::string& b) {
    return a.size() > b.size() || (a.size() == b.size() && a < b);  // summary.json first
  });
  if (members) found.push_back("member folders");
  std::string text;
  for (const auto& f : found) text += (text.empty() ? "" : ", ") + f;
  return text;
}
}  // namespace

void check_out_dir(const std::string& dir, bool overwrite, OutKind kind, const std::string& flag) {
  const fs::path p = fs::absolute(dir).lexically_normal();
  // the nearest part of the path that exists must be a folder we may write into
  fs::path existing = p;
  std::error_code ec;
  while (!fs::exists(existing, ec) && existing.has_parent_path() &&
         existing != existing.parent_path())
    existing = existing.parent_path();
  if (!fs::is_directory(existing, ec))
    throw io::SceneError(flag + " " + dir + ": cannot make the output folder: " +
                         existing.string() + " is not a folder");
  if (::access(existing.c_str(), W_OK | X_OK) != 0)
    throw io::SceneError(flag + " " + dir + ": cannot write into " + existing.string() + " (" +
                         std::strerror(errno) + "); expected a writable output folder");
  if (existing != p || overwrite) return;
  const std::string found = previous_run(p, kind);
  if (!found.empty())
    throw io::SceneError(
        flag + " " + dir + ": the folder already holds " +
        (kind == OutKind::Sweep ? "a sweep" : "a run") + " (" + found +
        "); give --overwrite to replace it (its files are removed first) or another " + flag +
        " (there is no --restart yet: continuing a run needs the checkpoints of issue 11)");
}

void prepare_out_dir(const std::string& dir, bool overwrite, OutKind kind) {
  fs::create_directories(dir);
  if (!overwrite) return;
  std::vector<fs::path> doomed;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string name = e.path().filename().string();
    if (e.is_regular_file() &&
        (is_run_file(name) || (kind == OutKind::Sweep && is_sweep_file(name))))
      doomed.push_back(e.path());
    else if (kind == OutKind::Sweep && is_member_dir(e))
      doomed.push_back(e.path());
  }
  for (const auto& f : doomed) fs::remove_all(f);
}

}  // namespace fictio::app
