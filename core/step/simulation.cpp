#include "core/step/simulation.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <sstream>

#include "core/fpm/exchange.hpp"
#include "core/fractions/particle_deposit.hpp"
#include "core/step/gas_stage.hpp"
#include "core/step/runner.hpp"
#include "core/step/stop_rules.hpp"

namespace fictio {

DerivedParameters derive(const SimulationConfig& c) {
  DerivedParameters d;
  d.cells = c.grid.cell_count();
  const GasProperties& gas = c.gas.gas;
  const double u0 = c.gas.superficial_velocity_m_s, nu = gas.viscosity_Pa_s / gas.density_kg_m3;
  if (!c.spheres.empty()) {
    d.sphere_reynolds = u0 * c.spheres[0].diameter_m / nu;
    d.sphere_cells_across = c.spheres[0].diameter_m / c.grid.cell_size_m;
  }
  if (c.bed.kind != BedKind::None) {
    const double dp = c.bed.particle_diameter_m;
    d.particle_reynolds = u0 * dp / nu;
    d.beta_inside = beta_inside_from_factor(c.fpm.beta_inside_factor, dp, u0, gas);
    d.d_fic_m = c.fpm.d_fic_over_dp * dp;
    const double eps = 1.0 - c.bed.particle_fraction;
    // [Eq. 10, 30] ε dp/dz = β u, u = u0/ε
    const DragLaw law = make_drag_law(c.drag_law);
    d.ergun_dpdz_Pa_m = drag_beta(law, eps, dp, u0 / eps, gas) * u0 / (eps * eps);
  }
  return d;
}

void ideal_bed_fraction(const Grid& g, const BedConfig& bed, const Field& sphere_fraction,
                        Field& particle_fraction) {
  const double top = bed.height_m > 0.0 ? bed.height_m : g.box_m()[2];
  const double h = g.cell_size_m;
  for (int k = 0; k < g.n[2]; ++k) {
    const double z0 = g.origin_m[2] + k * h;
    const double inside = std::clamp((top - z0) / h, 0.0, 1.0);
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::size_t c = g.cell(i, j, k);
        particle_fraction[c] =
            bed.particle_fraction * inside * std::max(0.0, 1.0 - sphere_fraction[c]);
      }
  }
}

Simulation::Simulation(SimulationConfig config)
    : config_(std::move(config)), drag_law_(make_drag_law(config_.drag_law)) {
  const Grid& g = config_.grid;
  const std::size_t nc = g.cell_count();
  fpm_.particle_diameter_m = config_.bed.particle_diameter_m;
  fpm_.fictitious_diameter_m = config_.fpm.d_fic_over_dp * config_.bed.particle_diameter_m;
  fpm_.fictitious_fraction = config_.fpm.eps_fic;
  fpm_.beta_inside =
      beta_inside_from_factor(config_.fpm.beta_inside_factor, config_.bed.particle_diameter_m,
                              config_.gas.superficial_velocity_m_s, config_.gas.gas);
  sphere_fraction_.assign(nc, 0.0);
  if (config_.bed.kind == BedKind::Ideal || config_.bed.kind == BedKind::Frozen)
    particle_fraction_.assign(nc, 0.0);
  void_fraction_.assign(nc, 1.0);
  beta_.assign(nc, 0.0);
  gas_ = std::make_unique<GasSolver>(g, config_.gas);
  plan_ = make_plan(plan_scene(config_));
  setup_fractions();
}

Simulation::~Simulation() = default;

PlanScene plan_scene(const SimulationConfig& c) {
  PlanScene s;
  s.solids = c.bed.kind == BedKind::Ideal    ? PlanScene::Solids::Ideal
             : c.bed.kind == BedKind::Frozen ? PlanScene::Solids::Frozen
                                             : PlanScene::Solids::None;
  s.gas = c.gas.transient ? PlanScene::Gas::Transient : PlanScene::Gas::Steady;
  if (c.bed.kind == BedKind::Particles)
    s.solids = PlanScene::Solids::Dem, s.gas = PlanScene::Gas::None;
  s.fixed_spheres = int(c.spheres.size());
  s.output = c.output.fields;
  s.isosurface = c.output.isosurface_level > 0.0;
  return s;
}

