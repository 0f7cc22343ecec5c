// The DEM step [docs/model.md §7, Eqs. 23–24 for particles, 26–27 for spheres; gas forces f_D
// (Eqs. 25, 28) enter through the external-force hook once the coupling exists].
//
// Velocity Verlet (kick–drift–kick, as LIGGGHTS `nve/sphere`), per body:
//   v ← v + (Δt/2) (F/m + g)          ω ← ω + (Δt/2) T/I          [Eqs. 23–24 / 26–27]
//   x ← x + Δt v                                                 (then F, T ← 0)
//   contact search  (only when max |x − x_rebuild| > skin/2)
//   contact forces  F, T from the linear spring–dash-pot–Coulomb law (contact_law.hpp)
//   v ← v + (Δt/2) (F/m + g)          ω ← ω + (Δt/2) T/I
// The dash-pot sees the half-step velocity, as in LIGGGHTS. The scheme is symplectic for
// conservative forces (e = 1, μ = 0): the energy error stays bounded, O((ω_n Δt)²).
// Fixed bodies (1/m = 0) do not move and feel no gravity.
//
// Race-free contact forces: the particle store is sorted by cell, so z-layer k of cells is
// one index range, and a pair owned by a particle of layer k touches only layers k and k+1.
// Tall beds are cut into slabs of whole layers, each swept in order by one task, all but their
// last layer first, then the last layers (which write into the next slab); shallow beds into
// blocks of a layer × a strip of cell rows, in four phases (dem_solver.cpp). Within a phase no
// two tasks write the same particle. Sphere forces from particle contacts go to per-task
// accumulators, then are summed. In the blocks' phases the next half kicks and drift of the
// particles can ride along (contact_forces(Then)): each cell row is integrated by the block
// that writes it last, right after it; no later block reads it.
#pragma once
#include <cstdint>
#include <vector>

#include "core/dem/block_graph.hpp"
#include "core/dem/bodies.hpp"
#include "core/dem/contact_law.hpp"
#include "core/dem/contact_search.hpp"

namespace fictio::dem {

struct DemParameters {
  Domain domain;
  WallSet walls{};              // laws per wall (enabled flags are domain.walls)
  ContactTable laws;            // particle–particle, particle–sphere, sphere–sphere
  V3 gravity{0.0, 0.0, -9.81};  // m/s²
  double dt_s = 7e-5;
  double skin_m = 1.15e-3;  // neighbour skin (0.5 d of the §8.3 bed, the scene default)
};

struct DemTimings {  // wall seconds per module
  double contact_search = 0.0, contact_forces = 0.0, integration = 0.0;
  long rebuilds = 0, steps = 0;
  long row_split_passes = 0;  // force passes whose blocks went to the threads by rows' halves
};

// The deepest overlap of any particle contact, as a share of the particle's radius (of the
// smaller one of a pair): δ / min(r_i, r_j) for a pair, δ / r_i against a sphere or a wall.
struct Overlap {
  double ratio = 0.0;        // 0 when nothing touches
  std::size_t particle = 0;  // its index in the store
  std::uint32_t other = 0;   // a particle index, kSphereTag + s or kWallTag + w
};

struct Energies {
  double kinetic_J = 0.0;    // ½ m v² + ½ I ω², particles and spheres
  double potential_J = 0.0;  // −m g·x
  double elastic_J = 0.0;    // ½ k_n δ² + ½ k_t |ξ|², every contact
  double total() const { return kinetic_J + potential_J + elastic_J; }
};

// One tangential spring of the neighbour list: particle id_a (ParticleStore::id) and id_b (a
// particle id, or kSphereTag + s, kWallTag + w), ξ as seen from a (ξ_ba = −ξ_ab) [m].
struct ContactHistory {
  std::uint32_t a, b;
  F3 xi;
};

// What a DEM run carries from one step to the next (a checkpoint holds it): the particles in
// their current order with their forces (the next first half kick uses them), the spheres, the
// neighbour list with its tangential springs, the rebuild references and flags, the
// sphere–sphere and sphere–wall springs, the time and the step and rebuild counts. Restoring
// it continues the run bit for bit.
struct DemState {
  ParticleStore particles;
  std::vector<SphereBody> spheres;
  NeighbourList list;
  std::vector<V3> x_ref, sphere_x_ref;
  std::vector<F3> ss_history, sw_history;
  bool need_rebuild = true;
  double time_s = 0.0;  // (the largest displacement and a uniform 1/m are found again)
  long steps = 0, rebuilds = 0;
  // "" when the state holds together (every array one entry per particle or sphere, ids
  // 0 … N − 1 each once, the neighbour list's offsets and ranges fitting, every entry naming
  // a particle, sphere or wall); else what does not. Whether it fits a solver's search grid
  // is DemSolver::restore's to check.
  std::string inconsistency() const;
};

class DemSolver {
 public:
  DemSolver(DemParameters params, ParticleStore particles, std::vector<SphereBody> spheres = {});

