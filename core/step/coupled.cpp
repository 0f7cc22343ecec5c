#include "core/step/coupled.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cassert>
#include <cstring>
#include <stdexcept>

#include "core/dem/packing.hpp"
#include "core/step/gas_stage.hpp"
#include "core/step/simulation.hpp"

namespace fictio {

namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

CoupledSimulation::CoupledSimulation(CoupledConfig config, dem::ParticleStore particles,
                                     std::vector<dem::SphereBody> spheres)
    : config_(std::move(config)), drag_law_(make_drag_law(config_.drag_law)) {
  if (config_.dem_substeps < 1) throw std::invalid_argument("dem_substeps must be >= 1");
  config_.gas.transient = true;
  config_.gas.dt_s = config_.dem_substeps * config_.dem.dt_s;
  const Grid& g = config_.grid;
  const std::size_t nc = g.cell_count();
  gas_ = std::make_unique<GasSolver>(g, config_.gas);
  dem_ = std::make_unique<dem::DemSolver>(config_.dem, std::move(particles), std::move(spheres));
  dem_->set_overlap_bound(config_.max_overlap);
  dem_->particles().external_force.assign(dem_->particles().size(), dem::V3{});
  initial_bed_height_m_ = dem::measure_bed(*dem_).bed_height_m;
  initial_bulk_density_kg_m3_ =
      dem::bulk_density(dem_->particles(), config_.dem.domain.box, initial_bed_height_m_);
  particle_fraction_.assign(nc, 0.0);
  particle_fraction_raw_.assign(nc, 0.0);
  deposit_share_.assign(nc, 0.0);
  sphere_fraction_.assign(nc, 0.0);
  void_fraction_.assign(nc, 1.0);
  beta_.assign(nc, 0.0);
  for (int d = 0; d < 3; ++d) {
    particle_velocity_[d].assign(nc, 0.0), solid_.u[d].assign(nc, 0.0);
  }
  contact_sum_.assign(dem_->spheres().size(), dem::V3{});
  const auto& radius = dem_->particles().radius;  // several sizes: [Eq. 22] with the local d_32
  if (std::any_of(radius.begin(), radius.end(), [&](double r) { return r != radius[0]; }))
    particle_sauter_.assign(nc, 0.0), config_.fpm.local_diameter = &particle_sauter_;

  // initial state: fractions of the loaded solids, uniform inflow, 1-D pressure estimate
  deposit();
  subdivide(false);
  fractions();
  gas_->initialise(void_fraction_, beta_);
  gas_->set_superficial_velocity(inflow_now());
  fractions();  // β with the initial gas velocity

  plan_ = make_plan(plan_scene(config_, dem_->spheres()));
  build_graphs();
}

void CoupledSimulation::set_output(std::function<void(const StepRecord&)> write, bool isosurface) {
  output_ = std::move(write);
  plan_ = make_plan(plan_scene(config_, dem_->spheres(), bool(output_), isosurface));
  build_graphs();
}

PlanScene plan_scene(const CoupledConfig& c, const std::vector<dem::SphereBody>& spheres,
                     bool output, bool isosurface) {
  PlanScene s;
  s.solids = PlanScene::Solids::Dem;
  s.gas = PlanScene::Gas::Transient;
  s.coupling = !c.overlap_dem_with_gas ? PlanScene::Coupling::Sequential
               : c.overlap_correction  ? PlanScene::Coupling::ExplicitCorrected
                                       : PlanScene::Coupling::Explicit;
  for (const auto& b : spheres) ++(b.fixed ? s.fixed_spheres : s.moving_spheres);
  s.ideal_bed_too = c.ideal_bed_fraction > 0.0;
  s.output = output;
  s.isosurface = output && isosurface;
  return s;
}

// The plan's stages with their bodies: the first (sequential) step's graph where the plan has
// one, each step's graph, and the DEM sub-step's.
void CoupledSimulation::build_graphs() {
  auto bodies = [this] {
    std::vector<StepGraph::Body> b{
        {stage::deposit, [this] { deposit(); }},
        {stage::fractions, [this] { fractions(); }},
        {stage::gas, [this] { gas_step(); }},
        {stage::exchange, [this] { cell_exchange_stage(); }},
        {stage::particle_forces, [this] { particle_forces(); }},
        {stage::dem, [this] { dem_substeps(); }},
        {stage::monitor, [this] { monitor(); }},
    };
    if (plan_.has(stage::output))
      b.push_back({stage::output, [this] {
                     if (trouble_.empty() && output_) output_(record_);
                   }});
    if (plan_.in_step(stage::subdivision))  // moving spheres (fixed: at set-up)
      b.push_back({stage::subdivision, [this] { subdivide(true); }});
    if (plan_.has(stage::sphere_forces))
      b.push_back({stage::sphere_forces, [this] { sphere_forces(); }});
    return b;
  };
  auto for_stages = [&](const std::vector<Stage>& v) {
    return std::make_unique<StepGraph>(v, bodies(), config_.schedule, trace_);
  };
  graph_ = for_stages(plan_.step);
  if (!plan_.first_step.empty()) first_graph_ = for_stages(plan_.first_step);
  dem_steps_ = std::make_unique<DemSteps>(*dem_, plan_.substep, trace_, [this] {
    for (std::size_t b = 0; b < contact_sum_.size(); ++b)
      contact_sum_[b] += dem_->spheres()[b].force;
  });
}

void CoupledSimulation::set_trace(Trace* trace) {
  trace_ = trace;
  build_graphs();
}

std::vector<std::pair<std::string, double>> CoupledSimulation::timings() const {
  std::vector<std::pair<std::string, double>> t;
  if (first_graph_) add_seconds(t, first_graph_->seconds());
  add_seconds(t, graph_->seconds());
  for (const auto& [id, sec] : dem_steps_->seconds()) t.emplace_back("dem." + id, sec);
  return t;
}

void CoupledSimulation::snapshot_solids() {
  const dem::ParticleStore& p = dem_->particles();
  snap_position_ = p.position;
  snap_velocity_ = p.velocity;
  snap_id_ = p.id;
  snap_spheres_ = dem_->spheres();
}

CoupledSimulation::~CoupledSimulation() = default;

CoupledState CoupledSimulation::state() const {
  if (!trouble_.empty()) throw std::logic_error("no state to save after numerical trouble");
  return CoupledState{dem_->state(),
                      gas_->state(),
                      gas_->reference_mass_flux(),
                      gas_->params().superficial_velocity_m_s,
                      void_fraction_,
                      time_s_,
                      settle_start_s_,
                      steps_,
                      settled_,
                      clip_,
                      exchange_,
                      initial_bed_height_m_,
                      initial_bulk_density_kg_m3_};
}

void CoupledSimulation::restore(CoupledState s) {
  if (s.void_fraction.size() != grid().cell_count())
    throw std::invalid_argument("coupled state: its void fraction is not on this grid");
  for (std::size_t b = 0; b < s.dem.spheres.size() && b < dem_->spheres().size(); ++b)
    if (s.dem.spheres[b].fixed != dem_->spheres()[b].fixed)
      throw std::invalid_argument("coupled state: sphere " + std::to_string(b) +
                                  " is fixed in one and free in the other");
  dem_->restore(std::move(s.dem));
  gas_->restore(std::move(s.gas), s.gas_reference_mass_flux, s.superficial_velocity_m_s);
  void_fraction_ = std::move(s.void_fraction);
  time_s_ = s.time_s;
  settle_start_s_ = s.settle_start_s;
  steps_ = s.steps;
  settled_ = s.settled;
  clip_ = s.clip;
  exchange_ = s.exchange;
  initial_bed_height_m_ = s.initial_bed_height_m;
  initial_bulk_density_kg_m3_ = s.initial_bulk_density_kg_m3;
  if (dem_->particles().external_force.size() != dem_->particles().size())
    dem_->particles().external_force.assign(dem_->particles().size(), dem::V3{});
  subdivide(false);  // the fixed spheres' cells (the moving ones' are made again each step)
  trouble_.clear();
}

double CoupledSimulation::particle_volume_m3() const {
  const auto& r = dem_->particles().radius;
  double v = 0.0;
  for (double x : r) v += 4.0 / 3.0 * kPi * x * x * x;
  return v;
}

std::string CoupledSimulation::phase() const {
  const PhaseConfig& ph = config_.phases;
  if (time_s_ < ph.fluidize_s - 1e-12) return "fluidize";
  if (time_s_ < ph.gas_off_s() - 1e-12) return "defluidize";
  if (ph.settle_s <= 0.0 || settled_ || time_s_ >= ph.gas_off_s() + ph.settle_s - 1e-12)
    return "done";
  return "settle";
}

double CoupledSimulation::inflow_now() const {
  const PhaseConfig& ph = config_.phases;
  if (time_s_ >= ph.gas_off_s() - 1e-12) return 0.0;  // gas stopped
  const double u0 = config_.gas.superficial_velocity_m_s;
  if (time_s_ >= ph.fluidize_s - 1e-12)  // falling ramp: ramp_to back to u0 over ramp_down_s
    return ph.ramp_to_m_s + (u0 - ph.ramp_to_m_s) * (time_s_ - ph.fluidize_s) / ph.ramp_down_s;
  if (ph.ramp_to_m_s > 0.0 && ph.fluidize_s > 0.0)
    return u0 + (ph.ramp_to_m_s - u0) * time_s_ / ph.fluidize_s;
  return u0;
}

// ε_p, U_p by cloud-in-cell [docs/model.md §9; core/fractions/particle_deposit.hpp]
void CoupledSimulation::deposit() {
  const dem::ParticleStore& p = dem_->particles();
  deposit_particles(
      grid(), p.size(), [&](std::size_t i) { return p.position[i]; },
      [&](std::size_t i) { return 4.0 / 3.0 * kPi * p.radius[i] * p.radius[i] * p.radius[i]; },
      [&](std::size_t i) { return p.velocity[i]; }, deposit_work_, particle_fraction_raw_,
      &particle_velocity_);
  if (!particle_sauter_.empty())
    deposit_sauter_mean(
        grid(), p.size(), [&](std::size_t i) { return p.position[i]; },
        [&](std::size_t i) { return 4.0 / 3.0 * kPi * p.radius[i] * p.radius[i] * p.radius[i]; },
        [&](std::size_t i) { return 2.0 * p.radius[i]; }, deposit_work_, particle_sauter_);
}

// ε_sj by subdivision at the spheres' current positions [Eq. 18]: every sphere at set-up, the
// moving ones each step
void CoupledSimulation::subdivide(bool moving_only) {
  const auto& spheres = dem_->spheres();
  sphere_cells_.resize(spheres.size());
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    if (moving_only && spheres[s].fixed) continue;
    sphere_cells_[s] = sphere_cells(
        grid(), SphereShape{spheres[s].position.array(), spheres[s].radius}, config_.subdivisions);
  }
}

