// `fictio sweep`: the Cartesian product of --vary values, members run concurrently within
// the thread budget (each in its own task_arena), one folder per member, sweep.csv.
#include <tbb/task_arena.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/commands.hpp"
#include "app/coupled_run.hpp"
#include "app/resources.hpp"
#include "io/series_stats.hpp"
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
  CoupledOutcome coupled;
  int threads = 1;
  long long seed = 0;
};

std::string csv_escape(const std::string& s) {
  return s.find(',') == std::string::npos ? s : "\"" + s + "\"";
}

// Coupled sweeps: sweep.csv (one row per run) and series.csv (per combination of varied values:
// mean and sample standard deviation of the settled height / H_i; ρ_s/ρ_b with the scene's
// nominal ρ_b and with each run's measured one), then the plots.
int write_coupled_sweep(const SweepOptions& o, const std::vector<Axis>& axes, const std::vector<Member>& members) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "member,repeat,seed";
  for (const auto& a : axes) csv << "," << a.key;
  csv << ",settled_height_over_Hi,bulk_density_kg_m3,rho_s_over_rho_b,rho_s_over_rho_b_measured,"
         "final_phase,simulated_time_s,gas_steps,wall_time_s,threads,trouble\n";
  struct Group {
    std::vector<double> values, ratio_measured, rho_b;
    std::vector<bool> ok;
    double ratio_nominal = NAN, rho_b_nominal = NAN;
  };
  std::map<std::vector<std::string>, Group> groups;
  std::vector<std::vector<std::string>> order;
  int failures = 0;
  for (const auto& m : members) {
    const CoupledOutcome& r = m.coupled;
    const double h = r.settled_height_over_Hi.empty() ? NAN : r.settled_height_over_Hi[0];
    const double rho_s =
        m.scene.config.spheres.empty() ? NAN : m.scene.config.spheres[0].density_kg_m3;
    const double rho_b_nominal =
        std::get<double>(m.scene.entries.at("bed.nominal_bulk_density").value);
    const double measured = rho_s / r.bulk_density_kg_m3;
    csv << std::filesystem::path(m.dir).filename().string() << "," << m.repeat << "," << m.seed;
    for (const auto& v : m.values) csv << "," << csv_escape(v);
    csv << "," << h << "," << r.bulk_density_kg_m3 << "," << rho_s / rho_b_nominal << ","
        << measured << "," << r.final_phase << "," << r.simulated_time_s << "," << r.gas_steps
        << "," << r.wall_time_s << "," << m.threads << "," << csv_escape(r.trouble) << "\n";
    if (!groups.count(m.values)) order.push_back(m.values);
    auto& g = groups[m.values];
    g.values.push_back(h);
    g.ok.push_back(r.trouble.empty());
    g.ratio_measured.push_back(measured);  // ρ_b is the loaded bed's: known even after trouble
    g.rho_b.push_back(r.bulk_density_kg_m3);
    g.ratio_nominal = rho_s / rho_b_nominal, g.rho_b_nominal = rho_b_nominal;
    failures += !r.trouble.empty();
  }
  io::write_file_atomically(o.out_dir + "/sweep.csv", csv.str());
  std::ostringstream series;
  series.precision(6);
  for (const auto& a : axes) series << a.key << ",";
  series << "rho_s_over_rho_b,runs,settled_height_over_Hi_mean,settled_height_over_Hi_std,"
            "settled_height_over_Hi_min,settled_height_over_Hi_max,rho_s_over_rho_b_measured_mean,"
            "rho_s_over_rho_b_measured_std,bulk_density_kg_m3_mean,nominal_bulk_density_kg_m3\n";
  for (const auto& values : order) {
    const Group& g = groups[values];
    const io::SeriesStats st = io::series_stats(g.values, g.ok);
    const std::vector<bool> all(g.ok.size(), true);
    const io::SeriesStats ratio = io::series_stats(g.ratio_measured, all),
                          rho_b = io::series_stats(g.rho_b, all);
    for (const auto& v : values) series << csv_escape(v) << ",";
    series << g.ratio_nominal << "," << st.runs << "," << st.mean << "," << st.sd << "," << st.min
           << "," << st.max << "," << ratio.mean << "," << ratio.sd << "," << rho_b.mean << ","
           << g.rho_b_nominal << "\n";
  }
  io::write_file_atomically(o.out_dir + "/series.csv", series.str());
  if (!o.quiet) std::cerr << "sweep.csv, series.csv: " << o.out_dir << "\n";
  // plots (Debian's python3-matplotlib); the sweep's results stand without them
  std::string searched;
  const std::string script = find_data_file("tools/plot_series.py", &searched).string();
  if (!script.empty() && std::filesystem::exists("/usr/bin/python3")) {
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + o.out_dir + "'" +
                            (o.quiet ? " >/dev/null 2>&1" : "");
    if (std::system(cmd.c_str()) != 0 && !o.quiet)
      std::cerr << "plots not made: " << cmd << " failed\n";
  } else if (!o.quiet) {
    std::cerr << "plots not made: "
              << (script.empty() ? "tools/plot_series.py not found (looked at " + searched + ")"
                                 : std::string("no /usr/bin/python3"))
              << "; plot later with python3 tools/plot_series.py " << o.out_dir << "\n";
  }
  return failures ? 3 : 0;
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
      Member m{values, r, scene, o.out_dir + "/" + name, {}, {}, 1, 0};
      if (o.repeats > 1 && is_coupled_scene(scene)) {  // repeats differ by the start's perturbation
        auto seeded = sets;
        seeded.push_back("run.seed=" + std::to_string(r + 1));
        m.scene = io::load_scene(o.scene_path, seeded);
        m.seed = r + 1;
      }
      if (is_coupled_scene(m.scene)) check_coupled(m.scene);
      members.push_back(std::move(m));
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
        if (is_coupled_scene(mem.scene)) {
          mem.coupled = run_coupled(mem.scene, RunOptions{mem.dir, per_member, true});
          std::lock_guard<std::mutex> lock(print);
          if (!o.quiet) {
            std::cerr << "[" << ++done << "/" << members.size() << "] " << mem.dir;
            for (std::size_t a = 0; a < axes.size(); ++a) std::cerr << " " << axes[a].key << "=" << mem.values[a];
            std::cerr << " seed " << mem.seed << ": ";
            if (!mem.coupled.trouble.empty()) std::cerr << "TROUBLE " << mem.coupled.trouble;
            else if (!mem.coupled.settled_height_over_Hi.empty())
              std::cerr << "height/H_i " << mem.coupled.settled_height_over_Hi[0];
            std::cerr << " (" << mem.coupled.wall_time_s << " s)\n";
          }
          continue;
        }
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

  if (!members.empty() && is_coupled_scene(members[0].scene)) return write_coupled_sweep(o, axes, members);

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