  void step();  // one full velocity-Verlet step
  // `steps` steps; the same as calling step() that often (bit for bit), but each second half
  // kick is fused with the next first half kick and drift: one pass over the particles, not two.
  void run(long steps);
  // The step's parts, in order (what the flow-graph nodes call):
  void kick_drift();  // first half kick, drift, zero F/T; tracks the displacement
  void search();      // rebuild the lists when the skin is used up
  // F, T of every contact. With `then`, the particles' part of the integration call that
  // follows (kick() or kick_kick_drift(), which must come next) runs inside the force tasks of
  // a shallow bed (the blocks), on each cell row once no other task writes it, while its lines
  // are still in cache; that call then integrates the spheres only. The same operations per
  // body: the same bits.
  enum class Then { nothing, kick, kick_kick_drift };
  void contact_forces(Then then = Then::nothing);
  void kick();             // second half kick
  void kick_kick_drift();  // kick() then kick_drift() in one pass (bit for bit the same)

  const ParticleStore& particles() const { return p_; }
  ParticleStore& particles() { return p_; }
  const std::vector<SphereBody>& spheres() const { return spheres_; }
  std::vector<SphereBody>& spheres() { return spheres_; }
  const NeighbourList& neighbours() const { return list_; }
  const DemParameters& parameters() const { return params_; }
  const ContactSearch& contact_search() const { return search_; }
  // Replace the laws (packing uses softer settling laws); walls keep enabled flags.
  void set_laws(const ContactTable& laws, const WallSet& walls);
  void force_rebuild() { need_rebuild_ = true; }

  double time_s() const { return time_s_; }
  const DemTimings& timings() const { return timings_; }
  void reset_timings() { timings_ = {}; }
  double kinetic_energy() const;
  Energies energies() const;
  Overlap max_overlap() const;  // over the neighbour list (the numerical guard)
  // The guard's cheap check, made in the contact-force pass: whether any contact overlapped by
  // more than `bound` of the particle's radius since the flag was last cleared.
  void set_overlap_bound(double bound) { overlap_bound_ = bound; }
  bool overlapped_beyond_bound() const { return too_deep_; }
  void clear_overlap_flag() { too_deep_ = false; }
  std::size_t bytes() const;  // heap bytes of particles, lists and cells
  // Whether the contact kernel prefetches its touching partners, and the lines ahead of the
  // partners' front (each decided by timing, below).
  bool kernel_prefetch() const { return (prefetch_setting_ & 1) != 0; }
  bool kernel_stream_prefetch() const { return (prefetch_setting_ & 2) != 0; }
  // Fixes both (no more trials): for tests and benchmarks (hints only, the same bits).
  void set_kernel_prefetch(bool partners, bool stream) {
    prefetch_setting_ = (partners ? 1 : 0) | (stream ? 2 : 0);
    prefetch_fixed_ = true;
  }