// ε [Eq. 8] with ε_p capped in sphere cells, U_FPM [Eqs. 15, 17], β_FPM [Eqs. 10–14, §6]
void CoupledSimulation::fractions() {
  const Grid& g = grid();
  const std::size_t nc = g.cell_count();
  std::fill(sphere_fraction_.begin(), sphere_fraction_.end(), 0.0);
  for (const auto& sc : sphere_cells_) add_sphere_fraction(sc, sphere_fraction_);
  // sphere velocity per cell: Σ_j ε_sj (V_j + ω_j × r) / α_s [Eq. 17]
  std::array<Field, 3>& us = solid_.u;
  for (int d = 0; d < 3; ++d) std::fill(us[d].begin(), us[d].end(), 0.0);
  const auto& spheres = dem_->spheres();
  for (std::size_t s = 0; s < sphere_cells_.size(); ++s) {
    const SphereCells& sc = sphere_cells_[s];
    const dem::SphereBody& b = spheres[s];
    for (std::size_t m = 0; m < sc.size(); ++m) {
      const std::size_t c = sc.cell[m];
      const int i = int(c % g.n[0]), j = int((c / g.n[0]) % g.n[1]),
                k = int(c / (std::size_t(g.n[0]) * g.n[1]));
      const dem::V3 r = dem::V3(g.cell_centre(i, j, k)) - b.position;
      const dem::V3 v = b.velocity + cross(b.omega, r);
      for (int d = 0; d < 3; ++d) us[d][c] += sc.fraction[m] * v[d];
    }
  }
  const double eps_fic = config_.fpm.fictitious_fraction, cap = config_.max_particle_fraction;
  tbb::parallel_for(std::size_t(0), nc, [&](std::size_t c) {
    const double alpha = std::min(sphere_fraction_[c], 1.0);
    const double raw_alpha = sphere_fraction_[c];
    sphere_fraction_[c] = alpha;
    double ep = particle_fraction_raw_[c];
    if (alpha > 0.0)
      ep = std::min(ep, cap * (1.0 - alpha));  // the kernel spreads particles into the sphere
    const double ideal = config_.ideal_bed_fraction > 0.0 &&
                                 g.cell_centre(0, 0, int(c / (std::size_t(g.n[0]) * g.n[1])))[2] <
                                     config_.ideal_bed_height_m
                             ? config_.ideal_bed_fraction * (1.0 - alpha)
                             : 0.0;  // at rest: U_p = 0
    deposit_share_[c] = particle_fraction_raw_[c] > 0.0 ? ep / particle_fraction_raw_[c] : 0.0;
    particle_fraction_[c] = ep + ideal;
    void_fraction_[c] = fpm_void_fraction(ep + ideal, alpha, eps_fic);
    const double fic = alpha * eps_fic, solid = ep + ideal + fic;
    for (int d = 0; d < 3; ++d) {
      const double u_sphere = raw_alpha > 0.0 ? us[d][c] / raw_alpha : 0.0;
      us[d][c] =
          solid > 0.0 ? (ep * particle_velocity_[d][c] + fic * u_sphere) / solid : 0.0;  // [Eq. 15]
    }
  });
  // the particle volume the cap hid from the gas in this step, as a share of all of it
  double raw = 0.0, clipped = 0.0;
  for (std::size_t c = 0; c < nc; ++c) {
    raw += particle_fraction_raw_[c];
    clipped += particle_fraction_raw_[c] * (1.0 - deposit_share_[c]);
  }
  clip_.last_share = raw > 0.0 ? clipped / raw : 0.0;
  update_beta(*gas_, drag_law_, config_.fpm, particle_fraction_, sphere_fraction_, &solid_, beta_);
  if (config_.overlap_dem_with_gas) snapshot_solids();  // the solids as this step's gas sees them
}

