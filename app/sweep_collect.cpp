// sweep.csv, series.csv and the plots of a sweep folder (app/sweep.hpp), from each member's
// scene.toml and summary.json: the one way a sweep's tables are made, for a local sweep at its
// end and for `fictio sweep --collect DIR` of a job array's folder.
//
// A member is
//   finished     summary.json without trouble, status "done"
//   trouble      summary.json with trouble: its row is written, as a local sweep writes it, and
//                it is left out of series.csv; not resubmitted (the run is deterministic)
//   stopped      summary.json whose status says it did not end: "interrupted" (SIGINT, or
//                Slurm's SIGTERM 120 s before the time limit) or "error"; resubmitted
//   out of time  no summary.json, slurm.err says DUE TO TIME LIMIT
//   cancelled    no summary.json, slurm.err says CANCELLED
//   failed       no summary.json, but the job left slurm.out / slurm.err
//   missing      no summary.json and no log: not run, still queued, or its folder removed
// Every member but the finished and trouble ones is listed with the line that runs just those.
#include <toml++/toml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "app/coupled_run.hpp"
#include "app/resources.hpp"
#include "app/sweep.hpp"
#include "io/json_read.hpp"
#include "io/series_stats.hpp"
#include "io/vtk_writer.hpp"

namespace fictio::app {

namespace {

namespace fs = std::filesystem;

std::string read_text(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string csv_escape(const std::string& s) {
  return s.find(',') == std::string::npos ? s : "\"" + s + "\"";
}

enum class State { Finished, Trouble, Stopped, OutOfTime, Cancelled, Failed, Missing };

struct Row {  // one member: what members.toml says of it, and its summary.json
  std::string name;
  int index = 0;  // the array task id: NNN of member_NNN
  int repeat = 0;
  long long seed = 0;
  std::vector<std::string> values, overrides;
  std::string scene_hash;
  State state = State::Missing;
  std::string why;  // for the listing
  io::Scene scene;
  io::JsonValue summary;
};

std::vector<std::string> strings(const toml::node* v, const std::string& where) {
  const toml::array* a = v ? v->as_array() : nullptr;
  if (!a) throw io::SceneError(where + ": expected an array of strings");
  std::vector<std::string> out;
  for (const auto& e : *a) {
    const auto s = e.value<std::string>();
    if (!s) throw io::SceneError(where + ": expected an array of strings");
    out.push_back(*s);
  }
  return out;
}

// the last non-empty line of a log that names how the job ended, or its last line
std::string log_verdict(const std::string& log, State& state) {
  std::istringstream in(log);
  std::string line, last, verdict;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    last = line;
    if (line.find("DUE TO TIME LIMIT") != std::string::npos)
      state = State::OutOfTime, verdict = line;
    else if (line.find("CANCELLED") != std::string::npos && state != State::OutOfTime)
      state = State::Cancelled, verdict = line;
  }
  if (state == State::Missing) state = State::Failed;
  return verdict.empty() ? last : verdict;
}

void classify(Row& r, const fs::path& dir) {
  const fs::path m = dir / r.name;
  if (fs::exists(m / "summary.json")) {
    try {
      r.summary = io::parse_json(read_text(m / "summary.json"));
    } catch (const std::exception& e) {
      r.state = State::Failed, r.why = "summary.json unreadable (" + std::string(e.what()) + ")";
      return;
    }
    const io::JsonValue* status = r.summary.find("status");
    const io::JsonValue* trouble = r.summary.find("trouble");
    if (trouble && trouble->kind == io::JsonValue::Kind::String)
      r.state = State::Trouble, r.why = "numerical trouble: " + trouble->text;
    else if (status && status->kind == io::JsonValue::Kind::String && status->text != "done")
      r.state = State::Stopped, r.why = "summary.json status \"" + status->text + "\"";
    else
      r.state = State::Finished;
    return;
  }
  std::string log;
  for (const char* f : {"slurm.out", "slurm.err"})
    if (fs::exists(m / f)) log += read_text(m / f) + "\n";
  if (!fs::exists(m)) {
    r.why = "its folder is gone";
  } else if (fs::exists(m / "slurm.out") || fs::exists(m / "slurm.err")) {
    const std::string line = log_verdict(log, r.state);
    r.why = "no summary.json" + (line.empty() ? std::string() : "; the log ends: " + line);
  } else {
    r.why = "no summary.json and no log: not run yet (or still queued)";
  }
}

const char* state_word(State s) {
  switch (s) {
    case State::Finished:
      return "finished";
    case State::Trouble:
      return "failed";
    case State::Stopped:
      return "stopped";
    case State::OutOfTime:
      return "out of time";
    case State::Cancelled:
      return "cancelled";
    case State::Failed:
      return "failed";
    case State::Missing:
      return "missing";
  }
  return "";
}

double num(const io::JsonValue& j, const char* key) {
  const io::JsonValue* v = j.find(key);
  return v ? v->as_number() : NAN;
}
std::string text(const io::JsonValue& j, const char* key) {
  const io::JsonValue* v = j.find(key);
  return v && v->kind == io::JsonValue::Kind::String ? v->text : std::string();
}
// a number as sweep.csv writes it: integers (steps) without a decimal point
std::string integer(const io::JsonValue& j, const char* key) {
  const double x = num(j, key);
  return std::isfinite(x) ? std::to_string((long long)x) : std::string("nan");
}
const io::JsonValue& first_sphere(const io::JsonValue& j) {
  static const io::JsonValue none;
  const io::JsonValue* s = j.find("spheres");
  return s && s->kind == io::JsonValue::Kind::Array && !s->items.empty() ? s->items[0] : none;
}

// Coupled sweeps: sweep.csv (one row per run) and series.csv (per combination of varied values:
// mean and sample standard deviation of the settled height / H_i; ρ_s/ρ_b with the scene's
// nominal ρ_b and with each run's measured one).
void write_coupled_tables(const fs::path& dir, const std::vector<std::string>& axes,
                          const std::vector<Row>& rows) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "member,repeat,seed";
  for (const auto& a : axes) csv << "," << a;
  csv << ",settled_height_over_Hi,bulk_density_kg_m3,rho_s_over_rho_b,rho_s_over_rho_b_measured,"
         "final_phase,simulated_time_s,gas_steps,wall_time_s,threads,trouble\n";
  struct Group {
    std::vector<double> values, ratio_measured, rho_b;
    std::vector<bool> ok;
    double ratio_nominal = NAN, rho_b_nominal = NAN;
  };
  std::map<std::vector<std::string>, Group> groups;
  std::vector<std::vector<std::string>> order;
  for (const auto& m : rows) {
    const io::JsonValue& j = m.summary;
    const io::JsonValue& sphere = first_sphere(j);
    const double h = num(sphere, "settled_height_over_Hi"), rho_b = num(j, "bulk_density_kg_m3");
    const double rho_s =
        m.scene.config.spheres.empty() ? NAN : m.scene.config.spheres[0].density_kg_m3;
    const double rho_b_nominal =
        std::get<double>(m.scene.entries.at("bed.nominal_bulk_density").value);
    const double measured = num(sphere, "density_over_bulk_density");
    const std::string trouble = text(j, "trouble");
    csv << m.name << "," << m.repeat << "," << m.seed;
    for (const auto& v : m.values) csv << "," << csv_escape(v);
    csv << "," << h << "," << rho_b << "," << rho_s / rho_b_nominal << "," << measured << ","
        << text(j, "final_phase") << "," << num(j, "simulated_time_s") << ","
        << integer(j, "gas_steps") << "," << num(j, "wall_time_s") << "," << integer(j, "threads")
        << "," << csv_escape(trouble) << "\n";
    if (!groups.count(m.values)) order.push_back(m.values);
    auto& g = groups[m.values];
    g.values.push_back(h);
    g.ok.push_back(trouble.empty());
    g.ratio_measured.push_back(measured);  // ρ_b is the loaded bed's: known even after trouble
    g.rho_b.push_back(rho_b);
    g.ratio_nominal = rho_s / rho_b_nominal, g.rho_b_nominal = rho_b_nominal;
  }
  io::write_file_atomically((dir / "sweep.csv").string(), csv.str());
  std::ostringstream series;
  series.precision(6);
  for (const auto& a : axes) series << a << ",";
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
  io::write_file_atomically((dir / "series.csv").string(), series.str());
}

// Gas-only sweeps (fixed sphere): sweep.csv with the headline results of each run.
void write_gas_table(const fs::path& dir, const std::vector<std::string>& axes,
                     const std::vector<Row>& rows) {
  std::ostringstream csv;
  csv.precision(10);
  csv << "member,repeat";
  for (const auto& a : axes) csv << "," << a;
  csv << ",cells,steps,converged,fluid_force_x_N,fluid_force_y_N,fluid_force_z_N,"
         "max_uz_inside_over_u0,bed_dpdz_Pa_per_m,continuity_residual,wall_time_s,threads\n";
  for (const auto& m : rows) {
    const io::JsonValue& j = m.summary;
    const io::JsonValue& sphere = first_sphere(j);
    const io::JsonValue* f = sphere.find("fluid_force_N");
    auto force = [&](std::size_t d) {
      return f && f->kind == io::JsonValue::Kind::Array && d < f->items.size()
                 ? f->items[d].as_number()
                 : 0.0;
    };
    const io::JsonValue* conv = j.find("converged");
    csv << m.name << "," << m.repeat;
    for (const auto& v : m.values) csv << "," << csv_escape(v);
    csv << "," << m.scene.config.grid.cell_count() << "," << integer(j, "steps") << ","
        << (conv && conv->boolean ? 1 : 0) << "," << force(0) << "," << force(1) << "," << force(2)
        << ","
        << (sphere.find("max_uz_inside_over_u0") ? num(sphere, "max_uz_inside_over_u0") : 0.0)
        << "," << num(j, "bed_dpdz_Pa_per_m") << "," << num(j, "continuity_residual") << ","
        << num(j, "wall_time_s") << "," << integer(j, "threads") << "\n";
  }
  io::write_file_atomically((dir / "sweep.csv").string(), csv.str());
}

// plots (Debian's python3-matplotlib); the sweep's results stand without them
void plot(const std::string& dir, bool quiet) {
  std::string searched;
  const std::string script = find_data_file("tools/plot_series.py", &searched).string();
  if (!script.empty() && fs::exists("/usr/bin/python3")) {
    const std::string cmd =
        "/usr/bin/python3 '" + script + "' '" + dir + "'" + (quiet ? " >/dev/null 2>&1" : "");
    if (std::system(cmd.c_str()) != 0 && !quiet)
      std::cerr << "plots not made: " << cmd << " failed\n";
  } else if (!quiet) {
    std::cerr << "plots not made: "
              << (script.empty() ? "tools/plot_series.py not found (looked at " + searched + ")"
                                 : std::string("no /usr/bin/python3"))
              << "; plot later with python3 tools/plot_series.py " << dir << "\n";
  }
}

// A member whose scene.toml is gone gets it back, rebuilt from the scene file and its overrides
// as members.toml records them, when that gives the file that was written (the hash).
std::string restore_scene(const Row& r, const fs::path& dir, const std::string& scene,
                          const std::string& command) {
  const fs::path path = dir / r.name / "scene.toml";
  if (fs::exists(path)) return "";
  const io::Scene s = io::load_scene(scene, r.overrides);
  const std::string text = member_scene_text(s, r.name, dir.string(), command);
  std::ostringstream h;
  h << std::hex << text_hash(text);
  if (h.str() != r.scene_hash)
    return "cannot restore " + path.string() + ": " + scene +
           " no longer resolves to the member's keys";
  fs::create_directories(dir / r.name);
  io::write_file_atomically(path.string(), text);
  return "restored " + path.string();
}

}  // namespace

