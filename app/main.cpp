// fictio: command line. Parses flags (CLI11), loads the scene, hands over to app/commands.
#include <tbb/global_control.h>
#include <tbb/info.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "app/bed_commands.hpp"
#include "app/commands.hpp"
#include "app/coupled_run.hpp"
#include "app/dem/dem_commands.hpp"
#include "app/out_dir.hpp"
#include "app/signals.hpp"
#include "app/sweep.hpp"
#include "io/coupled_scene.hpp"
#include "io/program.hpp"
#include "io/summary.hpp"
#include "io/vtk_writer.hpp"

using namespace fictio;

int main(int argc, char** argv) {
  io::record_command_line(argc, argv);  // summary.json "command"
  CLI::App cli{"fictio: DEM-CFD with the fictitious particle method"};
  cli.require_subcommand(1);
  cli.set_version_flag("--version", io::version_line(), "print name, version and git commit");
  const int hw = int(tbb::info::default_concurrency());

  std::string scene_path, out_dir;
  std::vector<std::string> sets, varies;
  int threads = hw, repeats = 1, jobs = 0;
  bool quiet = false, overwrite = false;
  const char* overwrite_help =
      "the output folder may hold a run: remove the files runs write there, then run";
  auto threads_check = CLI::Range(1, 1024);

  auto* run = cli.add_subcommand("run", "run a scene");
  run->add_option("scene", scene_path, "scene file (TOML)")->required();
  run->add_option("--set", sets, "override a scene key: key=value (repeatable)")
      ->allow_extra_args(false);
  run->add_option("--threads", threads, "worker threads")->check(threads_check);
  run->add_option("--out", out_dir, "output folder (default runs/<scene name>)");
  run->add_flag("--quiet", quiet, "no progress output");
  run->add_flag("--overwrite", overwrite, overwrite_help);
  std::string restart_dir;
  run->add_option("--restart", restart_dir,
                  "continue the coupled run in DIR (its output folder) from its newest "
                  "checkpoint, with the same scene and --set options");
  std::string schedule = "graph", trace_path;
  run->add_option(
         "--schedule", schedule,
         "graph: the plan's stages as a tbb::flow::graph (side by side where independent); "
         "serial: one after another (the same results, bit for bit)")
      ->check(CLI::IsMember({"graph", "serial"}));
  run->add_option(
      "--trace", trace_path,
      "write each stage's start and end per step as Chrome trace-event JSON (Perfetto)");

  std::string dot_path;
  auto* check = cli.add_subcommand(
      "check", "validate a scene; print its resolved parameters, time steps and plan");
  check->add_option("scene", scene_path, "scene file (TOML)")->required();
  check->add_option("--set", sets, "override a scene key: key=value (repeatable)")
      ->allow_extra_args(false);
  check->add_option("--dot", dot_path,
                    "also write the plan (its stages and their edges) as Graphviz to this file "
                    "(dot -Tsvg FILE > plan.svg)");

  auto* sweep = cli.add_subcommand(
      "sweep", "run the Cartesian product of varied keys (here, or as a Slurm job array)");
  std::vector<std::string> emit;
  std::string collect_dir;
  app::SlurmOptions slurm;
  sweep->add_option("scene", scene_path, "scene file (TOML); not with --collect");
  sweep->add_option("--vary", varies, "key=v1,v2,... (repeatable; required but with --collect)")
      ->allow_extra_args(false);
  sweep->add_option("--set", sets, "override a scene key for every member (repeatable)")
      ->allow_extra_args(false);
  sweep->add_option("--repeats", repeats, "runs per member")->check(CLI::Range(1, 1000));
  sweep->add_option("--threads", threads, "thread budget shared by the members")
      ->check(threads_check);
  sweep->add_option("--jobs", jobs, "members run at once (default: one per thread)")
      ->check(CLI::Range(0, 1024));
  sweep->add_option("--out", out_dir, "output folder (default runs/<scene name>_sweep)");
  sweep->add_flag("--quiet", quiet, "no progress output");
  sweep->add_flag("--overwrite", overwrite,
                  "the output folder may hold a sweep: remove its members and tables, then run");
  sweep
      ->add_option("--emit", emit,
                   "slurm DIR: write the members and a job array DIR/job.sh, run nothing")
      ->expected(2)
      ->allow_extra_args(false);
  sweep->add_option("--collect", collect_dir,
                    "DIR: sweep.csv, series.csv and plots of the finished members; "
                    "list the others and the line that reruns them");
  sweep->add_option("--cpus", slurm.cpus, "--emit: cpus per array task (the run's --threads)")
      ->check(threads_check);
  sweep->add_option("--time", slurm.time,
                    "--emit: Slurm time limit per task (default: from the cost model)");
  sweep->add_option("--mem", slurm.mem,
                    "--emit: Slurm memory per task, e.g. 4G (default: from the cost model)");
  const CLI::Validator core_seconds(
      [](std::string& text) -> std::string {
        std::size_t used = 0;
        double x = 0;
        try {
          x = std::stod(text, &used);
        } catch (const std::exception&) {
        }
        return used == text.size() && x > 0 && std::isfinite(x)
                   ? ""
                   : "expected core-seconds > 0, got " + text;
      },
      "CORE_SECONDS > 0");
  sweep
      ->add_option(
          "--cost-particle-step", slurm.cost_particle_step_s,
          "--emit: core-seconds per particle and DEM step (default: measured, docs/scaling.md)")
      ->check(core_seconds);
  sweep
      ->add_option(
          "--cost-cell-iteration", slurm.cost_cell_iteration_s,
          "--emit: core-seconds per cell and gas iteration (default: measured, docs/scaling.md)")
      ->check(core_seconds);
  sweep
      ->add_option("--sbatch", slurm.sbatch,
                   "--emit: one more #SBATCH option, e.g. --partition=long (repeatable)")
      ->allow_extra_args(false);

  auto* pack = cli.add_subcommand(
      "pack", "DEM: rain the scene's particles into the box and let them settle");
  pack->add_option("scene", scene_path, "scene file (TOML, bed.kind = \"particles\")")->required();
  pack->add_option("--set", sets, "override a scene key: key=value (repeatable)")
      ->allow_extra_args(false);
  pack->add_option("--threads", threads, "worker threads")->check(threads_check);
  pack->add_option("--out", out_dir, "output folder (default runs/<scene name>_pack)");
  pack->add_flag("--quiet", quiet, "no progress output");
  pack->add_flag("--overwrite", overwrite, overwrite_help);

  std::string key_prefix;
  bool markdown = false;
  auto* keys = cli.add_subcommand(
      "keys", "list the scene keys: type, default, unit, allowed values, meaning");
  keys->add_option("prefix", key_prefix,
                   "only keys starting with this (e.g. gas, contact.wall_x0)");
  keys->add_flag("--markdown", markdown, "a Markdown table (docs/scenes.md's is made from it)");

  app::BedCommands bed_commands;  // fictio import, fictio export
  app::add_bed_commands(cli, bed_commands);

  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "error: " << e.what() << "\n  (fictio --help, fictio "
              << "<command> --help)\n";
    return 2;
  }

  try {
    if (app::bed_command_given(bed_commands)) return app::run_bed_command(bed_commands);
    if (*keys) return app::print_keys(key_prefix, markdown, std::cout);
    if (*check) {
      const io::Scene scene = io::load_scene(scene_path, sets);
      if (app::is_dem_scene(scene))
        app::check_dem(scene);  // DEM keys resolved: errors now, not at run
      if (app::is_coupled_scene(scene)) app::check_coupled(scene);
      const Plan plan = app::plan_of(scene);
      app::vet_keys(scene, plan);  // refused keys throw; idle ones are warned about
      if (!dot_path.empty()) {
        try {
          io::write_file_atomically(dot_path, plan.dot());
        } catch (const std::exception& e) {
          std::cerr << "error: --dot " << dot_path << ": " << e.what() << "\n";
          return 2;
        }
      }
      std::cout << io::describe_scene(scene, plan);
      if (app::is_dem_scene(scene) && !app::is_coupled_scene(scene))
        std::cout << "\nfictio pack of this scene: " << app::plan_of(scene, true).text();
      if (app::is_coupled_scene(scene)) {
        const std::string cache = io::coupled_scene(scene).pack_cache;
        if (!cache.empty())
          std::cout << "\npack cache: " << cache
                    << (std::filesystem::exists(cache) ? " (present: the run loads it)"
                                                       : " (absent: the run packs the bed there)")
                    << "\n";
      }
      if (!dot_path.empty()) std::cout << "\nplan written to " << dot_path << " (Graphviz)\n";
      return 0;
    }
    if (*run) {
      const io::Scene scene = io::load_scene(scene_path, sets);
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
      app::RunOptions opt{out_dir.empty() ? app::default_out_dir(scene_path) : out_dir, threads,
                          quiet, schedule == "serial" ? Schedule::Serial : Schedule::Graph,
                          trace_path};
      opt.overwrite = overwrite;
      if (!restart_dir.empty()) {  // continue the run in DIR: its folder is the output folder
        if (!out_dir.empty() && out_dir != restart_dir)
          throw io::SceneError("--restart " + restart_dir + " and --out " + out_dir +
                               ": a restart writes into the folder it continues (give one)");
        if (overwrite)
          throw io::SceneError("--restart and --overwrite: a restart continues the run in " +
                               restart_dir + ", --overwrite would remove it (give one)");
        if (!app::is_coupled_scene(scene))
          throw io::SceneError("--restart: only coupled runs write checkpoints; " + scene_path +
                               " is not a coupled scene");
        opt.out_dir = restart_dir;
        opt.restart = true;
      } else {
        app::check_out_dir(opt.out_dir, overwrite);  // a used or unwritable folder: exit 2
      }
      // how to continue this run (said when a signal or run.end_time stops it)
      auto quoted = [](const std::string& s) {
        return s.find_first_of(" '\"$\\*?;&|<>()") == std::string::npos ? s : "'" + s + "'";
      };
      opt.command_line = "fictio run " + quoted(scene_path);
      for (const std::string& s : sets) opt.command_line += " --set " + quoted(s);
      opt.command_line += " --restart " + quoted(opt.out_dir);
      if (app::is_coupled_scene(scene)) {  // DEM + gas + FPM
        app::install_stop_handlers();      // SIGINT, SIGTERM: stop between steps
        const auto r = app::run_coupled(scene, opt);
        return r.stop_signal != 0 ? 128 + r.stop_signal : r.trouble.empty() ? 0 : 3;
      }
      if (app::is_dem_scene(scene)) {  // gas-free DEM scene: DEM alone
        app::install_stop_handlers();
        return app::run_dem(scene, {opt.out_dir, threads, quiet, overwrite});
      }
      app::install_stop_handlers();
      const RunResult r = app::run_scene(scene, opt);
      return r.interrupted ? app::stop_exit_status() : r.trouble.empty() ? 0 : 3;
    }
    if (*pack) {
      const io::Scene scene = io::load_scene(scene_path, sets);
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
      const std::string dir =
          out_dir.empty() ? app::default_out_dir(scene_path) + "_pack" : out_dir;
      app::check_out_dir(dir, overwrite);
      return app::run_pack(scene, {dir, threads, quiet, overwrite});
    }
    if (*sweep) {
      auto given = [&](std::initializer_list<const char*> flags) {
        std::string out;
        for (const char* f : flags)
          if (sweep->count(f)) out += (out.empty() ? "" : ", ") + std::string(f);
        return out;
      };
      const std::string slurm_flags = given({"--cpus", "--time", "--mem", "--cost-particle-step",
                                             "--cost-cell-iteration", "--sbatch"});
      if (!collect_dir.empty()) {
        const std::string other = given(
            {"scene", "--vary", "--set", "--repeats", "--threads", "--jobs", "--out", "--emit"});
        if (!other.empty() || !slurm_flags.empty())
          throw io::SceneError("--collect DIR takes no other flags but --quiet (got " + other +
                               (other.empty() || slurm_flags.empty() ? "" : ", ") + slurm_flags +
                               ")");
        return app::collect_sweep(collect_dir, quiet);
      }
      if (scene_path.empty())
        throw io::SceneError("sweep: expected a scene file (or --collect DIR)");
      if (varies.empty()) throw io::SceneError("sweep: --vary key=v1,v2,... is required");
      if (!emit.empty()) {
        if (emit[0] != "slurm")
          throw io::SceneError("--emit " + emit[0] + ": expected --emit slurm DIR");
        const std::string local = given({"--threads", "--jobs", "--out"});
        if (!local.empty())
          throw io::SceneError(
              local +
              ": not used with --emit slurm DIR (each array task runs one member on --cpus)");
      } else if (!slurm_flags.empty()) {
        throw io::SceneError(slurm_flags + ": only with --emit slurm DIR");
      }
      std::string command;
      for (int a = 0; a < argc; ++a) {
        const std::string w = a == 0 ? "fictio" : argv[a];
        const bool plain =
            w.find_first_not_of(
                "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-.,/=:+@%") ==
            std::string::npos;
        command += (a ? " " : "") + (plain && !w.empty() ? w : "'" + w + "'");
      }
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
      app::SweepOptions opt{scene_path,
                            sets,
                            varies,
                            repeats,
                            threads,
                            jobs,
                            out_dir.empty() ? app::default_out_dir(scene_path) + "_sweep" : out_dir,
                            quiet,
                            emit.empty() ? "" : emit[1],
                            slurm,
                            command};
      opt.overwrite = overwrite;
      if (emit.empty()) {
        app::check_out_dir(opt.out_dir, overwrite, app::OutKind::Sweep);
        app::install_stop_handlers();  // members stop between steps; none starts after
      } else if (overwrite) {
        throw io::SceneError("--overwrite: not used with --emit slurm DIR (expected a new folder)");
      }
      return app::run_sweep(opt);
    }
  } catch (const io::SceneError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