void CoupledSimulation::gas_step() {
  record_ = StepRecord{};
  gas_->set_superficial_velocity(inflow_now());
  const GasAdvance a =
      advance_gas(*gas_, drag_law_, config_.fpm, particle_fraction_, sphere_fraction_, &solid_,
                  void_fraction_, beta_, config_.outer_iterations, config_.tolerance);
  record_.outer_iterations = a.outer_iterations;
  record_.continuity_residual = gas_->continuity_residual(void_fraction_);
  const std::string t =
      numerical_trouble(grid(), gas_->state(), config_.velocity_limit_m_s, int(steps_ + 1));
  if (!t.empty()) {
    gas_->restore_time_step();  // the gas as the step began, and its β: the last good state
    update_beta(*gas_, drag_law_, config_.fpm, particle_fraction_, sphere_fraction_, &solid_,
                beta_);
    trouble_in_gas_ = !lagged_step_;  // explicit, the solids have moved on beside the gas
    trouble_ = t + " (gas step " + std::to_string(steps_ + 1) + ", t = " + std::to_string(time_s_) +
               " s; the coupled gas's bound is guard.max_speed = " +
               std::to_string(config_.velocity_limit_m_s) + " m/s)";
  }
}

// The exchange [core/fpm/exchange.hpp]: κ_c, ũ_c, ∇p_c per cell; what the gas received
// over whole cells, Σ_c β_c V (U_c − ũ_c), of which the boundary faces' halves
// ½V β_c (U_c − u_f) went to the inlet and the walls and the rest to the gas equations.
void CoupledSimulation::cell_exchange_stage() {
  if (!trouble_.empty()) return;
  cell_exchange(*gas_, void_fraction_, beta_, cell_exchange_, &deposit_share_);
  const std::size_t nc = grid().cell_count();
  const double V = grid().cell_volume();
  // one pass over the cells' lines, a sum per direction (each in the cells' order)
  double s[3] = {0.0, 0.0, 0.0};
  for (std::size_t c = 0; c < nc; ++c) {
    if (beta_[c] == 0.0) continue;
    for (int d = 0; d < 3; ++d)
      s[d] += beta_[c] * V * (solid_.u[d][c] - cell_exchange_.gas_velocity(d, c));
  }
  dem::V3 gas_gain, boundary_gain;
  for (int d = 0; d < 3; ++d) {
    boundary_gain[d] = boundary_share(d);
    gas_gain[d] = s[d] - boundary_gain[d];
  }
  exchange_.gas_gain = gas_gain;
  exchange_.boundary_gain = boundary_gain;
}