std::string array_spec(const std::vector<int>& v) {
  std::string out;
  for (std::size_t a = 0; a < v.size();) {
    std::size_t b = a;
    while (b + 1 < v.size() && v[b + 1] == v[b] + 1) ++b;
    if (!out.empty()) out += ",";
    out += std::to_string(v[a]);
    if (b > a) out += "-", out += std::to_string(v[b]);
    a = b + 1;
  }
  return out;
}

int collect_sweep(const std::string& dir_text, bool quiet) {
  const fs::path dir = fs::absolute(dir_text).lexically_normal();
  const fs::path manifest_path = dir / "members.toml";
  if (!fs::is_regular_file(manifest_path))
    throw io::SceneError("--collect " + dir_text + ": no " + manifest_path.string() +
                         " (expected a folder made by fictio sweep or fictio sweep --emit slurm)");
  toml::table manifest;
  try {
    manifest = toml::parse_file(manifest_path.string());
  } catch (const toml::parse_error& e) {
    throw io::SceneError(manifest_path.string() + ":" + std::to_string(e.source().begin.line) +
                         ": " + std::string(e.description()));
  }
  const std::string where = manifest_path.string();
  const std::string scene = manifest["scene"].value_or(std::string()),
                    command = manifest["command"].value_or(std::string());
  const std::vector<std::string> axes = strings(manifest["axes"].node(), where + ": axes");
  const toml::array* list = manifest["member"].as_array();
  if (!list || list->empty()) throw io::SceneError(where + ": no [[member]] entries");
  std::vector<Row> rows;
  for (const auto& node : *list) {
    const toml::table* t = node.as_table();
    Row r;
    if (!t || !(*t)["name"].value<std::string>())
      throw io::SceneError(where + ": a [[member]] without a name");
    r.name = *(*t)["name"].value<std::string>();
    if (r.name.rfind("member_", 0) != 0) throw io::SceneError(where + ": member name " + r.name);
    r.index = std::atoi(r.name.c_str() + 7);
    r.repeat = int((*t)["repeat"].value_or(int64_t(0)));
    r.seed = (*t)["seed"].value_or(int64_t(0));
    r.values = strings((*t)["values"].node(), where + ": " + r.name + ".values");
    r.overrides = strings((*t)["overrides"].node(), where + ": " + r.name + ".overrides");
    r.scene_hash = (*t)["scene_hash"].value_or(std::string());
    if (r.values.size() != axes.size())
      throw io::SceneError(where + ": " + r.name + ": one value per axis expected");
    classify(r, dir);
    rows.push_back(std::move(r));
  }

  std::vector<Row> done;  // finished or trouble: their rows of sweep.csv, in member order
  std::vector<int> rerun;
  std::vector<std::string> notes;
  for (auto& r : rows) {
    if (r.state == State::Finished || r.state == State::Trouble) {
      r.scene = io::load_scene((dir / r.name / "scene.toml").string());
      done.push_back(r);
    } else {
      rerun.push_back(r.index);
      std::string restored;
      try {
        restored = restore_scene(r, dir, scene, command);
      } catch (const io::SceneError& e) {  // the scene file moved or changed: say so, go on
        restored = "cannot restore its scene.toml: " + std::string(e.what());
      }
      if (!restored.empty()) notes.push_back(r.name + ": " + restored);
    }
  }
  const bool coupled = !done.empty() && is_coupled_scene(done[0].scene);
  if (!done.empty()) {
    if (coupled)
      write_coupled_tables(dir, axes, done);
    else
      write_gas_table(dir, axes, done);
    if (!quiet)
      std::cerr << (coupled ? "sweep.csv, series.csv: " : "sweep.csv: ") << dir.string() << "\n";
    if (coupled) plot(dir.string(), quiet);
  }

  int troubled = 0;
  for (const auto& r : rows) troubled += r.state == State::Trouble;
  const std::size_t finished = done.size() - std::size_t(troubled);
  if (finished == rows.size()) return 0;
  // what did not finish: said even with --quiet, it is the command's answer
  std::cout << "collect " << dir.string() << ": " << finished << " of " << rows.size()
            << " members finished\n";
  for (const auto& r : rows)
    if (r.state != State::Finished)
      std::cout << "  " << r.name << "  " << state_word(r.state) << ": " << r.why
                << (r.state == State::Trouble
                        ? " (not resubmitted: it would run into the same trouble)"
                        : "")
                << "\n";
  for (const auto& n : notes) std::cout << "  " << n << "\n";
  if (!rerun.empty()) {
    if (fs::exists(dir / "job.sh")) {
      std::cout << "resubmit just those (each reruns from the start):\n  sbatch --array="
                << array_spec(rerun) << " " << (dir / "job.sh").string() << "\n";
    } else {
      std::cout << "run just those:\n";
      for (int i : rerun) {
        char name[32];
        std::snprintf(name, sizeof name, "member_%03d", i);
        const fs::path m = dir / name;
        std::cout << "  fictio run " << (m / "scene.toml").string() << " --out " << m.string()
                  << " --overwrite\n";  // what a stopped run left there goes
      }
    }
    std::cout << "then collect again:\n  fictio sweep --collect " << dir.string() << "\n";
  }
  return 3;
}

}  // namespace fictio::app
