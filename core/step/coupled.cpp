#include "core/step/coupled.hpp"

#include <tbb/blocked_range.h>
#include <tbb/flow_graph.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/dem/packing.hpp"
#include "core/step/simulation.hpp"

namespace fictio {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
constexpr double kPi = 3.14159265358979323846;

// Solved faces of cell index i along a direction with n cells: the low face (i ≥ 1) and the high
// face (i + 1 ≤ n − 1, or the outlet plane for z).
struct SolvedFaces {
  bool lo, hi;
  int count() const { return int(lo) + int(hi); }
};
SolvedFaces solved_faces(int i, int n, bool outlet_direction) {
  return {i >= 1, i + 1 <= n - 1 || outlet_direction};
}
}  // namespace

struct CoupledSimulation::Graph {
  tbb::flow::graph g;
  tbb::flow::broadcast_node<tbb::flow::continue_msg> start{g};
  std::vector<std::unique_ptr<tbb::flow::continue_node<tbb::flow::continue_msg>>> nodes;
  std::vector<std::string> names;
  tbb::flow::continue_node<tbb::flow::continue_msg>& add(const std::string& name,
                                                         std::function<void()> body) {
    nodes.push_back(std::make_unique<tbb::flow::continue_node<tbb::flow::continue_msg>>(
        g, [body](const tbb::flow::continue_msg&) { body(); }));
    names.push_back(name);
    return *nodes.back();
  }
};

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
    kappa_[d].assign(nc, 0.0), cell_gas_velocity_[d].assign(nc, 0.0),
        cell_pressure_gradient_[d].assign(nc, 0.0);
  }
  contact_sum_.assign(dem_->spheres().size(), dem::V3{});

  // initial state: fractions of the loaded solids, uniform inflow, 1-D pressure estimate
  deposit();
  subdivide();
  fractions();
  gas_->initialise(void_fraction_, beta_);
  gas_->set_superficial_velocity(inflow_now());
  fractions();  // β with the initial gas velocity

  graph_ = std::make_unique<Graph>();
  Graph& G = *graph_;
  auto timed = [](double& slot, std::function<void()> f) {
    return [&slot, f] {
      const auto t0 = Clock::now();
      f();
      slot += since(t0);
    };
  };
  auto& n_deposit = G.add(node::deposit, timed(timings_.deposit, [this] { deposit(); }));
  auto& n_fractions = G.add(node::fractions, timed(timings_.fractions, [this] { fractions(); }));
  auto& n_gas = G.add(node::gas, timed(timings_.gas, [this] { gas_step(); }));
  auto& n_forces = G.add(node::forces, timed(timings_.forces, [this] { forces(); }));
  auto& n_dem = G.add(node::dem, timed(timings_.dem, [this] { dem_substeps(); }));
  auto& n_monitor = G.add(node::monitor, timed(timings_.monitor, [this] { monitor(); }));
  tbb::flow::make_edge(G.start, n_deposit);
  tbb::flow::make_edge(n_deposit, n_fractions);
  if (!dem_->spheres().empty()) {
    auto& n_sub = G.add(node::subdivision, timed(timings_.subdivision, [this] { subdivide(); }));
    tbb::flow::make_edge(G.start, n_sub);
    tbb::flow::make_edge(n_sub, n_fractions);
  }
  tbb::flow::make_edge(n_fractions, n_gas);
  if (config_.overlap_dem_with_gas) {  // DEM beside the gas; forces once both are done
    tbb::flow::make_edge(n_fractions, n_dem);
    tbb::flow::make_edge(n_gas, n_forces);
    tbb::flow::make_edge(n_dem, n_forces);
    tbb::flow::make_edge(n_forces, n_monitor);
  } else {
    tbb::flow::make_edge(n_gas, n_forces);
    tbb::flow::make_edge(n_forces, n_dem);
    tbb::flow::make_edge(n_dem, n_monitor);
  }
  if (config_.overlap_dem_with_gas) {  // forces of the initial gas field for the first sub-steps
    snapshot_solids();
    forces();
  }
}

void CoupledSimulation::snapshot_solids() {
  const dem::ParticleStore& p = dem_->particles();
  snap_position_ = p.position;
  snap_velocity_ = p.velocity;
  snap_id_ = p.id;
  snap_spheres_ = dem_->spheres();
}