// Particles [Eq. 25], at the state the gas step saw (explicit: the snapshot, mapped by id).
// The sum of the drag is a deterministic reduction: the same bits at any thread count.
void CoupledSimulation::particle_forces() {
  if (!trouble_.empty()) return;
  const Grid& g = grid();
  const CellExchange& ex = cell_exchange_;
  dem::ParticleStore& ps = dem_->particles();
  const std::size_t N = ps.size();
  const bool lagged = config_.overlap_dem_with_gas;
  const dem::V3* const pos = lagged ? snap_position_.data() : ps.position.data();
  const dem::V3* const pvel = lagged ? snap_velocity_.data() : ps.velocity.data();
  if (lagged) {
    index_of_id_.resize(N);
    for (std::size_t i = 0; i < N; ++i) index_of_id_[ps.id[i]] = std::uint32_t(i);
  }
  // per cell, one 64-byte line: ũ (3), −∇p (3), r_c, κ_c [core/fpm/exchange.hpp]; a corner's
  // drag and pressure terms are then one 8-lane multiply-add (the same products and sums, in
  // the same order, as three scalar ones each)
  const std::array<bool, 3> active = ex.active;
  const ExchangeCell* const cells = ex.cells.data();
  const CicGrid cg(g);
  // explicit, corrected: what this step's forces add beyond the lagged ones the sub-steps held
  const bool correct = corrects_lag();
  assert(!correct || lagged);  // the stencils read the snapshot, not the positions corrected
  const dem::HeldAccelerationResponse held =
      dem::held_acceleration_response(config_.dem.dt_s, config_.dem_substeps);
  particle_drag_ = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, N, 2048), dem::V3{},
      [&](const auto& r, dem::V3 acc) {
        CicChunk chunk;  // the stencils, CicChunk::kSize particles at a time
        for (std::size_t q = r.begin(); q < r.end(); ++q) {
          const int k = int((q - r.begin()) % CicChunk::kSize);
          if (k == 0)
            chunk.find(cg, int(std::min<std::size_t>(CicChunk::kSize, r.end() - q)),
                       [&](int m) -> const dem::V3& { return pos[q + std::size_t(m)]; });
          const std::size_t i = lagged ? index_of_id_[snap_id_[q]] : q;  // where it is now
          const double ri = ps.radius[i], vp = 4.0 / 3.0 * kPi * ri * ri * ri;
          const dem::V3 up = pvel[q];  // copies: the loop below reads no store's target
          const CicStencil st = chunk.stencil(cg, k);
          const Lanes8 up_lanes{up[0], up[1], up[2], 0.0, 0.0, 0.0, 0.0, 0.0};
          Lanes8 sum{};  // drag (3), pressure force (3) [Eq. 25]
          for (int m = 0; m < 8; ++m) {
            const double w = st.weight[m];
            Lanes8 cell;  // (one aligned vector load)
            std::memcpy(&cell, &cells[st.cell[m]], sizeof cell);
            const double a = w * cell[6] * vp * cell[7], b = w * vp;  // w r_c V_p κ_c, w V_p
            const Lanes8 coef{a, a, a, b, b, b, 0.0, 0.0};
            // (a (ũ − u_p), b (−∇p)); 0 where w = 0 (the cells' data are finite)
            sum += coef * (cell - up_lanes);
          }
          dem::V3 drag{sum[0], sum[1], sum[2]};
          for (int d = 0; d < 3; ++d)
            if (!active[d]) drag[d] = 0.0;  // a direction the gas does not solve
          const dem::V3 f_new = drag + dem::V3{sum[3], sum[4], sum[5]};
          if (correct && ps.inv_mass[i] > 0.0) {  // (a fixed particle stays where it is)
            const dem::V3 a = (f_new - ps.external_force[i]) * ps.inv_mass[i];
            ps.velocity[i] += a * held.velocity_s;
            ps.position[i] += a * held.position_s2;
          }
          ps.external_force[i] = f_new;
          acc += drag;
        }
        return acc;
      },
      [](dem::V3 a, const dem::V3& b) { return a += b; });
}

