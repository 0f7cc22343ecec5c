// The monitor stage: the step's record (history.csv, the trajectories), the numerical guard and
// the settle rule.
#include <tbb/blocked_range.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/fractions/bed_measures.hpp"
#include "core/step/coupled.hpp"

namespace fictio {

void CoupledSimulation::monitor() {
  exchange_.solids_gain = particle_drag_ + sphere_drag_;
  if (!trouble_.empty()) return;
  clip_.max_share = std::max(clip_.max_share, clip_.last_share);
  clip_.share_sum += clip_.last_share;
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
  const BedMeasures bed = bed_measures(g, void_fraction_);
  rec.bed_surface_m = bed.surface_height_m, rec.bubble_fraction = bed.bubble_fraction;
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
  guard();
  rec.phase = phase();
  // settling: the gas is off and the kinetic energy is low
  if (rec.phase == "settle") {
    if (settle_start_s_ < 0.0) settle_start_s_ = time_s_;
    const double n = double(std::max<std::size_t>(dem_->particles().size(), 1));
    if (time_s_ - settle_start_s_ >= config_.phases.settle_min_s &&
        rec.kinetic_energy_J / n < config_.phases.settle_ke_per_particle_J)
      settled_ = true;
  }
}

// The numerical guard (scene keys guard.*): the first check that fails stops the run, with
// where it failed and its likely cause. (monitor() calls it only while there is no trouble.)
void CoupledSimulation::guard() {
  const Grid& g = grid();
  const auto& spheres = dem_->spheres();
  const dem::ParticleStore& ps = dem_->particles();
  const double vmax = config_.velocity_limit_m_s, vmax2 = vmax * vmax;
  auto fail = [&](const std::ostringstream& what) {
    trouble_ = "numerical trouble at gas step " + std::to_string(steps_) +
               " (t = " + std::to_string(time_s_) + " s): " + what.str();
  };
  // the first particle (lowest index) past the limit, in parallel
  const std::size_t too_fast = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, ps.size(), 16384), ps.size(),
      [&](const auto& r, std::size_t first) {
        for (std::size_t i = r.begin(); i < std::min(r.end(), first); ++i)
          if (!(norm2(ps.velocity[i]) < vmax2)) return i;
        return first;
      },
      [](std::size_t a, std::size_t b) { return std::min(a, b); });
  if (too_fast < ps.size()) {
    const std::size_t i = too_fast;
    std::ostringstream o;
    o << "particle " << ps.id[i] << " at (" << ps.position[i].x << ", " << ps.position[i].y << ", "
      << ps.position[i].z << ") m moves at " << norm(ps.velocity[i])
      << " m/s, faster than guard.max_speed = " << vmax
      << " m/s: probably too large a DEM time step for the contact stiffness (dem.dt) or too "
         "many sub-steps per gas step (time.dem_substeps) for the gas force";
    fail(o);
  }
  for (std::size_t s = 0; s < spheres.size() && trouble_.empty(); ++s)
    if (!(norm2(spheres[s].velocity) < vmax2)) {
      std::ostringstream o;
      o << "sphere " << s << " at (" << spheres[s].position.x << ", " << spheres[s].position.y
        << ", " << spheres[s].position.z << ") m moves at " << norm(spheres[s].velocity)
        << " m/s, faster than guard.max_speed = " << vmax
        << " m/s: probably a gas force too strong for its mass (gas.superficial_velocity, "
           "fpm.beta_inside_factor) or a contact too stiff for dem.dt";
      fail(o);
    }
  // (the contact-force pass flags a contact beyond the bound; the list is searched only then)
  if (trouble_.empty() && ps.size() > 0 && dem_->overlapped_beyond_bound()) {
    const dem::Overlap ov = dem_->max_overlap();
    const dem::V3& x = ps.position[ov.particle];
    std::ostringstream o;
    o << "a contact overlapped by more than guard.max_overlap = " << config_.max_overlap
      << " of its particle's radius in this gas step (the deepest now: particle "
      << ps.id[ov.particle] << " at (" << x.x << ", " << x.y << ", " << x.z << ") m overlaps "
      << (dem::is_particle(ov.other) ? "particle " + std::to_string(ps.id[ov.other])
          : dem::is_wall(ov.other)   ? "wall " + std::to_string(ov.other - dem::kWallTag)
                                     : "sphere " + std::to_string(ov.other - dem::kSphereTag))
      << " by " << ov.ratio
      << " of its radius): probably contacts too soft for the speeds of impact "
         "(contact.*.stiffness_normal) or too large a DEM time step (dem.dt)";
    fail(o);
  }
  const double eps_min = config_.min_void_fraction;
  for (std::size_t c = 0; c < void_fraction_.size() && trouble_.empty(); ++c) {
    const double e = void_fraction_[c];
    if (e >= eps_min && e > 0.0 && e <= 1.0 + 1e-12) continue;  // (NaN fails)
    const int i = int(c % std::size_t(g.n[0])),
              j = int(c / std::size_t(g.n[0]) % std::size_t(g.n[1])),
              k = int(c / (std::size_t(g.n[0]) * std::size_t(g.n[1])));
    const Vec3 x = g.cell_centre(i, j, k);
    std::ostringstream o;
    o << "void fraction " << e << " in cell (" << i << ", " << j << ", " << k << ") at (" << x[0]
      << ", " << x[1] << ", " << x[2] << ") m, outside [guard.min_void_fraction = " << eps_min
      << ", 1]: ";
    if (!std::isfinite(e))
      o << "a particle's or a sphere's state is not finite";
    else if (e > 1.0)
      o << "negative solids volume: a particle outside the box (dem.walls)";
    else if (sphere_fraction_[c] > 0.0)
      o << "particles pile into a sphere's cells (bed.max_particle_fraction; ε inside a sphere is "
           "1 - fpm.eps_fic)";
    else
      o << "particles overlap too much: contacts too soft for the weight and the gas force "
           "(contact.*.stiffness_normal)";
    fail(o);
  }
  const double ke = record_.kinetic_energy_J / double(std::max<std::size_t>(ps.size(), 1));
  if (trouble_.empty() && ps.size() > 0 && !(ke <= config_.max_kinetic_energy_per_particle_J)) {
    std::ostringstream o;
    o << "the solids' kinetic energy per particle " << ke
      << " J is above guard.max_kinetic_energy_per_particle = "
      << config_.max_kinetic_energy_per_particle_J
      << " J: the solids gain energy, probably too large a DEM time step for the contact "
         "stiffness (dem.dt) or too strong a gas force (gas.superficial_velocity, "
         "fpm.beta_inside_factor)";
    fail(o);
  }
}

}  // namespace fictio
