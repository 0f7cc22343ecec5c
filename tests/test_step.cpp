// The step engine (core/step): the plan of every scene in cases/, the graph built from a plan,
// bitwise identical results across schedules and thread counts, explicit coupling.
#include <doctest/doctest.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cstring>
#include <filesystem>
#include <map>
#include <mutex>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/step/coupled.hpp"
#include "core/step/plan.hpp"
#include "core/step/runner.hpp"
#include "core/step/simulation.hpp"
#include "core/step/step_graph.hpp"
#include "core/step/stop_rules.hpp"
#include "io/coupled_scene.hpp"
#include "io/plan_scene.hpp"
#include "io/scene.hpp"
#include "tests/coupled_beds.hpp"

using namespace fictio;
using fictio::test::small_bed;

namespace {

using Ids = std::vector<std::string>;

Ids ids(const std::vector<Stage>& v) {
  Ids out;
  for (const Stage& s : v) out.push_back(s.id);
  return out;
}

// The plan a scene file builds, as `fictio check` and `fictio run` build it.
Plan plan_of(const std::string& file, const std::vector<std::string>& sets = {}) {
  const io::Scene scene = io::load_scene(std::string(FICTIO_SOURCE_DIR) + "/cases/" + file, sets);
  if (io::is_coupled_scene(scene))  // with the output stage the run adds
    return make_plan(io::plan_scene(io::coupled_scene(scene), scene.config.output));
  return make_plan(plan_scene(scene.config));
}

const Ids kCoupledSphere{"deposit",         "subdivision",   "fractions", "gas",     "exchange",
                         "particle_forces", "sphere_forces", "dem",       "monitor", "output"};
const Ids kCoupledSphereExplicit{"deposit", "subdivision", "fractions",       "gas",
                                 "dem",     "exchange",    "particle_forces", "sphere_forces",
                                 "monitor", "output"};
const Ids kSubstep{"integration", "contact_search", "contact_forces"};

}  // namespace

TEST_CASE("unit: every scene in cases/ builds exactly the plan expected of it") {
  struct Expected {
    std::string kind;
    Ids setup, step;
    Ids first_step = {};  // explicit coupling: the first step's own (sequential) stages
  };
  const std::map<std::string, Expected> expected{
      {"fixed_sphere_ideal.toml",
       {"gas",
        {"subdivision", "solids", "fractions"},
        {"beta", "gas", "exchange", "sphere_forces", "monitor", "output"}}},
      {"bubbling_bed_sphere.toml", {"coupled", {}, kCoupledSphere}},
      {"bubbling_bed_sphere_quick.toml",  // time.overlap = true
       {"coupled", {}, kCoupledSphereExplicit, kCoupledSphere}},
      {"two_spheres_quick.toml", {"coupled", {}, kCoupledSphere}},  // two free spheres
      {"binary_bed_quick.toml", {"coupled", {}, kCoupledSphere}},   // sizes and species
      {"min_fluidization.toml",
       {"coupled",
        {},
        {"deposit", "fractions", "gas", "exchange", "particle_forces", "dem", "monitor",
         "output"}}},
      {"dem_small_bed.toml",
       {"dem", {}, {"integration", "contact_search", "contact_forces", "monitor", "output"}}},
  };
  // every case has an expectation: a new scene needs its plan stated here
  for (const auto& f :
       std::filesystem::directory_iterator(std::string(FICTIO_SOURCE_DIR) + "/cases"))
    if (f.path().extension() == ".toml")
      CHECK_MESSAGE(expected.count(f.path().filename().string()), f.path().filename().string());
  for (const auto& [file, e] : expected) {
    CAPTURE(file);
    const Plan p = plan_of(file);
    CHECK(p.kind == e.kind);
    CHECK(ids(p.setup) == e.setup);
    CHECK(ids(p.step) == e.step);
    CHECK(ids(p.first_step) == e.first_step);
    CHECK(ids(p.substep) == (e.kind == "coupled" ? kSubstep : Ids{}));
    CHECK(p.dot().find("digraph plan") == 0);
  }
  SUBCASE("explicit coupling: a sequential first step, then the DEM beside the gas") {
    const Plan p = plan_of("bubbling_bed_sphere_quick.toml", {"time.overlap=true"});
    CHECK(ids(p.first_step) == kCoupledSphere);
    CHECK(ids(p.step) == kCoupledSphereExplicit);
    const auto& dem = p.step[4];
    CHECK(dem.after == Ids{"fractions"});         // beside the gas
    CHECK(p.step[5].after == Ids{"gas", "dem"});  // new forces once the DEM used the old ones
    // corrected (the default with it): the forces' stages say so, not the sequential first
    // step's, nor the plain lag's
    const auto corrects = [](const Stage& s) {
      return s.label.find("beyond the lagged ones") != std::string::npos;
    };
    CHECK(corrects(p.step[6]));
    CHECK(corrects(p.step[7]));
    CHECK_FALSE(corrects(p.first_step[5]));
    const Plan plain = plan_of("bubbling_bed_sphere_quick.toml",
                               {"time.overlap=true", "time.overlap_correction=false"});
    CHECK_FALSE(corrects(plain.step[6]));
    CHECK(ids(plain.step) == ids(p.step));
  }
  SUBCASE("a fixed sphere in the coupled bed is subdivided once, at set-up") {
    const Plan p = plan_of("bubbling_bed_sphere_quick.toml", {"sphere.fixed=true"});
    CHECK(ids(p.setup) == Ids{"subdivision"});
    const Ids step = p.step_ids();
    CHECK(std::count(step.begin(), step.end(), std::string("subdivision")) == 0);
  }
}