// Spheres [Eqs. 27, 28]; a fixed sphere takes its load into its holder.
void CoupledSimulation::sphere_forces() {
  if (!trouble_.empty()) return;
  auto& spheres = dem_->spheres();
  const bool lagged = config_.overlap_dem_with_gas;
  record_.spheres.resize(spheres.size());
  sphere_drag_ = dem::V3{};
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    dem::SphereBody& live = spheres[s];
    const dem::SphereBody& b = lagged ? snap_spheres_[s] : live;
    SphereMotion motion;
    motion.centre_m = b.position.array();
    motion.velocity_m_s = b.velocity.array();
    motion.angular_velocity_rad_s = b.omega.array();
    Vec3 drag;
    const FluidLoad load = sphere_load(grid(), cell_exchange_, sphere_cells_[s], motion,
                                       config_.fpm.fictitious_fraction, &drag);
    record_.spheres[s].fluid_force = dem::V3(load.force_N);
    record_.spheres[s].fluid_torque = dem::V3(load.torque_Nm);
    if (corrects_lag() && !live.fixed) {  // as the particles'
      const dem::HeldAccelerationResponse held =
          dem::held_acceleration_response(config_.dem.dt_s, config_.dem_substeps);
      const dem::V3 a = (dem::V3(load.force_N) - live.external_force) * live.inv_mass();
      live.velocity += a * held.velocity_s;
      live.position += a * held.position_s2;
      live.omega +=
          (dem::V3(load.torque_Nm) - live.external_torque) * (live.inv_inertia() * held.velocity_s);
    }
    live.external_force = b.fixed ? dem::V3{} : dem::V3(load.force_N);
    live.external_torque = b.fixed ? dem::V3{} : dem::V3(load.torque_Nm);
    sphere_drag_ += dem::V3(drag);
  }
}

