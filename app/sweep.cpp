// `fictio sweep`: the Cartesian product of --vary values, members run concurrently within
// the thread budget (each in its own task_arena), one folder per member, sweep.csv.
#include <tbb/task_arena.h>

#include <atomic>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/commands.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::app {

namespace {

struct Axis {
  std::string key;
  std::vector<std::string> values;
};

Axis parse_vary(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == text.size())
    throw io::SceneError("--vary " + text + ": expected key=v1,v2,...");
  Axis a{text.substr(0, eq), {}};
  std::stringstream ss(text.substr(eq + 1));
  std::string v;
  while (std::getline(ss, v, ','))
    if (!v.empty()) a.values.push_back(v);
  if (a.values.empty()) throw io::SceneError("--vary " + text + ": no values");
  return a;
}

struct Member {
  std::vector<std::string> values;  // one per axis
  int repeat = 0;
  io::Scene scene;
  std::string dir;
  RunResult result;
  int threads = 1;
};

std::string csv_escape(const std::string& s) {
  return s.find(',') == std::string::npos ? s : "\"" + s + "\"";
}

}  // namespace

int run_sweep(const SweepOptions& o) {
  std::vector<Axis> axes;
  for (const auto& v : o.varies) axes.push_back(parse_vary(v));

  // every member is validated before anything is written
  std::vector<Member> members;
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
      members.push_back(Member{values, r, scene, o.out_dir + "/" + name, {}, 1});
    }
    std::size_t a = 0;
    for (; a < axes.size(); ++a) {
      if (++idx[a] < axes[a].values.size()) break;
      idx[a] = 0;
    }
    if (a == axes.size()) break;
  }

  const int jobs = std::max(1, std::min<int>(o.jobs > 0 ? o.jobs : o.threads, int(members.size())));
  const int per_member = std::max(1, o.threads / jobs);
  std::filesystem::create_directories(o.out_dir);
  if (!o.quiet)
    std::cerr << "sweep: " << members.size() << " runs, " << jobs << " at a time, " << per_member
              << " thread(s) each\n";

  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex print;
  std::vector<std::thread> workers;
  for (int w = 0; w < jobs; ++w)
    workers.emplace_back([&] {
      for (std::size_t m; (m = next++) < members.size();) {
        Member& mem = members[m];
        mem.threads = per_member;
        mem.result = run_scene(mem.scene, RunOptions{mem.dir, per_member, true});
        std::lock_guard<std::mutex> lock(print);
        if (!o.quiet) {
          std::cerr << "[" << ++done << "/" << members.size() << "] " << mem.dir;
          for (std::size_t a = 0; a < axes.size(); ++a) std::cerr << " " << axes[a].key << "=" << mem.values[a];
          std::cerr << (mem.result.converged ? " converged" : " NOT converged") << " in "
                    << mem.result.steps << " steps, " << mem.result.wall_time_s << " s\n";
        }
      }
    });
  for (auto& t : workers) t.join();

  std::ostringstream csv;
  csv.precision(10);
  csv << "member,repeat";
  for (const auto& a : axes) csv << "," << a.key;
  csv << ",cells,steps,converged,fluid_force_x_N,fluid_force_y_N,fluid_force_z_N,"
         "max_uz_inside_over_u0,bed_dpdz_Pa_per_m,continuity_residual,wall_time_s,threads\n";
  int failures = 0;
  for (const auto& m : members) {
    csv << std::filesystem::path(m.dir).filename().string() << "," << m.repeat;
    for (const auto& v : m.values) csv << "," << csv_escape(v);
    const RunResult& r = m.result;
    const SphereResult s = r.spheres.empty() ? SphereResult{} : r.spheres[0];
    csv << "," << m.scene.config.grid.cell_count() << "," << r.steps << "," << (r.converged ? 1 : 0) << ","
        << s.fluid_force_N[0] << "," << s.fluid_force_N[1] << "," << s.fluid_force_N[2] << ","
        << s.max_uz_inside_over_u0 << "," << r.bed_dpdz_Pa_m << "," << r.continuity_residual << ","
        << r.wall_time_s << "," << m.threads << "\n";
    failures += !r.trouble.empty();
  }
  io::write_file_atomically(o.out_dir + "/sweep.csv", csv.str());
  if (!o.quiet) std::cerr << "sweep.csv: " << o.out_dir << "/sweep.csv\n";
  return failures ? 3 : 0;
}

}  // namespace fictio::app
