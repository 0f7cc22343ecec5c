// `fictio sweep`: the Cartesian product of --vary values. A local sweep runs the members
// concurrently within the thread budget (each in its own task_arena); `--emit slurm` writes
// them as a job array instead (app/sweep_slurm.cpp). Either way the folder is the one of
// app/sweep.hpp, and sweep.csv / series.csv / the plots are made from the members' summary.json
// by the one function collect_sweep (app/sweep_collect.cpp).
#include "app/sweep.hpp"

#include <toml++/toml.h>

#include <atomic>
#include <charconv>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "app/coupled_run.hpp"
#include "app/out_dir.hpp"
#include "app/signals.hpp"
#include "io/json.hpp"
#include "io/plan_scene.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::app {

namespace {

SweepAxis parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw io::SceneError("--vary " + text + ": expected key=v1,v2,...");
  SweepAxis a{text.substr(0, eq), {}};
  std::stringstream ss(text.substr(eq + 1));
  std::string v;
  while (std::getline(ss, v, ','))
    if (!v.empty()) a.values.push_back(v);
  if (a.values.empty()) throw io::SceneError("--vary " + text + ": no values");
  return a;
}

// shortest text that reads back as the same double (TOML accepts inf and nan as written)
std::string round_trip(double x) {
  char b[64];
  const auto r = std::to_chars(b, b + sizeof b, x);
  return std::string(b, r.ptr);
}

std::string toml_value(const io::SceneValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>)
          return x ? "true" : "false";
        else if constexpr (std::is_same_v<T, std::string>)
          return io::json_string(x);                   // a TOML basic string
        else if constexpr (std::is_same_v<T, Vec3>) {  // piece by piece: GCC 12 -Wrestrict
                                                       // (io/json.hpp)
          std::string s = "[";
          for (int d = 0; d < 3; ++d) s += (d ? ", " : "") + round_trip(x[d]);
          return s + "]";
        } else if constexpr (std::is_same_v<T, io::NumberList>) {
          std::string s = "[";
          for (std::size_t m = 0; m < x.size(); ++m) {
            if (m) s += ", ";
            s += round_trip(x[m]);
          }
          return s + "]";
        } else if constexpr (std::is_same_v<T, double>)
          return round_trip(x);
        else
          return std::to_string(x);
      },
      v);
}

// the keys that name files, read against the working folder of the run
bool is_path_key(const std::string& key) { return key == "bed.file" || key == "bed.pack_cache"; }

std::string toml_string_array(const std::vector<std::string>& v) {
  std::string s = "[";
  for (std::size_t m = 0; m < v.size(); ++m) s += (m ? ", " : "") + io::json_string(v[m]);
  return s + "]";
}

}  // namespace

SweepPlan plan_sweep(const SweepOptions& o) {
  SweepPlan plan;
  for (const auto& v : o.varies) plan.axes.push_back(parse_vary(v));
  const auto& axes = plan.axes;
  std::vector<std::size_t> idx(axes.size(), 0);
  int serial = 0;
  while (true) {
    std::vector<std::string> sets = o.sets, values;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      sets.push_back(axes[a].key + "=" + axes[a].values[idx[a]]);
      values.push_back(axes[a].values[idx[a]]);
    }
    io::Scene scene;
    try {
      scene = io::load_scene(o.scene_path, sets);
    } catch (const io::SceneError& e) {
      throw io::SceneError(std::string(e.what()) + " (in --vary)");
    }
    for (int r = 0; r < o.repeats; ++r) {
      char name[32];
      std::snprintf(name, sizeof name, "member_%03d", serial++);
      SweepMember m{name, values, r, 0, scene};
      if (o.repeats > 1 && is_coupled_scene(scene)) {  // repeats differ by the start's perturbation
        auto seeded = sets;
        seeded.push_back("run.seed=" + std::to_string(r + 1));
        m.scene = io::load_scene(o.scene_path, seeded);
        m.seed = r + 1;
      }
      if (is_coupled_scene(m.scene)) check_coupled(m.scene);
      plan.members.push_back(std::move(m));
    }
    std::size_t a = 0;
    for (; a < axes.size(); ++a) {
      if (++idx[a] < axes[a].values.size()) break;
      idx[a] = 0;
    }
    if (a == axes.size()) break;
  }
  plan.coupled = !plan.members.empty() && is_coupled_scene(plan.members[0].scene);
  return plan;
}