 private:
  void rebuild();
  void find_uniform_mass();
  void integrate(int kicks, bool drift);  // the three above
  // particles [i0, i1): `kicks` half kicks, then (drift) drift, F, T ← 0, with the constants of
  // a bed of one particle kind where it is one; returns the largest of `acc` and their squared
  // displacements since the rebuild
  double integrate_particles(std::size_t i0, std::size_t i1, int kicks, bool drift, double acc);
  DemParameters params_;
  ParticleStore p_;
  std::vector<SphereBody> spheres_;
  ContactSearch search_;
  NeighbourList list_;
  // per list entry: whether its spring may be set (the kernel's; for particle entries 0
  // guarantees ξ = 0, wall and sphere entries' bytes are not kept); written by each rebuild,
  // derived from the histories again after a restore or placed springs (stale)
  std::vector<std::uint8_t> spring_set_;
  bool spring_set_stale_ = true;
  // The kernel's prefetches, chosen by timing: the steps' passes (the set-up's, with no
  // integration to follow, not counted) take the four settings (bit 0: the touching partners,
  // bit 1: the stream ahead of their front) by turns in a window every kPrefetchPeriod passes:
  // kTimedTrials passes, 12 per setting, after kPrefetchWarmup untimed ones in the run's first
  // window (a run's first passes, its caches and threads warming, spread by 2× in the quick
  // scene, and the dense 50,000 bed's first 45 took 1.7× the later ones whatever the setting).
  // Each setting's 9 quickest are added to half its sum of the windows before, and the smallest
  // sum is kept: the choice follows the bed and the host (on one VM the dense 50,000 bed ran
  // fastest without prefetches while the host was fast, and 1.3× faster with both while it was
  // slow). One window at the start left the choice to chance on a noisy host; the windows cost
  // about a third of a per cent of the passes' time where a setting is 10 % slower.
  static constexpr std::uint64_t kPrefetchPeriod = 1024;
  static constexpr int kPrefetchWarmup = 64, kTimedTrials = 48;
  static constexpr int kTrialsPerSetting = kTimedTrials / 4;
  std::uint64_t kernel_passes_ = 0;  // the steps' passes
  bool prefetch_fixed_ = false;
  double prefetch_times_s_[4][kTrialsPerSetting] = {};
  double prefetch_quickest_s_[4] = {};
  int prefetch_setting_ = 1;
  std::vector<V3> x_ref_, sphere_x_ref_;
  std::vector<V3> sphere_acc_;               // per layer × sphere: force, torque
  std::vector<F3> ss_history_, sw_history_;  // sphere–sphere (S×S), sphere–wall (S×6)
  bool need_rebuild_ = true;
  double overlap_bound_ = 1e300;
  bool too_deep_ = false;
  double max_disp2_ = 0.0;
  // the particles' integration done inside the last contact-force pass (0 kicks: none yet),
  // its largest squared displacement (per task, then the largest)
  int fused_kicks_ = 0;
  bool fused_drift_ = false;
  std::vector<double> fused_disp2_;
  // the blocks' fused integration: per cell row, the block that writes it last (per list)
  std::vector<int> strip_of_row_, last_writer_;
  bool last_writer_stale_ = true;
  // the blocks' graph (per list and lane count)
  detail::BlockGraph block_graph_;
  bool block_graph_stale_ = true;
  double uniform_inv_mass_ = 0.0;     // > 0 when every particle has this 1/m (set at rebuild)
  double uniform_inv_inertia_ = 0.0;  // > 0 when, besides, every one has this 1/I
  double time_s_ = 0.0;
  DemTimings timings_;

 public:
  // Tangential histories of the neighbour list (entries with ξ ≠ 0), for restarts (.fbed).
  std::vector<ContactHistory> contact_histories() const;
  // Places histories into the list (after construction, before the first step): matched by
  // ids, either owner; a record naming no list entry is dropped. Recomputes the initial forces
  // with them. Returns how many were placed.
  std::size_t set_contact_histories(const std::vector<ContactHistory>& records);

  DemState state() const;
  // Continues from `s` (a state of a solver with the same parameters and bodies): throws
  // std::invalid_argument when its sizes disagree with each other or with the spheres.
  void restore(DemState s);
};

// What `steps` velocity-Verlet steps of `dt_s` (kick–drift–kick, as run() and the coupled
// step's sub-steps take them) add to a body's velocity and position per unit of an extra
// acceleration held over them: the kicks add n Δt a, the drifts
// Δt² a Σ_{k=1..n} (k − ½) = ½ (n Δt)² a.
struct HeldAccelerationResponse {
  double velocity_s, position_s2;
};
inline HeldAccelerationResponse held_acceleration_response(double dt_s, int steps) {
  const double span = steps * dt_s;
  return {span, 0.5 * span * span};
}

}  // namespace fictio::dem
