// Checkpoints (io/checkpoint.hpp): a run saved, read back and continued equals the run that went
// on, to the bit; a damaged or truncated file is refused with a message.
#include <doctest/doctest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "coupled_beds.hpp"
#include "io/checkpoint.hpp"

using namespace fictio;

namespace {

std::string temp_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "fictio_test_checkpoint";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

io::RunProgress some_progress(const CoupledSimulation& sim) {
  io::RunProgress r;
  StepRecord rec;
  rec.step = sim.steps();
  rec.time_s = sim.time_s();
  rec.phase = "fluidize";
  rec.spheres.resize(sim.dem().spheres().size());
  rec.spheres[0].position = sim.dem().spheres()[0].position;
  r.rows = {rec, rec};
  r.next_snapshot = 3;
  r.next_output_s = 0.125;
  r.collections = {{"fields", {{0.0, "fields_0000.vti"}, {0.1, "fields_0001.vti"}}}};
  r.bed_source = "a test bed";
  r.sphere_start_m = {dem::V3{1, 2, 3}};
  r.sphere_place = {"position"};
  r.restarts = {"once"};
  r.scene_text = "grid.box = [1, 2, 3]\n";
  return r;
}

// Every array the next steps read, equal to the bit.
void require_same(const CoupledSimulation& a, const CoupledSimulation& b) {
  const auto& p = a.dem().particles();
  const auto& q = b.dem().particles();
  REQUIRE(p.size() == q.size());
  CHECK(p.id == q.id);
  bool same = true;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (int d = 0; d < 3; ++d)
      same = same && p.position[i][d] == q.position[i][d] && p.velocity[i][d] == q.velocity[i][d] &&
             p.omega[i][d] == q.omega[i][d] && p.force[i][d] == q.force[i][d];
  CHECK(same);
  for (int d = 0; d < 3; ++d) {
    CHECK(a.dem().spheres()[0].position[d] == b.dem().spheres()[0].position[d]);
    CHECK(a.dem().spheres()[0].velocity[d] == b.dem().spheres()[0].velocity[d]);
    CHECK(a.gas().state().velocity[d] == b.gas().state().velocity[d]);
  }
  CHECK(a.gas().state().pressure_Pa == b.gas().state().pressure_Pa);
  CHECK(a.void_fraction() == b.void_fraction());
  CHECK(a.time_s() == b.time_s());
  CHECK(a.steps() == b.steps());
}

}  // namespace

TEST_CASE("regression: a run checkpointed, read back and continued equals the run that went on") {
  // sequential, explicit (the plain lag), explicit corrected
  for (const auto& [explicit_coupling, correction] :
       {std::pair{false, false}, {true, false}, {true, true}}) {
    CAPTURE(explicit_coupling);
    CAPTURE(correction);
    std::size_t n = 0;
    CoupledSimulation run = test::small_bed(1.0, n, explicit_coupling, 0.008, {6, 6, 14}, false,
                                            Schedule::Graph, correction);
    for (int s = 0; s < 5; ++s) run.step();
    REQUIRE(run.trouble().empty());
    const std::string path = temp_file("continue.fchk");
    const io::RunProgress progress = some_progress(run);
    io::write_checkpoint(path, run.state(), progress);

    io::Checkpoint c = io::read_checkpoint(path);
    // the run-folder part reads back as written
    CHECK(c.run.rows.size() == 2);
    CHECK(c.run.rows[1].spheres[0].position.z == progress.rows[1].spheres[0].position.z);
    CHECK(c.run.collections == progress.collections);
    CHECK(c.run.next_snapshot == 3);
    CHECK(c.run.scene_text == progress.scene_text);
    CHECK(c.run.restarts == progress.restarts);

    CoupledSimulation resumed(run.config(), c.state.dem.particles, c.state.dem.spheres);
    resumed.restore(std::move(c.state));
    require_same(run, resumed);
    for (int s = 0; s < 6; ++s) {
      const StepRecord a = run.step(), b = resumed.step();
      CHECK(a.inlet_pressure_Pa == b.inlet_pressure_Pa);
      CHECK(a.kinetic_energy_J == b.kinetic_energy_J);
      CHECK(a.outer_iterations == b.outer_iterations);
    }
    REQUIRE(run.trouble().empty());
    require_same(run, resumed);
    // the restored run moved (the test compares a state that changes)
    CHECK(run.dem().timings().steps == resumed.dem().timings().steps);
    CHECK(run.steps() == 11);
  }
}