std::string resolved_scene_toml(const io::Scene& scene, const std::string& header) {
  // keys grouped by their section, sections in the order the schema first names them (a TOML
  // table may be opened once)
  std::vector<std::string> sections;
  std::map<std::string, std::string> body;
  // keys the member's plan does not use are left out (a coupled run refuses run.dt, say)
  const Plan plan = plan_of(scene);
  std::string left_out;
  for (const auto& k : io::resolved_keys(scene)) {
    if (!io::key_used_by_plan(scene, k.key, plan)) {
      left_out += (left_out.empty() ? "" : ", ") + k.key;
      continue;
    }
    const auto dot = k.key.rfind('.');
    const std::string section = dot == std::string::npos ? "" : k.key.substr(0, dot);
    io::SceneValue v = scene.entries.at(k.key).value;
    if (is_path_key(k.key))
      if (auto* p = std::get_if<std::string>(&v); p && !p->empty())
        *p = std::filesystem::absolute(*p).lexically_normal().string();
    if (!body.count(section)) sections.push_back(section);
    body[section] += k.key.substr(dot + 1) + " = " + toml_value(v) + "\n";
  }
  std::string out = header;
  if (!left_out.empty())
    out += "# not used by this member's " + plan.kind + " plan: " + left_out + "\n";
  for (const auto& s : sections) out += (s.empty() ? "" : "\n[" + s + "]\n") + body[s];
  return out;
}

std::string member_scene_text(const io::Scene& scene, const std::string& name,
                              const std::string& dir, const std::string& command_line) {
  const std::string header =
      "# " + name + " of the sweep in " + dir +
      ", every key resolved: `fictio run scene.toml` runs this member. Made by:\n#   " +
      command_line + "\n";
  return resolved_scene_toml(scene, header);
}

std::vector<std::string> member_overrides(const io::Scene& scene) {
  std::vector<std::string> out;
  for (const auto& k : io::resolved_keys(scene)) {
    const io::SceneEntry& e = scene.entries.at(k.key);
    if (e.origin.rfind("--set", 0) != 0 && !is_path_key(k.key)) continue;
    io::SceneValue v = e.value;
    if (auto* p = std::get_if<std::string>(&v); p && is_path_key(k.key) && !p->empty())
      *p = std::filesystem::absolute(*p).lexically_normal().string();
    out.push_back(k.key + "=" + toml_value(v));
  }
  return out;
}