// The plan's set-up stages, once: ε_sj of the fixed spheres (one task each), the bed, ε.
void Simulation::setup_fractions() {
  const Grid& g = config_.grid;
  std::vector<StepGraph::Body> bodies;
  if (plan_.has(stage::subdivision))
    bodies.push_back(
        {stage::subdivision, [&] {
           sphere_cells_.resize(config_.spheres.size());
           tbb::parallel_for(std::size_t(0), config_.spheres.size(), [&](std::size_t s) {
             const SphereConfig& sc = config_.spheres[s];
             sphere_cells_[s] = fictio::sphere_cells(
                 g, SphereShape{sc.position_m, 0.5 * sc.diameter_m}, config_.fpm.subdivisions);
           });
           // α_s = Σ ε_sj [Eq. 18], at most 1 where spheres overlap
           std::fill(sphere_fraction_.begin(), sphere_fraction_.end(), 0.0);
           for (const auto& sc : sphere_cells_) add_sphere_fraction(sc, sphere_fraction_);
           for (double& a : sphere_fraction_) a = std::min(a, 1.0);
         }});
  if (plan_.has(stage::solids))
    bodies.push_back({stage::solids, [&] {
                        if (config_.bed.kind == BedKind::Ideal)
                          ideal_bed_fraction(g, config_.bed, sphere_fraction_, particle_fraction_);
                        if (config_.bed.kind == BedKind::Frozen) frozen_bed_fraction();
                      }});
  bodies.push_back({stage::fractions, [&] {
                      update_void_fraction(particle_fraction_, sphere_fraction_,
                                           fpm_.fictitious_fraction, void_fraction_);
                    }});
  StepGraph setup(plan_.setup, std::move(bodies), config_.run.schedule, nullptr);
  setup.run(0);
  setup_seconds_ = setup.seconds();
}

// Frozen bed: particles whose centre lies inside a sphere (grown by the particle radius) are
// carved out; the rest are deposited by cloud-in-cell. Where the kernel spreads particle
// volume into a sphere cell, ε_p is capped at the packing limit of the part of the cell outside
// the sphere, bed.max_particle_fraction × (1 − α_s), as in the coupled bed; the clipped share
// of the solids volume is reported.
void Simulation::frozen_bed_fraction() {
  const Grid& g = config_.grid;
  const auto& centres = config_.bed.frozen_centres_m;
  const auto& radii = config_.bed.frozen_radii_m;
  std::vector<std::uint32_t> kept;
  kept.reserve(centres.size());
  for (std::size_t i = 0; i < centres.size(); ++i) {
    bool inside = false;
    for (const auto& sp : config_.spheres) {
      double d2 = 0.0;
      for (int d = 0; d < 3; ++d) d2 += std::pow(centres[i][d] - sp.position_m[d], 2);
      inside |= d2 < std::pow(0.5 * sp.diameter_m + radii[i], 2);
    }
    if (!inside) kept.push_back(std::uint32_t(i));
  }
  frozen_removed_ = centres.size() - kept.size();
  DepositWork work;
  deposit_particles(
      g, kept.size(), [&](std::size_t m) { return centres[kept[m]]; },
      [&](std::size_t m) { return 4.0 / 3.0 * M_PI * std::pow(radii[kept[m]], 3); },
      [](std::size_t) {
        return Vec3{0, 0, 0};
      },
      work, particle_fraction_, nullptr);
  if (std::any_of(radii.begin(), radii.end(), [&](double r) { return r != radii[0]; })) {
    particle_sauter_.assign(particle_fraction_.size(), 0.0);  // [Eq. 22] with the local d_32
    deposit_sauter_mean(
        g, kept.size(), [&](std::size_t m) { return centres[kept[m]]; },
        [&](std::size_t m) { return 4.0 / 3.0 * M_PI * std::pow(radii[kept[m]], 3); },
        [&](std::size_t m) { return 2.0 * radii[kept[m]]; }, work, particle_sauter_);
    fpm_.local_diameter = &particle_sauter_;
  }
  const double max_fraction = config_.bed.max_particle_fraction;
  double total = 0.0, clipped = 0.0;
  for (std::size_t c = 0; c < particle_fraction_.size(); ++c) {
    total += particle_fraction_[c];
    if (sphere_fraction_[c] <= 0.0) continue;
    const double limit = max_fraction * (1.0 - sphere_fraction_[c]);
    if (particle_fraction_[c] > limit) {
      clipped += particle_fraction_[c] - limit;
      particle_fraction_[c] = limit;
    }
  }
  frozen_clipped_ = total > 0.0 ? clipped / total : 0.0;
}