TEST_CASE("unit: a checkpoint damaged at any byte or truncated anywhere is refused") {
  std::size_t n = 0;
  CoupledSimulation run = test::small_bed(1.0, n);
  run.step();
  const std::string path = temp_file("damaged.fchk");
  io::write_checkpoint(path, run.state(), some_progress(run));
  std::string good;
  {
    std::ifstream f(path, std::ios::binary);
    good.assign(std::istreambuf_iterator<char>(f), {});
  }
  REQUIRE(good.size() > 10000);
  CHECK_NOTHROW(io::parse_checkpoint(good, "good"));
  std::mt19937_64 rng(11);
  std::uniform_int_distribution<std::size_t> byte(0, good.size() - 1);
  int refused = 0, tries = 0;
  for (; tries < 300; ++tries) {
    std::string bad = good;
    const std::size_t at = byte(rng);
    bad[at] = char(bad[at] ^ (1 + rng() % 255));  // a different byte
    try {
      io::parse_checkpoint(bad, "flipped");
    } catch (const io::CheckpointError& e) {
      refused += std::string(e.what()).starts_with("flipped: ");
    }
  }
  CHECK(refused == tries);
  refused = 0;
  for (tries = 0; tries < 100; ++tries) {
    const std::size_t keep = byte(rng);
    try {
      io::parse_checkpoint(std::string_view(good).substr(0, keep), "cut");
    } catch (const io::CheckpointError& e) {
      refused += std::string(e.what()).starts_with("cut: ");
    }
  }
  CHECK(refused == tries);
  std::string other_version = good;
  other_version[std::string("fictio-checkpoint ").size()] = '7';
  CHECK_THROWS_WITH_AS(io::parse_checkpoint(other_version, "v7"),
                       doctest::Contains("version \"7\"; this build reads version 2"),
                       io::CheckpointError);
  CHECK_THROWS_WITH_AS(io::parse_checkpoint("<?xml version", "xml"),
                       doctest::Contains("not a fictio checkpoint"), io::CheckpointError);
}

TEST_CASE("unit: a state restored into a simulation it does not fit is refused") {
  std::size_t n = 0;
  CoupledSimulation run = test::small_bed(1.0, n);
  run.step();
  CoupledSimulation other_grid = test::small_bed(1.0, n, false, 0.008, {6, 6, 16});
  CHECK_THROWS_AS(other_grid.restore(run.state()), std::invalid_argument);
  CoupledSimulation fixed = test::small_bed(1.0, n, false, 0.008, {6, 6, 14}, true);
  CHECK_THROWS_AS(fixed.restore(run.state()), std::invalid_argument);
}

TEST_CASE("unit: a run folder's checkpoints: named by step, newest first, the oldest pruned") {
  const auto dir = std::filesystem::temp_directory_path() / "fictio_test_ckpt_dir";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir / "checkpoints");
  for (long step : {9, 120, 1000}) std::ofstream(io::checkpoint_path(dir.string(), step)) << "x";
  auto all = io::list_checkpoints(dir.string());
  REQUIRE(all.size() == 3);
  CHECK(all[0].ends_with("checkpoint_000001000.fchk"));
  CHECK(all[2].ends_with("checkpoint_000000009.fchk"));
  io::prune_checkpoints(dir.string(), 2);
  all = io::list_checkpoints(dir.string());
  REQUIRE(all.size() == 2);
  CHECK(all[1].ends_with("checkpoint_000000120.fchk"));
  std::filesystem::remove_all(dir);
}

TEST_CASE("stability: a NaN put into the solids is caught on its step; the last checkpoint reads") {
  std::size_t n = 0;
  CoupledSimulation run = test::small_bed(1.0, n);
  for (int s = 0; s < 3; ++s) run.step();
  REQUIRE(run.trouble().empty());
  const std::string path = temp_file("last_good.fchk");
  io::write_checkpoint(path, run.state(), some_progress(run));
  run.step();
  REQUIRE(run.trouble().empty());
  const long good_steps = run.steps();
  run.dem().particles().velocity[7].z = std::nan("");  // as a bad force would leave it
  run.step();
  // caught by the gas's check or the solids' guard, on the step the NaN entered
  CHECK(run.trouble().find("gas step " + std::to_string(good_steps + 1)) != std::string::npos);
  CHECK_THROWS_AS((void)run.state(), std::logic_error);  // no checkpoint of a bad state
  io::Checkpoint c = io::read_checkpoint(path);          // the last good one
  CHECK(c.state.steps == 3);
  CoupledSimulation resumed(run.config(), c.state.dem.particles, c.state.dem.spheres);
  resumed.restore(std::move(c.state));
  resumed.step();
  CHECK(resumed.trouble().empty());
  CHECK(resumed.steps() == 4);
}