CoupledSimulation::~CoupledSimulation() = default;

std::vector<std::string> CoupledSimulation::modules() const {
  return coupled_modules(!dem_->spheres().empty());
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
}

// ε_sj by subdivision at the spheres' current positions [Eq. 18]
void CoupledSimulation::subdivide() {
  const auto& spheres = dem_->spheres();
  sphere_cells_.resize(spheres.size());
  for (std::size_t s = 0; s < spheres.size(); ++s)
    sphere_cells_[s] = sphere_cells(
        grid(), SphereShape{spheres[s].position.array(), spheres[s].radius}, config_.subdivisions);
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
  update_beta(*gas_, drag_law_, config_.fpm, particle_fraction_, sphere_fraction_, &solid_, beta_);
  if (config_.overlap_dem_with_gas && graph_) snapshot_solids();
}

void CoupledSimulation::gas_step() {
  record_ = StepRecord{};
  gas_->set_superficial_velocity(inflow_now());
  GasIteration it;
  int n = 0;
  for (; n < config_.outer_iterations; ++n) {
    if (n > 0)
      update_beta(*gas_, drag_law_, config_.fpm, particle_fraction_, sphere_fraction_, &solid_,
                  beta_);
    it = gas_->iterate(void_fraction_, beta_, &solid_);
    if (n + 1 >= 2 && it.mass_residual < config_.tolerance) {
      ++n;
      break;
    }
  }
  record_.outer_iterations = n;
  record_.continuity_residual = gas_->continuity_residual(void_fraction_);
  const std::string t =
      numerical_trouble(grid(), gas_->state(), config_.velocity_limit_m_s, int(steps_ + 1));
  if (!t.empty()) {
    gas_->restore_time_step();  // the gas as the step began, and its β: the last good state
    update_beta(*gas_, drag_law_, config_.fpm, particle_fraction_, sphere_fraction_, &solid_,
                beta_);
    trouble_in_gas_ = !config_.overlap_dem_with_gas;  // overlapped, the solids have moved on
    trouble_ =
        t + " (gas step " + std::to_string(steps_ + 1) + ", t = " + std::to_string(time_s_) + " s)";
  }
}