std::string numerical_trouble(const Grid& g, const GasState& st, double velocity_limit, int step) {
  for (int d = 0; d < 3; ++d) {
    const auto fd = g.face_dims(d);
    for (std::size_t f = 0; f < st.velocity[d].size(); ++f) {
      const double v = st.velocity[d][f];
      if (std::isfinite(v) && std::abs(v) < velocity_limit) continue;
      const int i = int(f % fd[0]), j = int((f / fd[0]) % fd[1]),
                k = int(f / (std::size_t(fd[0]) * fd[1]));
      std::ostringstream o;
      o << "numerical trouble at iteration " << step << ": velocity component "
        << "xyz"[d] << " = " << v << " m/s on face (" << i << ", " << j << ", " << k << ") near ("
        << i * g.cell_size_m << ", " << j * g.cell_size_m << ", " << k * g.cell_size_m << ") m. "
        << (std::isfinite(v) ? "Runaway velocity" : "Not a number")
        << ": probably too large a velocity under-relaxation (gas.velocity_relaxation) or time "
           "step (run.dt) for this drag contrast";
      return o.str();
    }
  }
  for (std::size_t c = 0; c < st.pressure_Pa.size(); ++c)
    if (!std::isfinite(st.pressure_Pa[c]))
      return "numerical trouble at iteration " + std::to_string(step) +
             ": pressure is not a number in cell " + std::to_string(c) +
             ": probably the pressure-correction solve diverged";
  return {};
}

// One run's state between steps: the plan's step stages as one graph, stepped by the one
// runner (core/step/runner.hpp); transient runs end at run.end_time, steady ones on
// convergence (SteadyConvergence) or the iteration cap.
class Simulation::Run final : public Stepper {
 public:
  Run(Simulation& sim, OutputHook on_output, ProgressHook on_progress)
      : sim_(sim),
        rc_(sim.config_.run),
        transient_(sim.config_.gas.transient),
        on_output_(std::move(on_output)),
        on_progress_(std::move(on_progress)),
        steady_(rc_.min_iterations, rc_.tolerance, rc_.force_tolerance,
                sim.config_.spheres.empty()
                    ? sim.config_.gas.gas.density_kg_m3 *
                          std::pow(sim.config_.gas.superficial_velocity_m_s, 2)
                    : 1e-30) {
    const SimulationConfig& c = sim.config_;
    force_history.resize(c.spheres.size());
    writes = on_output_ && c.output.fields;
    // runaway: 10³ × the largest plug-flow interstitial velocity
    velocity_limit_ = 1e3 * c.gas.superficial_velocity_m_s /
                      *std::min_element(sim.void_fraction_.begin(), sim.void_fraction_.end());
    // transient: the steps up to the first at or past run.end_time (end_time_reached)
    max_steps_ =
        transient_ ? int(std::ceil(rc_.end_time_s / c.gas.dt_s - 1e-6)) : rc_.max_iterations;
    next_output_time_ = c.output.interval_s;
    graph_ = build_graph();
  }

  bool advance() override {
    const SimulationConfig& c = sim_.config_;
    ++step_;
    if (transient_) {
      time_s_ = step_ * c.gas.dt_s;
      output_due_ = c.output.interval_s > 0.0 && time_s_ + 1e-12 >= next_output_time_;
      if (output_due_) next_output_time_ += c.output.interval_s;
    } else {
      output_due_ = c.output.every > 0 && step_ % c.output.every == 0;
    }
    output_label_ = "step_" + std::to_string(step_);
    graph_->run(step_);
    result.steps = step_;
    result.simulated_time_s = time_s_;
    result.continuity_residual = last_iteration_.mass_residual;
    result.trouble = numerical_trouble(c.grid, sim_.gas_->state(), velocity_limit_, step_);
    if (!result.trouble.empty()) {
      sim_.gas_->restore_time_step();  // transient: the step's start; steady: the previous iterate
      update_beta(*sim_.gas_, sim_.drag_law_, sim_.fpm_, sim_.particle_fraction_,
                  sim_.sphere_fraction_, nullptr, sim_.beta_);
      if (writes) on_output_(sim_, step_ - 1, time_s_, "last_good");
      return false;
    }
    result.monitor_history.push_back(monitor_);
    if (on_progress_)
      on_progress_(Progress{step_, time_s_, last_iteration_.mass_residual, monitor_, max_steps_,
                            rc_.end_time_s});
    if (!transient_ && steady_.add(monitor_, last_iteration_.mass_residual))
      result.converged = true;
    return true;
  }
  double time_s() const override { return time_s_; }
  double step_s() const override { return transient_ ? sim_.config_.gas.dt_s : 0.0; }
  bool finished() const override { return result.converged || step_ >= max_steps_; }