// Σ ½V β_c (U_c − u_f) over the faces along d that the gas equations do not solve: the inlet
// plane (z = 0) and the side walls (x, y = 0 and L).
double CoupledSimulation::boundary_share(int d) const {
  const Grid& g = grid();
  const auto& vel = gas_->state().velocity[d];
  const int a = (d + 1) % 3, b = (d + 2) % 3;  // the plane's two directions
  double s = 0.0;
  for (int side = 0; side < (d == 2 ? 1 : 2); ++side) {
    const int layer = side == 0 ? 0 : g.n[d] - 1, face_index = side == 0 ? 0 : g.n[d];
    for (int jb = 0; jb < g.n[b]; ++jb)
      for (int ja = 0; ja < g.n[a]; ++ja) {
        int cell[3], face[3];
        cell[d] = layer, face[d] = face_index;
        cell[a] = face[a] = ja;
        cell[b] = face[b] = jb;
        const std::size_t c = g.cell(cell[0], cell[1], cell[2]);
        s += 0.5 * g.cell_volume() * beta_[c] *
             (solid_.u[d][c] - vel[g.face(d, face[0], face[1], face[2])]);
      }
  }
  return s;
}

void CoupledSimulation::dem_substeps() {
  if (!lagged_step_ && !trouble_.empty()) return;  // (explicit, it runs beside the gas)
  std::fill(contact_sum_.begin(), contact_sum_.end(), dem::V3{});
  dem_->clear_overlap_flag();  // the guard's: any sub-step of this gas step
  dem_steps_->run(config_.dem_substeps, steps_ + 1);
}

StepRecord CoupledSimulation::step() {
  if (!trouble_.empty()) return record_;
  gas_->begin_time_step(void_fraction_);  // old time level: this step's starting ε and u
  // explicit coupling: the first step sequential, its DEM with the forces of a solved gas
  const bool first = steps_ == 0 && first_graph_;
  lagged_step_ = config_.overlap_dem_with_gas && !first;
  (first ? *first_graph_ : *graph_).run(steps_ + 1);
  return record_;
}

}  // namespace fictio