// The exchange of the header: κ_c, ũ_c and ∇p_c per cell and direction, then particles and spheres.
void CoupledSimulation::forces() {
  if (!trouble_.empty()) return;
  const Grid& g = grid();
  const std::size_t nc = g.cell_count();
  const double V = g.cell_volume(), h = g.cell_size_m;
  const auto& vel = gas_->state().velocity;
  const Field& p = gas_->state().pressure_Pa;
  const double eps_fic = config_.fpm.fictitious_fraction;
  // per cell and direction: κ (per unit solids volume), ũ, ∇p (cells without a solved face in a
  // direction keep the 0 they were sized with: that set depends only on the grid)
  auto& kappa = kappa_;
  auto& gas_u = cell_gas_velocity_;
  auto& grad_p = cell_pressure_gradient_;
  tbb::parallel_for(0, g.n[2], [&](int k) {
    for (int j = 0; j < g.n[1]; ++j)
      for (int i = 0; i < g.n[0]; ++i) {
        const std::size_t c = g.cell(i, j, k);
        const int ijk[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) {
          const SolvedFaces sf = solved_faces(ijk[d], g.n[d], d == 2);
          int up[3] = {i, j, k};
          up[d] += 1;
          const std::size_t f_lo = g.face(d, i, j, k), f_hi = g.face(d, up[0], up[1], up[2]);
          double gp_sum = 0.0;
          if (sf.lo) {
            int dn[3] = {i, j, k};
            dn[d] -= 1;
            gp_sum += (p[c] - p[g.cell(dn[0], dn[1], dn[2])]) / h;
          }
          if (sf.hi) {
            const bool outlet = d == 2 && k == g.n[2] - 1;
            gp_sum +=
                outlet ? (0.0 - p[c]) / (0.5 * h) : (p[g.cell(up[0], up[1], up[2])] - p[c]) / h;
          }
          const int count = sf.count();
          if (count == 0) continue;
          // ũ over both faces: a boundary face (the inlet's u0/ε, a wall's 0) counts too, so
          // that the solids of a boundary cell feel the drag of the whole cell volume
          gas_u[d][c] = 0.5 * (vel[d][f_lo] + vel[d][f_hi]);
          grad_p[d][c] = gp_sum / count;
          const double solids = 1.0 - void_fraction_[c];
          kappa[d][c] = solids > 0.0 ? beta_[c] / solids : 0.0;
        }
      }
  });

  // what the gas received over whole cells, Σ_c β_c V (U_c − ũ_c); of it, the boundary faces'
  // halves ½V β_c (U_c − u_f) went to the inlet and the walls, the rest to the gas equations
  dem::V3 gas_gain, boundary_gain;
  for (int d = 0; d < 3; ++d) {
    double s = 0.0;
    for (std::size_t c = 0; c < nc; ++c) {
      if (beta_[c] == 0.0) continue;
      s += beta_[c] * V * (solid_.u[d][c] - gas_u[d][c]);
    }
    boundary_gain[d] = boundary_share(d);
    gas_gain[d] = s - boundary_gain[d];
  }

  // particles [Eq. 25], at the state the gas step saw (overlap: the snapshot, mapped by id)
  dem::ParticleStore& ps = dem_->particles();
  const std::size_t N = ps.size();
  const bool lagged = config_.overlap_dem_with_gas;
  const dem::V3* const pos = lagged ? snap_position_.data() : ps.position.data();
  const dem::V3* const pvel = lagged ? snap_velocity_.data() : ps.velocity.data();
  if (lagged) {
    index_of_id_.resize(N);
    for (std::size_t i = 0; i < N; ++i) index_of_id_[ps.id[i]] = std::uint32_t(i);
  }
  dem::V3 solids_gain = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, N, 2048), dem::V3{},
      [&](const auto& r, dem::V3 acc) {
        for (std::size_t q = r.begin(); q < r.end(); ++q) {
          const std::size_t i =
              lagged ? index_of_id_[snap_id_[q]] : q;  // where the particle is now
          const double vp = 4.0 / 3.0 * kPi * ps.radius[i] * ps.radius[i] * ps.radius[i];
          const CicStencil st = cic_stencil(g, pos[q]);
          dem::V3 drag, pressure;
          for (int m = 0; m < 8; ++m) {
            const double w = st.weight[m];
            if (w == 0.0) continue;
            const std::size_t c = st.cell[m];
            const double share = deposit_share_[c];  // r_c
            for (int d = 0; d < 3; ++d) {
              drag[d] += w * share * vp * kappa[d][c] * (gas_u[d][c] - pvel[q][d]);
              pressure[d] -= w * vp * grad_p[d][c];
            }
          }
          ps.external_force[i] = drag + pressure;
          acc += drag;
        }
        return acc;
      },
      [](dem::V3 a, const dem::V3& b) { return a += b; });

  // spheres [Eqs. 27–28]
  auto& spheres = dem_->spheres();
  record_.spheres.resize(spheres.size());
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    dem::SphereBody& live = spheres[s];
    const dem::SphereBody& b = lagged ? snap_spheres_[s] : live;
    const SphereCells& sc = sphere_cells_[s];
    dem::V3 force, torque, drag_total;
    for (std::size_t m = 0; m < sc.size(); ++m) {
      const std::size_t c = sc.cell[m];
      const int i = int(c % g.n[0]), j = int((c / g.n[0]) % g.n[1]),
                k = int(c / (std::size_t(g.n[0]) * g.n[1]));
      const dem::V3 r = dem::V3(g.cell_centre(i, j, k)) - b.position;
      const dem::V3 v = b.velocity + cross(b.omega, r);
      const double vol = sc.fraction[m] * eps_fic * V;
      dem::V3 f;
      for (int d = 0; d < 3; ++d) {
        const double drag = vol * kappa[d][c] * (gas_u[d][c] - v[d]);
        drag_total[d] += drag;
        f[d] = drag - vol * grad_p[d][c];
      }
      force += f;
      torque += cross(r, f);
    }
    record_.spheres[s].fluid_force = force;
    record_.spheres[s].fluid_torque = torque;
    live.external_force =
        b.fixed ? dem::V3{} : force;  // a fixed sphere takes the load into its holder
    live.external_torque = b.fixed ? dem::V3{} : torque;
    solids_gain += drag_total;
  }
  exchange_ = {gas_gain, solids_gain, boundary_gain};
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
  if (!config_.overlap_dem_with_gas && !trouble_.empty())
    return;  // (overlapped it runs beside the gas)
  std::fill(contact_sum_.begin(), contact_sum_.end(), dem::V3{});
  // the second half kick of a sub-step fused with the first of the next (one pass, same bits)
  for (int s = 0; s < config_.dem_substeps; ++s) {
    if (s == 0)
      dem_->kick_drift();
    else
      dem_->kick_kick_drift();
    dem_->search();
    dem_->contact_forces();
    for (std::size_t b = 0; b < contact_sum_.size(); ++b)
      contact_sum_[b] += dem_->spheres()[b].force;
  }
  dem_->kick();
}