TEST_CASE("unit: a plan's graph runs each stage once per step, after every stage it waits for") {
  const std::vector<Stage> stages{
      {"a", "", {}}, {"b", "", {"a"}}, {"c", "", {"a"}}, {"d", "", {"b", "c"}}};
  for (const Schedule schedule : {Schedule::Serial, Schedule::Graph}) {
    CAPTURE(int(schedule));
    std::atomic<int> clock{0};
    std::map<std::string, std::vector<int>> at;  // each stage's tick, per run
    std::mutex m;
    auto body = [&](std::string id) {
      return StepGraph::Body{id, [&, id] {
                               const int t = clock++;
                               std::lock_guard lock(m);
                               at[id].push_back(t);
                             }};
    };
    Trace trace;
    // bodies listed in another order than the plan's: the plan decides
    StepGraph g(stages, {body("d"), body("c"), body("b"), body("a")}, schedule, &trace);
    for (long step = 1; step <= 20; ++step) g.run(step);
    for (const char* id : {"a", "b", "c", "d"}) REQUIRE(at[id].size() == 20);
    for (int r = 0; r < 20; ++r) {
      CHECK(at["a"][r] < at["b"][r]);
      CHECK(at["a"][r] < at["c"][r]);
      CHECK(at["b"][r] < at["d"][r]);
      CHECK(at["c"][r] < at["d"][r]);
      if (r > 0) CHECK(at["d"][r - 1] < at["a"][r]);  // one step ends before the next begins
    }
    CHECK(trace.size() == 80);
    CHECK(trace.json().find("\"name\": \"d\"") != std::string::npos);
    CHECK(g.seconds().size() == 4);
    CHECK(g.seconds()[0].first == "a");
  }
  auto nothing = [] {};
  CHECK_THROWS_AS(
      StepGraph(stages, {{"a", nothing}, {"b", nothing}, {"c", nothing}}, Schedule::Graph),
      std::logic_error);  // d has no body
  CHECK_THROWS_AS(StepGraph({{"a", "", {}}}, {{"a", nothing}, {"x", nothing}}, Schedule::Graph),
                  std::logic_error);  // x has no stage
  CHECK_THROWS_AS(StepGraph({{"a", "", {"b"}}, {"b", "", {}}}, {{"a", nothing}, {"b", nothing}},
                            Schedule::Graph),
                  std::logic_error);  // a waits for a stage listed after it
}