std::uint64_t text_hash(const std::string& text) {  // FNV-1a, the same in every build
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

void write_sweep_folder(const SweepPlan& plan, const std::string& out_dir, const SweepOptions& o) {
  namespace fs = std::filesystem;
  const std::string dir = fs::absolute(out_dir).lexically_normal().string();
  const std::string base = fs::absolute(o.scene_path).lexically_normal().string();
  std::ostringstream manifest;
  manifest << "# The members of a fictio sweep, read by `fictio sweep --collect`. Made by:\n#   "
           << o.command_line << "\n";
  manifest << "command = " << io::json_string(o.command_line) << "\n";
  manifest << "scene = " << io::json_string(base) << "\n";
  std::vector<std::string> keys;
  for (const auto& a : plan.axes) keys.push_back(a.key);
  manifest << "axes = " << toml_string_array(keys) << "\n";
  for (const auto& m : plan.members) {
    const std::string text = member_scene_text(m.scene, m.name, dir, o.command_line);
    const std::string path = dir + "/" + m.name + "/scene.toml";
    const auto overrides = member_overrides(m.scene);
    fs::create_directories(dir + "/" + m.name);
    io::write_file_atomically(path, text);
    // read back, and rebuilt from the scene file and the overrides as --collect would: both
    // must resolve to the same keys (a failure here is a bug, not bad input)
    if (member_scene_text(io::load_scene(path), m.name, dir, o.command_line) != text ||
        member_scene_text(io::load_scene(base, overrides), m.name, dir, o.command_line) != text)
      throw std::logic_error(path + " does not reproduce the member's resolved keys");
    manifest << "\n[[member]]\nname = \"" << m.name << "\"\nrepeat = " << m.repeat
             << "\nseed = " << m.seed << "\nvalues = " << toml_string_array(m.values)
             << "\noverrides = " << toml_string_array(overrides) << "\nscene_hash = \"" << std::hex
             << text_hash(text) << std::dec << "\"\n";
  }
  io::write_file_atomically(dir + "/members.toml", manifest.str());
}

int run_sweep(const SweepOptions& o) {
  const SweepPlan plan = plan_sweep(o);  // every member is validated before anything is written
  if (!o.emit_dir.empty()) return emit_slurm(o, plan);
  const auto& axes = plan.axes;
  const auto& members = plan.members;
  const int jobs = std::max(1, std::min<int>(o.jobs > 0 ? o.jobs : o.threads, int(members.size())));
  const int per_member = std::max(1, o.threads / jobs);
  prepare_out_dir(o.out_dir, o.overwrite, OutKind::Sweep);  // --overwrite: the old members go
  write_sweep_folder(plan, o.out_dir, o);
  if (!o.quiet)
    std::cerr << "sweep: " << members.size() << " runs, " << jobs << " at a time, " << per_member
              << " thread(s) each\n";

  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex print;
  std::vector<std::thread> workers;
  for (int w = 0; w < jobs; ++w)
    workers.emplace_back([&] {
      for (std::size_t m; stop_signal() == 0 && (m = next++) < members.size();) {
        const SweepMember& mem = members[m];
        const std::string dir = o.out_dir + "/" + mem.name;
        std::ostringstream line;
        for (std::size_t a = 0; a < axes.size(); ++a)
          line << " " << axes[a].key << "=" << mem.values[a];
        if (is_coupled_scene(mem.scene)) {
          RunOptions member{dir, per_member, true};
          member.overwrite = true;  // its folder is new, or cleared by --overwrite
          const CoupledOutcome r = run_coupled(mem.scene, member);
          line << " seed " << mem.seed << ": ";
          if (!r.trouble.empty())
            line << "TROUBLE " << r.trouble;
          else if (!r.settled_height_over_Hi.empty())
            line << "height/H_i " << r.settled_height_over_Hi[0];
          line << " (" << r.wall_time_s << " s)";
        } else {
          RunOptions member{dir, per_member, true};
          member.overwrite = true;
          const RunResult r = run_scene(mem.scene, member);
          line << (r.converged ? " converged" : " NOT converged") << " in " << r.steps << " steps, "
               << r.wall_time_s << " s";
        }
        std::lock_guard<std::mutex> lock(print);
        ++done;
        if (!o.quiet)
          std::cerr << "[" << done << "/" << members.size() << "] " << dir << line.str() << "\n";
      }
    });
  for (auto& t : workers) t.join();
  const int collected = collect_sweep(o.out_dir, o.quiet);
  if (stop_signal() == 0) return collected;
  if (!o.quiet)
    std::cerr << "sweep interrupted by " << stop_signal_name() << ": the members that ran are "
              << "in " << o.out_dir << " (summary.json status \"interrupted\" where one stopped); "
              << "`fictio sweep --collect " << o.out_dir << "` lists them\n";
  return stop_exit_status();
}

}  // namespace fictio::app