void CoupledSimulation::monitor() {
  if (!trouble_.empty()) return;
  ++steps_;
  time_s_ += config_.gas.dt_s;
  const Grid& g = grid();
  StepRecord& rec = record_;
  rec.step = steps_;
  rec.time_s = time_s_;
  rec.superficial_velocity_m_s = gas_->params().superficial_velocity_m_s;
  double pin = 0.0;
  for (int j = 0; j < g.n[1]; ++j)
    for (int i = 0; i < g.n[0]; ++i) pin += gas_->state().pressure_Pa[g.cell(i, j, 0)];
  rec.inlet_pressure_Pa = pin / (double(g.n[0]) * g.n[1]);
  rec.kinetic_energy_J = dem_->kinetic_energy();
  rec.min_void_fraction = *std::min_element(void_fraction_.begin(), void_fraction_.end());
  const auto& spheres = dem_->spheres();
  const double gnorm = norm(config_.dem.gravity);
  for (std::size_t s = 0; s < spheres.size(); ++s) {
    SphereState& st = rec.spheres[s];
    st.position = spheres[s].position;
    st.velocity = spheres[s].velocity;
    st.omega = spheres[s].omega;
    st.contact_force = (1.0 / config_.dem_substeps) * contact_sum_[s];
    st.weight_N = spheres[s].mass * gnorm;
  }
  // particles that ran away or left the box
  const dem::ParticleStore& ps = dem_->particles();
  const double vmax2 = config_.velocity_limit_m_s * config_.velocity_limit_m_s;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (!(norm2(ps.velocity[i]) < vmax2)) {
      std::ostringstream o;
      o << "numerical trouble at gas step " << steps_ << " (t = " << time_s_ << " s): particle "
        << ps.id[i] << " at (" << ps.position[i].x << ", " << ps.position[i].y << ", "
        << ps.position[i].z << ") m moves at " << norm(ps.velocity[i])
        << " m/s: probably too large a DEM time step for the contact stiffness (dem.dt) or too "
           "many "
           "sub-steps per gas step (time.dem_substeps) for the gas force";
      trouble_ = o.str();
      break;
    }
  if (trouble_.empty() && !(rec.min_void_fraction > 0.0)) {
    std::ostringstream o;
    o << "numerical trouble at gas step " << steps_ << ": void fraction " << rec.min_void_fraction
      << " out of range (0, 1]: particles overlap too much (contact stiffness) or pile into a "
         "sphere";
    trouble_ = o.str();
  }
  rec.phase = phase();
  // settling: the gas is off and the kinetic energy is low
  if (rec.phase == "settle") {
    if (settle_start_s_ < 0.0) settle_start_s_ = time_s_;
    const double n = double(std::max<std::size_t>(ps.size(), 1));
    if (time_s_ - settle_start_s_ >= config_.phases.settle_min_s &&
        rec.kinetic_energy_J / n < config_.phases.settle_ke_per_particle_J)
      settled_ = true;
  }
}

StepRecord CoupledSimulation::step() {
  if (!trouble_.empty()) return record_;
  gas_->begin_time_step(void_fraction_);  // old time level: this step's starting ε and u
  graph_->start.try_put(tbb::flow::continue_msg());
  graph_->g.wait_for_all();
  return record_;
}

}  // namespace fictio