  std::vector<std::pair<std::string, double>> seconds() const { return graph_->seconds(); }
  void write_final() { on_output_(sim_, result.steps, time_s_, "final"); }
  int last_written_step = -1;
  bool writes = false;
  RunResult result;
  std::vector<std::vector<FluidLoad>> force_history;

 private:
  std::unique_ptr<StepGraph> build_graph();

  Simulation& sim_;
  const RunConfig& rc_;
  const bool transient_;
  OutputHook on_output_;
  ProgressHook on_progress_;
  SteadyConvergence steady_;
  std::unique_ptr<StepGraph> graph_;
  GasIteration last_iteration_;
  CellExchange exchange_;
  int step_ = 0, max_steps_ = 0;
  double time_s_ = 0.0, monitor_ = 0.0, velocity_limit_ = 0.0, next_output_time_ = 0.0;
  bool output_due_ = false;
  std::string output_label_;
};

// The plan's step stages: β → gas → exchange → sphere forces → monitor → output.
std::unique_ptr<StepGraph> Simulation::Run::build_graph() {
  Simulation& s = sim_;
  const Grid& g = s.config_.grid;
  std::vector<StepGraph::Body> bodies;
  bodies.push_back({stage::beta, [&] {
                      update_beta(*s.gas_, s.drag_law_, s.fpm_, s.particle_fraction_,
                                  s.sphere_fraction_, nullptr, s.beta_);
                    }});
  bodies.push_back({stage::gas, [&] {
                      if (!transient_) {
                        last_iteration_ = s.gas_->iterate(s.void_fraction_, s.beta_, nullptr);
                        return;
                      }
                      s.gas_->begin_time_step(s.void_fraction_);
                      last_iteration_ =
                          advance_gas(*s.gas_, s.drag_law_, s.fpm_, s.particle_fraction_,
                                      s.sphere_fraction_, nullptr, s.void_fraction_, s.beta_,
                                      rc_.outer_iterations, rc_.tolerance)
                              .last;
                    }});
  if (s.plan_.has(stage::exchange))
    bodies.push_back(
        {stage::exchange, [&] { cell_exchange(*s.gas_, s.void_fraction_, s.beta_, exchange_); }});
  if (s.plan_.has(stage::sphere_forces))
    bodies.push_back(
        {stage::sphere_forces, [&] {
           tbb::parallel_for(std::size_t(0), s.config_.spheres.size(), [&](std::size_t j) {
             SphereMotion motion;  // fixed
             motion.centre_m = s.config_.spheres[j].position_m;
             force_history[j].push_back(
                 sphere_load(g, exchange_, s.sphere_cells_[j], motion, s.fpm_.fictitious_fraction));
           });
         }});
  bodies.push_back({stage::monitor, [&] {
                      if (!s.config_.spheres.empty()) {
                        monitor_ = force_history[0].back().force_N[2];
                        return;
                      }
                      double sum = 0.0;  // the inlet layer's mean pressure
                      for (int j = 0; j < g.n[1]; ++j)
                        for (int i = 0; i < g.n[0]; ++i)
                          sum += s.gas_->state().pressure_Pa[g.cell(i, j, 0)];
                      monitor_ = sum / (double(g.n[0]) * g.n[1]);
                    }});
  if (s.plan_.has(stage::output))
    bodies.push_back({stage::output, [&] {
                        if (!output_due_ || !writes) return;
                        on_output_(s, step_, time_s_, output_label_);
                        last_written_step = step_;
                      }});
  return std::make_unique<StepGraph>(s.plan_.step, std::move(bodies), rc_.schedule, s.trace_);
}