namespace {

// The state of a coupled bed after some steps, as bytes: particles, sphere, gas, the records.
std::vector<double> coupled_bytes(bool overlap, Schedule schedule, int threads, int steps,
                                  bool correction = true) {
  std::vector<double> out;
  tbb::task_arena arena(threads);
  arena.execute([&] {
    std::size_t n = 0;
    CoupledSimulation sim =
        small_bed(1000.0, n, overlap, 0.008, {6, 6, 14}, false, schedule, correction);
    for (int s = 0; s < steps; ++s) {
      const StepRecord r = sim.step();
      REQUIRE(sim.trouble().empty());
      out.push_back(r.kinetic_energy_J);
      out.push_back(r.inlet_pressure_Pa);
      out.push_back(r.continuity_residual);
      for (int d = 0; d < 3; ++d)
        out.push_back(r.spheres[0].fluid_force[d]), out.push_back(sim.exchange().solids_gain[d]);
    }
    const auto& p = sim.dem().particles();
    for (std::size_t i = 0; i < p.size(); ++i)
      for (int d = 0; d < 3; ++d)
        out.push_back(p.position[i][d]), out.push_back(p.velocity[i][d]),
            out.push_back(p.omega[i][d]);
    const auto& b = sim.dem().spheres()[0];
    for (int d = 0; d < 3; ++d) out.push_back(b.position[d]), out.push_back(b.omega[d]);
    for (double x : sim.gas().state().pressure_Pa) out.push_back(x);
    for (int d = 0; d < 3; ++d)
      for (double x : sim.gas().state().velocity[d]) out.push_back(x);
  });
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST_CASE("regression: serial and graph schedules, 1 and 2 threads give the same bits") {
  // sequential, explicit (the plain lag) and explicit corrected
  for (const auto& [overlap, correction] : {std::pair{false, false}, {true, false}, {true, true}}) {
    CAPTURE(overlap);
    CAPTURE(correction);
    const auto reference = coupled_bytes(overlap, Schedule::Serial, 1, 30, correction);
    REQUIRE(reference.size() > 1000);
    CHECK(same_bits(reference, coupled_bytes(overlap, Schedule::Graph, 1, 30, correction)));
    CHECK(same_bits(reference, coupled_bytes(overlap, Schedule::Serial, 2, 30, correction)));
    CHECK(same_bits(reference, coupled_bytes(overlap, Schedule::Graph, 2, 30, correction)));
  }
  SUBCASE("a gas run with a fixed sphere") {
    auto run = [](Schedule schedule, int threads) {
      io::Scene scene =
          io::load_scene(std::string(FICTIO_SOURCE_DIR) + "/cases/fixed_sphere_ideal.toml",
                         {"grid.cell_size=0.01", "run.max_iterations=40", "output.fields=false"});
      scene.config.run.schedule = schedule;
      RunResult r;
      tbb::task_arena arena(threads);
      arena.execute([&] { r = Simulation(scene.config).run(); });
      std::vector<double> out = r.monitor_history;
      for (int d = 0; d < 3; ++d) out.push_back(r.spheres[0].fluid_force_N[d]);
      return out;
    };
    const auto reference = run(Schedule::Serial, 1);
    REQUIRE(reference.size() > 10);
    CHECK(same_bits(reference, run(Schedule::Graph, 1)));
    CHECK(same_bits(reference, run(Schedule::Graph, 2)));
  }
}

TEST_CASE("stability: explicit coupling starts sequentially and follows the sequential scheme") {
  for (const bool correction : {false, true}) {  // the plain lag, corrected
    CAPTURE(correction);
    std::size_t n = 0;
    CoupledSimulation sequential = small_bed(1000.0, n, false);
    CoupledSimulation lagged =
        small_bed(1000.0, n, true, 0.008, {6, 6, 14}, false, Schedule::Graph, correction);
    // the first step is the sequential one: its DEM used the forces of a solved gas field
    const StepRecord s1 = sequential.step(), l1 = lagged.step();
    for (int d = 0; d < 3; ++d) {
      CHECK(s1.spheres[0].velocity[d] == l1.spheres[0].velocity[d]);
      CHECK(s1.spheres[0].position[d] == l1.spheres[0].position[d]);
    }
    // over 0.1 s the trajectories agree within 1 mm
    double worst = 0.0;
    while (sequential.time_s() < 0.1 - 1e-9) {
      const StepRecord s = sequential.step(), l = lagged.step();
      REQUIRE(sequential.trouble().empty());
      REQUIRE(lagged.trouble().empty());
      worst = std::max(worst, dem::norm(s.spheres[0].position - l.spheres[0].position));
    }
    MESSAGE("largest sphere distance sequential - explicit over 0.1 s: " << worst << " m");
    CHECK(worst < 1e-3);
    // a free sphere at a beta factor of 1e5 stays stable
    CoupledSimulation stiff =
        small_bed(1e5, n, true, 0.008, {6, 6, 14}, false, Schedule::Graph, correction);
    double fastest = 0.0;
    for (int s = 0; s < 200; ++s) {
      const StepRecord r = stiff.step();
      REQUIRE(stiff.trouble().empty());
      fastest = std::max(fastest, dem::norm(r.spheres[0].velocity));
    }
    MESSAGE("fastest sphere speed: " << fastest << " m/s");
    CHECK(fastest < 1.0);  // it started at 0.11 m/s; a runaway would exceed this at once
  }
}

namespace {
// A dilute cloud in a 6 × 6 × 14-cell bed: particles 3 d_p apart, every second column of them
// moving at +0.5 m/s along y and the others at −0.5 m/s (so that some cross cells and the
// rebuilds reorder the store), and a free sphere 12 mm above them: nothing touches for the
// first gas steps.
CoupledSimulation dilute_cloud(bool overlap, bool correction) {
  const double dp = 2.3e-3;
  const CoupledConfig c = test::small_bed_config(1000.0, {6, 6, 14}, overlap, correction);
  dem::ParticleStore p;
  const dem::V3 box = c.dem.domain.box;
  for (double z = 3 * dp; z < 0.03; z += 3 * dp)
    for (double y = 2 * dp; y < box.y - 2 * dp; y += 3 * dp)
      for (int column = 0; 2 * dp + 3 * dp * column < box.x - 2 * dp; ++column)
        p.add({2 * dp + 3 * dp * column, y, z}, dp / 2, 2500.0,
              {0.0, column % 2 ? 0.5 : -0.5, 0.0});
  std::vector<dem::SphereBody> spheres{
      dem::SphereBody::make({box.x / 2, box.y / 2, 0.05}, 0.008, 1530.0, false)};
  spheres[0].omega = {0.0, 3.0, 1.0};
  return CoupledSimulation(c, std::move(p), spheres);
}

// Largest distance between the particles of two runs (by id: rebuilds reorder the store) and
// between their spheres, of positions and of velocities.
std::array<double, 2> solids_apart(const CoupledSimulation& a, const CoupledSimulation& b) {
  const dem::ParticleStore &pa = a.dem().particles(), &pb = b.dem().particles();
  REQUIRE(pa.size() == pb.size());
  std::vector<std::size_t> at(pb.size());
  for (std::size_t i = 0; i < pb.size(); ++i) at[pb.id[i]] = i;
  std::array<double, 2> worst{0.0, 0.0};
  for (std::size_t i = 0; i < pa.size(); ++i) {
    const std::size_t j = at[pa.id[i]];
    worst[0] = std::max(worst[0], dem::norm(pa.position[i] - pb.position[j]));
    worst[1] = std::max(worst[1], dem::norm(pa.velocity[i] - pb.velocity[j]));
  }
  const dem::SphereBody &sa = a.dem().spheres()[0], &sb = b.dem().spheres()[0];
  worst[0] = std::max(worst[0], dem::norm(sa.position - sb.position));
  worst[1] =
      std::max({worst[1], dem::norm(sa.velocity - sb.velocity), dem::norm(sa.omega - sb.omega)});
  return worst;
}
}  // namespace

// Without contacts the sub-steps feel only gravity and the held gas force, so the velocity
// and position a force adds over a gas step are exactly Δt_gas F/m and ½ Δt_gas² F/m
// (velocity Verlet is exact for a constant acceleration): the corrected explicit scheme must
// then be the sequential one to round-off, while the plain lag is a step late.
TEST_CASE("physics: corrected explicit coupling is the sequential scheme where nothing touches") {
  CoupledSimulation sequential = dilute_cloud(false, false);
  CoupledSimulation corrected = dilute_cloud(true, true), lagged = dilute_cloud(true, false);
  std::array<double, 2> corr{0.0, 0.0}, lag{0.0, 0.0};
  for (int s = 0; s < 12; ++s) {
    sequential.step(), corrected.step(), lagged.step();
    REQUIRE(sequential.trouble().empty());
    REQUIRE(corrected.trouble().empty());
    const auto c = solids_apart(sequential, corrected), l = solids_apart(sequential, lagged);
    for (int q = 0; q < 2; ++q) corr[q] = std::max(corr[q], c[q]), lag[q] = std::max(lag[q], l[q]);
  }
  MESSAGE(
      "over 12 gas steps, largest position / velocity difference to the sequential scheme: "
      "corrected "
      << corr[0] << " m, " << corr[1] << " m/s; plain lag " << lag[0] << " m, " << lag[1]
      << " m/s");
  CHECK(sequential.dem().particles().size() > 50);
  // the rebuilds moved particles in the store (ids were the indices at the start)
  const dem::ParticleStore& moved = corrected.dem().particles();
  std::size_t out_of_place = 0;
  for (std::size_t i = 0; i < moved.size(); ++i) out_of_place += moved.id[i] != i;
  MESSAGE(out_of_place << " of " << moved.size() << " particles moved in the store");
  CHECK(out_of_place > 0);
  CHECK(lag[1] > 1e-5);    // the lag is there to correct: the check below can fail
  CHECK(corr[0] < 1e-12);  // positions of order 0.01–0.05 m: round-off
  CHECK(corr[1] < 1e-10);
}

TEST_CASE("unit: stop rules: the end time and steady convergence") {
  const double dt = 2.8e-4;
  CHECK_FALSE(end_time_reached(1.0, 0.0, dt));  // no end time
  CHECK_FALSE(end_time_reached(0.05 - 0.5 * dt, 0.05, dt));
  CHECK(end_time_reached(0.05 - 1e-9 * dt, 0.05, dt));  // a sum of steps just short of the end
  CHECK(end_time_reached(0.05 + 0.5 * dt, 0.05, dt));
  // a settled monitor converges at the minimum iteration count, not before
  SteadyConvergence settled(10, 1e-5, 1e-3, 1e-30);
  int converged_at = 0;
  for (int it = 1; it <= 30 && !converged_at; ++it)
    if (settled.add(0.9, 1e-6)) converged_at = it;
  CHECK(converged_at == 10);
  // a residual above the tolerance never converges; nor does a monitor still moving by 1 % per
  // iteration with a 0.1 % tolerance
  SteadyConvergence wet(10, 1e-5, 1e-3, 1e-30), moving(10, 1e-5, 1e-3, 1e-30);
  bool any = false;
  for (int it = 1; it <= 50; ++it)
    any |= wet.add(0.9, 1e-4) || moving.add(0.9 * (1.0 + 0.01 * it), 1e-6);
  CHECK_FALSE(any);
  // the floor scales the change of a monitor near zero (the inlet pressure of a bed-free run)
  SteadyConvergence floored(5, 1e-5, 1e-3, 1.0);
  bool ok = false;
  for (int it = 1; it <= 5; ++it) ok = floored.add(1e-4 * it, 1e-6);
  CHECK(ok);  // changes of 4e-4 against max(|5e-4|, 1) × 1e-3
}

namespace {
// A stepper of fixed-length steps that fails at step `fails_at` and finishes after `own_end`.
struct CountingStepper final : Stepper {
  double dt = 0.1;
  long steps = 0, fails_at = -1, own_end = 1000000;
  bool advance() override { return ++steps != fails_at; }
  double time_s() const override { return double(steps) * dt; }
  double step_s() const override { return dt; }
  bool finished() const override { return steps >= own_end; }
};
}  // namespace

TEST_CASE("unit: the runner's stop rules, each in its place") {
  long after = 0;
  const auto count = [&] { ++after; };
  // run.end_time: the first step at or past it (10 steps of 0.1 s to 1.0, summed to 0.9999…)
  CountingStepper a;
  CHECK(run_until_stop(a, StopRules{1.0, {}}, count) == StopReason::EndTime);
  CHECK(a.steps == 10);
  CHECK(after == 10);
  // the stepper's own end comes before a later end time, and is checked first
  CountingStepper b;
  b.own_end = 4;
  CHECK(run_until_stop(b, StopRules{1.0, {}}) == StopReason::Finished);
  CHECK(b.steps == 4);
  CountingStepper same;
  same.own_end = 10;
  CHECK(run_until_stop(same, StopRules{1.0, {}}) == StopReason::Finished);
  // a stop asked for: between steps, the step in hand completed
  CountingStepper c;
  long polled = 0;
  CHECK(run_until_stop(c, StopRules{0.0, [&] { return ++polled == 6; }}) == StopReason::Signal);
  CHECK(c.steps == 5);
  // trouble: at once, and the failed step gets no after-step hook (no record of a bad state)
  CountingStepper d;
  d.fails_at = 3;
  after = 0;
  CHECK(run_until_stop(d, StopRules{1.0, {}}, count) == StopReason::Trouble);
  CHECK(d.steps == 3);
  CHECK(after == 2);
  CHECK(to_string(StopReason::EndTime) == "run.end_time");
}

TEST_CASE("regression: a coupled run through the runner stops where its own loop did") {
  // run.end_time = 10 gas steps of a small bed; the phases would go on (fluidize 1 s)
  std::size_t n = 0;
  CoupledSimulation sim = small_bed(1.0, n);
  const double end = 10 * sim.step_s();
  long records = 0;
  // (the stop request after 50 records ends a run whose end time is broken: a failure, not
  // a hang: its phases would run for 1e9 s)
  CHECK(run_until_stop(sim, StopRules{end, [&] { return records > 50; }}, [&] { ++records; }) ==
        StopReason::EndTime);
  CHECK(sim.steps() == 10);
  CHECK(records == 10);
  CHECK(sim.last_record().step == 10);
}