RunResult Simulation::run(OutputHook on_output, ProgressHook on_progress, StopHook stop) {
  const auto t0 = std::chrono::steady_clock::now();
  const Grid& g = config_.grid;
  const RunConfig& rc = config_.run;
  const bool transient = config_.gas.transient;

  // ε must lie in (0, 1] before any flow is computed
  for (std::size_t c = 0; c < void_fraction_.size(); ++c)
    if (!(void_fraction_[c] > 0.0 && void_fraction_[c] <= 1.0)) {
      RunResult bad;
      bad.trouble = "void fraction " + std::to_string(void_fraction_[c]) +
                    " out of (0, 1] in cell " + std::to_string(c) +
                    ": particle fraction plus ε_fic α_s exceeds 1";
      return bad;
    }

  // initial state: uniform interstitial inflow, β from it, 1-D pressure estimate (or the gas at
  // rest with p = 0: the solver's own constructor state)
  update_beta(*gas_, drag_law_, fpm_, particle_fraction_, sphere_fraction_, nullptr, beta_);
  if (!rc.start_at_rest) gas_->initialise(void_fraction_, beta_);
  const double setup_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  Run run(*this, std::move(on_output), std::move(on_progress));
  RunResult& result = run.result;
  result.frozen_particles_removed = frozen_removed_;
  result.frozen_volume_clipped = frozen_clipped_;
  result.spheres.resize(config_.spheres.size());
  for (std::size_t s = 0; s < sphere_cells_.size(); ++s) {
    double v = 0.0;
    for (double f : sphere_cells_[s].fraction) v += f * g.cell_volume();
    result.spheres[s].volume_from_fractions_m3 = v;
  }
  StopRules rules;
  if (transient) rules.end_time_s = rc.end_time_s;
  rules.stop_requested = std::move(stop);
  const StopReason why = run_until_stop(run, rules);
  result.interrupted = why == StopReason::Signal;
  if (transient && why != StopReason::Trouble && !result.interrupted) result.converged = true;
  if (result.trouble.empty())
    result.continuity_residual = gas_->continuity_residual(void_fraction_);

  // time average of the force: steady, the last tenth of the iterations; transient, the window
  const double u0 = config_.gas.superficial_velocity_m_s;
  for (std::size_t s = 0; s < run.force_history.size(); ++s) {
    const auto& h = run.force_history[s];
    if (h.empty()) continue;
    std::size_t count = std::max<std::size_t>(h.size() / 10, 1);
    if (transient && rc.average_window_s > 0.0)
      count =
          std::clamp<std::size_t>(std::size_t(rc.average_window_s / config_.gas.dt_s), 1, h.size());
    Vec3 mean{0, 0, 0}, mean_torque{0, 0, 0};
    for (std::size_t m = h.size() - count; m < h.size(); ++m)
      for (int d = 0; d < 3; ++d) {
        mean[d] += h[m].force_N[d] / double(count);
        mean_torque[d] += h[m].torque_Nm[d] / double(count);
      }
    result.spheres[s].fluid_force_N = mean;
    result.spheres[s].fluid_torque_Nm = mean_torque;
    result.spheres[s].last_force_N = h.back().force_N;
    result.spheres[s].max_uz_inside_over_u0 = max_uz_fully_inside(*gas_, sphere_cells_[s]) / u0;
  }

  // bed pressure gradient between 10% and 25% of the bed height (plane means)
  {
    const double top = config_.bed.height_m > 0.0 ? config_.bed.height_m : g.box_m()[2];
    const int k1 = std::max(0, int(0.10 * top / g.cell_size_m));
    const int k2 = std::max(k1 + 1, int(0.25 * top / g.cell_size_m));
    auto plane_mean = [&](int k) {
      double s = 0.0;
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) s += gas_->state().pressure_Pa[g.cell(i, j, k)];
      return s / (double(g.n[0]) * g.n[1]);
    };
    if (k2 < g.n[2])
      result.bed_dpdz_Pa_m = (plane_mean(k1) - plane_mean(k2)) / ((k2 - k1) * g.cell_size_m);
  }

  std::vector<std::pair<std::string, double>> seconds = run.seconds();
  if (result.trouble.empty() && run.writes && run.last_written_step != result.steps) {
    const auto t = std::chrono::steady_clock::now();
    run.write_final();
    add_seconds(seconds,
                {{stage::output,
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count()}});
  }
  double setup_total = setup_s;  // the set-up stages (constructor) and the start state (here)
  for (const auto& t : setup_seconds_) setup_total += t.second;
  result.timings_s.emplace_back("setup", setup_total);
  for (const auto& [id, sec] : setup_seconds_) result.timings_s.emplace_back("setup." + id, sec);
  for (const auto& t : seconds) result.timings_s.push_back(t);
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::move(result);
}

}  // namespace fictio
