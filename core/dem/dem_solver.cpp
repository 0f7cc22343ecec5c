#include "core/dem/dem_solver.hpp"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cstring>
#include <numeric>
#include <stdexcept>

#include "core/dem/block_lanes.hpp"
#include "core/dem/contact_kernel.hpp"
#include "core/dem/integration.hpp"

namespace fictio::dem {

namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

}  // namespace

DemSolver::DemSolver(DemParameters params, ParticleStore particles, std::vector<SphereBody> spheres)
    : params_(std::move(params)), p_(std::move(particles)), spheres_(std::move(spheres)) {
  if (!(params_.dt_s > 0.0)) throw std::invalid_argument("DEM: dt must be > 0");
  double r_max = 0.0;
  for (double r : p_.radius) r_max = std::max(r_max, r);
  if (r_max <= 0.0) r_max = 1e-3;  // spheres only: any small cell will do
  for (int d = 0; d < 3; ++d)
    if (params_.domain.periodic[d])
      params_.domain.walls[2 * d] = params_.domain.walls[2 * d + 1] = false;
  search_.configure(params_.domain, params_.skin_m, r_max);
  const int species = params_.laws.species_count();
  if (species > 1)
    for (std::uint8_t t : p_.type)
      if (t >= species)
        throw std::invalid_argument("DEM: a particle of species " + std::to_string(t) +
                                    " in a bed of " + std::to_string(species) + " species");
  const std::size_t S = spheres_.size();
  ss_history_.assign(S * S, F3{});
  sw_history_.assign(S * kWalls, F3{});
  rebuild();
  contact_forces();
}

void DemSolver::set_laws(const ContactTable& laws, const WallSet& walls) {
  params_.laws = laws;
  params_.walls = walls;
}

void DemSolver::rebuild() {
  // x_ref_ is reset just below; the spring bytes come back set for the new list
  search_.rebuild(p_, spheres_, list_, &x_ref_, &spring_set_, !spring_set_stale_);
  spring_set_stale_ = false;
  x_ref_.resize(p_.size());  // x_ref_ = p_.position, in parallel (8 MB for the §8.3 bed)
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, p_.size(), 16384), [&](const auto& r) {
    std::copy(p_.position.begin() + std::ptrdiff_t(r.begin()),
              p_.position.begin() + std::ptrdiff_t(r.end()),
              x_ref_.begin() + std::ptrdiff_t(r.begin()));
  });
  sphere_x_ref_.resize(spheres_.size());
  for (std::size_t s = 0; s < spheres_.size(); ++s) sphere_x_ref_[s] = spheres_[s].position;
  need_rebuild_ = false;
  last_writer_stale_ = true;
  block_graph_stale_ = true;
  max_disp2_ = 0.0;
  find_uniform_mass();
  ++timings_.rebuilds;
}

// > 0: every particle has this 1/m and the same radius (a monodisperse bed)
void DemSolver::find_uniform_mass() {
  const std::size_t N = p_.size();
  uniform_inv_mass_ = uniform_inv_inertia_ = 0.0;
  if (N == 0) return;
  const double im0 = p_.inv_mass[0], r0 = p_.radius[0], ii0 = p_.inv_inertia[0];
  // in parallel: each range tells whether 1/m, r, and 1/I too, equal the first particle's
  const int same = tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, N, 16384), 3,
      [&](const auto& r, int acc) {
        for (std::size_t i = r.begin(); i < r.end() && acc > 0; ++i) {
          if (p_.inv_mass[i] != im0 || p_.radius[i] != r0) return 0;
          if (p_.inv_inertia[i] != ii0) acc = 1;
        }
        return acc;
      },
      [](int a, int b) { return std::min(a, b); });
  if (same >= 1) uniform_inv_mass_ = im0;
  // the same 1/I too (the integration's constant; the kernels need 1/m and r only)
  if (same == 3 && im0 > 0.0) uniform_inv_inertia_ = ii0;
}

// `kicks` half kicks with the current forces [Eqs. 23-24, 26-27], then (drift) the drift and the
// zeroing of F, T (integration.hpp for the particles; the same operations in the same order per
// body as separate passes, so bit for bit the same result).
double DemSolver::integrate_particles(std::size_t i0, std::size_t i1, int kicks, bool drift,
                                      double acc) {
  const detail::ParticleMotion motion{
      p_.position.data(),   p_.velocity.data(),
      p_.omega.data(),      p_.force.data(),
      p_.torque.data(),     p_.external_force.empty() ? nullptr : p_.external_force.data(),
      x_ref_.data(),        p_.inv_mass.data(),
      p_.inv_inertia.data()};
  const detail::KickDrift step{0.5 * params_.dt_s, params_.dt_s, params_.gravity, kicks, drift};
  const double uim = uniform_inv_mass_, uii = uniform_inv_inertia_;
  return uii > 0.0  // (set only when 1/m is uniform too)
             ? detail::integrate<true>(motion, i0, i1, uim, uii, step, acc)
             : detail::integrate<false>(motion, i0, i1, uim, uii, step, acc);
}

void DemSolver::integrate(int kicks, bool drift) {
  const auto t0 = Clock::now();
  const double h = 0.5 * params_.dt_s, dt = params_.dt_s;
  const V3 g = params_.gravity;
  const std::size_t N = p_.size();
  double m2 = 0.0;
  if (fused_kicks_ > 0) {  // the particles' part ran in the contact-force pass
    const bool match = fused_kicks_ == kicks && fused_drift_ == drift;
    fused_kicks_ = 0;
    if (!match)
      throw std::logic_error("DEM: the integration does not match the one the forces ran");
    for (double d2 : fused_disp2_) m2 = std::max(m2, d2);
  } else {
    m2 = tbb::parallel_reduce(
        tbb::blocked_range<std::size_t>(0, N, 4096), 0.0,
        [&](const auto& r, double acc) {
          return integrate_particles(r.begin(), r.end(), kicks, drift, acc);
        },
        [](double a, double b) { return std::max(a, b); });
  }
  for (std::size_t s = 0; s < spheres_.size(); ++s) {
    SphereBody& b = spheres_[s];
    if (!b.fixed) {
      for (int k = 0; k < kicks; ++k) {
        b.velocity += h * (b.inv_mass() * (b.force + b.external_force) + g);  // [Eq. 26]
        b.omega += (h * b.inv_inertia()) * (b.torque + b.external_torque);    // [Eq. 27]
      }
      if (drift) {
        b.position += dt * b.velocity;
        m2 = std::max(m2, norm2(b.position - sphere_x_ref_[s]));
      }
    }
    if (drift) b.force = {}, b.torque = {};
  }
  if (drift) {
    max_disp2_ = m2;
    time_s_ += dt;
  }
  timings_.integration += since(t0);
}

void DemSolver::kick_drift() { integrate(1, true); }
void DemSolver::kick() {
  integrate(1, false);
  ++timings_.steps;
}
void DemSolver::kick_kick_drift() {
  integrate(2, true);
  ++timings_.steps;
}

void DemSolver::search() {
  const auto t0 = Clock::now();
  const double half = 0.5 * params_.skin_m;
  if (need_rebuild_ || max_disp2_ > half * half) rebuild();
  timings_.contact_search += since(t0);
}

void DemSolver::step() {
  kick_drift();
  search();
  contact_forces(Then::kick);
  kick();
}

void DemSolver::run(long steps) {
  if (steps <= 0) return;
  kick_drift();
  search();
  for (long s = 1; s < steps; ++s) {
    contact_forces(Then::kick_kick_drift);
    kick_kick_drift();
    search();
  }
  contact_forces(Then::kick);
  kick();
}

void DemSolver::contact_forces(Then then) {
  if (fused_kicks_ > 0)  // the particles are a half step ahead until the integration call
    throw std::logic_error("DEM: contact forces again before the integration they ran");
  const auto t0 = Clock::now();
  const double dt = params_.dt_s;
  const Domain& dm = params_.domain;
  const bool periodic = dm.any_periodic();
  const ContactLaw& lpp = params_.laws(BodyKind::Particle, BodyKind::Particle);
  const ContactLaw& lps = params_.laws(BodyKind::Particle, BodyKind::Sphere);
  const std::size_t S = spheres_.size();
  const int layers = int(list_.layer_start.size()) - 1;
  const int ny = list_.rows_per_layer;
  const auto& ls = list_.layer_start;

  // Race-free tasks over contiguous particle ranges; both decompositions depend on the bed's
  // shape only, never on the thread count, so any thread count gives the same sums in the same
  // order. A pair owned in cell (x, y, k) touches cells (·, y-1..y+1, k..k+1) only (half stencil).
  //   Slabs (a bed of ≥ 2 kSlabs z-layers): kSlabs runs of whole layers, balanced by list
  //     entries. Phase 1 sweeps each slab but its last layer in order as one task: the writes
  //     stay inside the slab, and each particle's data come from memory about once per step
  //     (the layer above is still in cache when its particles become owners). Phase 2 runs the
  //     slabs' last layers, which write into the next slab's first: with ≥ 2 layers per slab no
  //     two write the same particle (z periodic: the last layer wraps onto layer 0).
  //   Blocks (shallow beds): z-layer k × a strip of rows [y0, y1); block (k, m) writes layers
  //     k, k+1 and rows [y0 − 1, y1]. With strips ≥ 2 rows wide, blocks of equal (k mod 2,
  //     m mod 2) never write the same particle: four phases (z periodic with an odd layer
  //     count: the last layer runs alone; y periodic: an even number of strips), run as a
  //     graph (block_graph.hpp). Each phase passes over the whole bed, which costs memory
  //     traffic once the bed leaves the caches.
  constexpr int kSlabs = 16;
  const bool wraps = dm.periodic[2] && layers > 1;
  int k0 = 0, k1 = std::max(layers, 0);  // the layers holding particles (all when z wraps)
  if (!wraps) {
    while (k0 < k1 && ls[k0 + 1] == ls[0]) ++k0;
    while (k1 > k0 && ls[k1 - 1] == ls[layers]) --k1;
  }
  const bool use_slabs = (k1 - k0) >= 2 * kSlabs;
  int strips = 1;
  if (ny >= 4) {
    strips = std::clamp(ny / 5, 2, ny / 2);  // about 8 strips of 5 rows in the §8.3 box
    if (dm.periodic[1] && strips % 2 == 1) --strips;
  }
  const int tasks = use_slabs ? 2 * kSlabs : std::max(layers, 0) * strips;
  sphere_acc_.assign(std::size_t(tasks) * S * 2, V3{});
  // after a restore or placed springs: set where ξ ≠ 0 (−0 counts); a rebuild sets them itself
  if (spring_set_stale_ || spring_set_.size() != list_.history.size()) {
    spring_set_.resize(list_.history.size());
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, spring_set_.size(), 16384),
                      [&](const auto& r) {
                        for (std::size_t k = r.begin(); k < r.end(); ++k) {
                          std::uint32_t bits[3];
                          std::memcpy(bits, &list_.history[k], sizeof bits);
                          spring_set_[k] = (bits[0] | bits[1] | bits[2]) != 0u;
                        }
                      });
    spring_set_stale_ = false;
  }

  detail::ContactKernel kern{
      p_.position.data(),
      p_.velocity.data(),
      p_.omega.data(),
      p_.force.data(),
      p_.torque.data(),
      p_.radius.data(),
      p_.inv_mass.data(),
      p_.type.data(),
      params_.laws.species_table(),
      list_.offset.data(),
      list_.other.data(),
      list_.history.data(),
      spring_set_.data(),
      &dm,
      &lpp,
      &lps,
      &params_.walls,
      spheres_.data(),
      dt,
      uniform_inv_mass_ > 0.0 ? lpp.damping(1.0 / (uniform_inv_mass_ + uniform_inv_mass_)) : 0.0,
      overlap_bound_,
      &too_deep_};
  if (lpp.damping_factor == 0.0) kern.gamma_pp = 0.0;
  // the prefetches (bit 0: the touching partners; bit 1: the stream ahead of their front): the
  // four settings by turns in a window of 48 passes every 1024, rotated so that each takes every
  // place in a gas step of 1, 2 or 4 sub-steps equally often (the place moves a pass's time by up
  // to 20 %; of 8 sub-steps, half the places), the first ones untimed, then the fastest by its
  // quickest three quarters (dem_solver.hpp)
  kern.n_particles = std::uint32_t(p_.size());
  if (uniform_inv_mass_ > 0.0)
    for (int wl = 0; wl < kWalls; ++wl)
      kern.gamma_wall[wl] = params_.walls[wl].particle_law.contact_damping(1.0 / uniform_inv_mass_);
  // (the set-up's passes, unfused, do not count: the trial times the steps' passes alike)
  const bool timed = then != Then::nothing && !prefetch_fixed_;
  const int window_pass = int(kernel_passes_ % kPrefetchPeriod);
  const int warmup = kernel_passes_ < kPrefetchPeriod ? kPrefetchWarmup : 0;
  const bool trial = timed && window_pass < warmup + kTimedTrials;
  const int setting = trial ? (window_pass + window_pass / 4) % 4 : prefetch_setting_;
  kern.prefetch = (setting & 1) != 0;
  kern.stream = (setting & 2) != 0;
  const auto t_kernel = trial ? Clock::now() : Clock::time_point{};
  const bool species = params_.laws.species_count() > 1;
  const bool uniform = uniform_inv_mass_ > 0.0 && !species;
  auto range_task = [&](int task, std::uint32_t i0, std::uint32_t i1) {
    if (i0 >= i1) return;
    V3* acc = S ? &sphere_acc_[std::size_t(task) * S * 2] : nullptr;
    if (species) {
      if (periodic)
        kern.run<true, false, true>(i0, i1, acc);
      else
        kern.run<false, false, true>(i0, i1, acc);
    } else if (periodic) {
      if (uniform)
        kern.run<true, true>(i0, i1, acc);
      else
        kern.run<true, false>(i0, i1, acc);
    } else {
      if (uniform)
        kern.run<false, true>(i0, i1, acc);
      else
        kern.run<false, false>(i0, i1, acc);
    }
  };
  auto run_tasks = [](std::size_t n, auto&& body) {  // one task each (simple_partitioner)
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, 1),
        [&](const auto& r) {
          for (std::size_t q = r.begin(); q < r.end(); ++q) body(q);
        },
        tbb::simple_partitioner());
  };

  // The integration that follows (then), in the blocks' phases: each cell row by the block
  // that writes it last, right after it, while the block's lines are in cache; every particle
  // once (the rows hold them all). The slabs' layers leave the caches before they are done
  // (tried per layer and per row: no gain, docs/dem-engine.md), so they keep their own pass.
  const int then_kicks = then == Then::nothing ? 0 : then == Then::kick ? 1 : 2;
  const bool then_drift = then == Then::kick_kick_drift;
  const bool fuse =
      then_kicks > 0 && !use_slabs && layers > 0 && ls[0] == 0 && ls[layers] == p_.size();
  fused_disp2_.assign(fuse ? std::size_t(tasks) : 0, 0.0);
  // (each task keeps its largest displacement in a local, stored once at its end)
  auto integrate_in_task = [&](double& d2, std::uint32_t i0, std::uint32_t i1) {
    if (i0 < i1) d2 = integrate_particles(i0, i1, then_kicks, then_drift, d2);
  };

  if (use_slabs) {
    std::array<int, kSlabs + 1> cut{};  // slab s: layers [cut[s], cut[s+1])
    cut[0] = k0, cut[kSlabs] = k1;
    const double e0 = list_.offset[ls[k0]], e1 = list_.offset[ls[k1]];
    for (int s = 1, k = k0; s < kSlabs; ++s) {
      const double target = e0 + (e1 - e0) * s / kSlabs;
      while (k < k1 && list_.offset[ls[k + 1]] < target) ++k;
      cut[s] = std::clamp(k + 1, cut[s - 1] + 2, k1 - 2 * (kSlabs - s));  // ≥ 2 layers each
    }
    run_tasks(kSlabs, [&](std::size_t s) { range_task(int(s), ls[cut[s]], ls[cut[s + 1] - 1]); });
    run_tasks(kSlabs, [&](std::size_t s) {
      range_task(kSlabs + int(s), ls[cut[s + 1] - 1], ls[cut[s + 1]]);
    });
  } else {
    const auto strip_row = [&](int m) { return int((long(ny) * m) / strips); };  // widths ≥ 2
    auto block_range = [&](int blk) {
      const int k = blk / strips, m = blk % strips;
      return std::pair<std::uint32_t, std::uint32_t>{
          list_.row_start[std::size_t(k) * ny + strip_row(m)],
          list_.row_start[std::size_t(k) * ny + strip_row(m + 1)]};
    };
    const bool odd_periodic = dm.periodic[2] && layers > 1 && layers % 2 == 1;
    const int zphases = odd_periodic ? 3 : 2;
    // the phases in order: the layer's parity (the last layer alone where z wraps an odd
    // count), then the strip's; the blocks of one phase never write the same particle
    const auto phase_of = [&](int blk) {
      const int k = blk / strips, m = blk % strips;
      const int zp = odd_periodic && k == layers - 1 ? 2 : k % 2;
      return 2 * zp + (strips >= 2 ? m % 2 : 0);
    };
    // Fused: per row (layer L, cell row y), the block that writes it last. Its writers are
    // the blocks of layers L − 1 and L whose strips hold row y − 1, y or y + 1: at most four,
    // each in a phase of its own (adjacent layers and adjacent strips alternate), so the last
    // is one block; after it no task reads the row (a block reads only rows it writes).
    const bool wrap_y = dm.periodic[1];
    auto row_index = [&](int L, int y) -> long {  // −1 outside the grid
      if (dm.periodic[2] && layers > 1) L = (L + layers) % layers;
      if (wrap_y) y = (y + ny) % ny;
      return L < 0 || L >= layers || y < 0 || y >= ny ? -1 : long(L) * ny + y;
    };
    if (fuse && last_writer_stale_) {  // (the list's, found again after each rebuild)
      strip_of_row_.resize(std::size_t(ny));
      for (int m = 0; m < strips; ++m)
        for (int y = strip_row(m); y < strip_row(m + 1); ++y) strip_of_row_[std::size_t(y)] = m;
      last_writer_.assign(std::size_t(layers) * ny, -1);
      for (int L = k0; L < k1; ++L)
        for (int y = 0; y < ny; ++y) {
          int best = -1;
          for (int dl = -1; dl <= 0; ++dl)
            for (int dy = -1; dy <= 1; ++dy) {
              const long w = row_index(L + dl, y + dy);
              if (w < 0) continue;
              const int blk = int(w / ny) * strips + strip_of_row_[std::size_t(w % ny)];
              const auto [i0, i1] = block_range(blk);
              if (i0 != i1 && (best < 0 || phase_of(blk) > phase_of(best))) best = blk;
            }
          last_writer_[std::size_t(L) * ny + y] = best;
        }
      last_writer_stale_ = false;
    }
    auto integrate_block_rows = [&](int blk) {  // the rows this block writes last
      const int k = blk / strips, m = blk % strips;
      const int y0 = strips == 1 ? 0 : strip_row(m) - 1,
                y1 = strips == 1 ? ny - 1 : strip_row(m + 1);
      double d2 = 0.0;
      for (int dl = 0; dl <= 1; ++dl) {
        long first = -1, end = -1;  // a run of adjacent rows [first, end), one range
        for (int y = y0; y <= y1 + 1; ++y) {
          const long r = y <= y1 ? row_index(k + dl, y) : -1;
          const bool mine = r >= 0 && last_writer_[std::size_t(r)] == blk;
          if (mine && r == end) {
            ++end;
            continue;
          }
          if (first >= 0)
            integrate_in_task(d2, list_.row_start[std::size_t(first)],
                              list_.row_start[std::size_t(end)]);
          first = mine ? r : -1, end = mine ? r + 1 : -1;
        }
      }
      fused_disp2_[std::size_t(blk)] = d2;
    };
    // The blocks as a graph in lanes, one per thread (block_graph.hpp), each phase's list cut
    // into the lanes' shares. Two threads share the particles at the border of their shares,
    // whose lines then travel between the cores: by layers (the lower layers first) unless the
    // bed is more than twice as wide in rows as it is tall in layers, where the border across
    // the rows is the shorter (the lower half of the strips first; a border between layers is
    // one layer deep, one across the rows two rows, and a second where y wraps). The halves
    // split evenly when each strip parity holds an even number of strips (the 50,000 bed's 8).
    // The order within a phase moves no sum (its blocks share no particle).
    const std::size_t threads =
        std::min(std::size_t(tbb::this_task_arena::max_concurrency()),
                 tbb::global_control::active_value(tbb::global_control::max_allowed_parallelism));
    const bool split_rows = strips >= 4 && ny > 2 * (k1 - k0) && threads > 1;
    if (split_rows) ++timings_.row_split_passes;
    if (block_graph_stale_ || block_graph_.lanes != int(threads)) {  // (per list and lanes)
      const auto half_of = [&](int blk) { return split_rows ? 2 * (blk % strips) / strips : 0; };
      std::vector<int> blocks, phases;  // the non-empty blocks (a bed fills few layers)
      for (int phase = 0; phase < 2 * zphases; ++phase)
        for (int half = 0; half < 2; ++half)
          for (int blk = k0 * strips; blk < k1 * strips; ++blk) {
            const auto [i0, i1] = block_range(blk);
            if (i0 != i1 && phase_of(blk) == phase && half_of(blk) == half)
              blocks.push_back(blk), phases.push_back(phase);
          }
      block_graph_ = detail::make_block_graph(blocks, phases, layers, strips,
                                              dm.periodic[2] && layers > 1, wrap_y, int(threads));
      block_graph_stale_ = false;
    }
    detail::run_block_graph(block_graph_, [&](std::size_t q) {
      const int blk = block_graph_.block[q];
      const auto [i0, i1] = block_range(blk);
      range_task(blk, i0, i1);
      if (fuse) integrate_block_rows(blk);
    });
  }
  if (fuse) fused_kicks_ = then_kicks, fused_drift_ = then_drift;
  if (trial) {
    // (each group of four passes takes every setting once)
    if (window_pass >= warmup)
      prefetch_times_s_[setting][(window_pass - warmup) / 4] = since(t_kernel);
    if (window_pass + 1 == warmup + kTimedTrials) {
      double best = 1e300;
      for (int k = 0; k < 4; ++k) {
        double* const t = prefetch_times_s_[k];
        std::sort(t, t + kTrialsPerSetting);
        prefetch_quickest_s_[k] =
            0.5 * prefetch_quickest_s_[k] + std::accumulate(t, t + kTrialsPerSetting * 3 / 4, 0.0);
        if (prefetch_quickest_s_[k] < best) best = prefetch_quickest_s_[k], prefetch_setting_ = k;
      }
    }
  }
  if (timed) ++kernel_passes_;
  for (int task = 0; task < tasks; ++task)
    for (std::size_t s = 0; s < S; ++s) {
      spheres_[s].force += sphere_acc_[(std::size_t(task) * S + s) * 2];
      spheres_[s].torque += sphere_acc_[(std::size_t(task) * S + s) * 2 + 1];
    }

  // sphere–sphere and sphere–wall (few bodies: serial, dense history tables)
  const ContactLaw& lss = params_.laws(BodyKind::Sphere, BodyKind::Sphere);
  for (std::size_t a = 0; a < S; ++a) {
    SphereBody& A = spheres_[a];
    for (std::size_t bi = a + 1; bi < S; ++bi) {
      SphereBody& B = spheres_[bi];
      F3& hist = ss_history_[a * S + bi];
      const V3 d = dm.separation(A.position, B.position);
      const double R = A.radius + B.radius, r2 = norm2(d);
      const double inv_m = A.inv_mass() + B.inv_mass();
      if (r2 >= R * R || inv_m == 0.0) {
        hist = F3{};
        continue;
      }
      const double dist = std::sqrt(r2), delta = R - dist;
      const V3 n = (1.0 / dist) * d;
      const double aa = A.radius - 0.5 * delta, ab = B.radius - 0.5 * delta;
      const V3 vr = A.velocity - B.velocity - cross(aa * A.omega + ab * B.omega, n);
      const ContactForce c = linear_contact(lss, n, delta, vr, 1.0 / inv_m, dt, hist);
      const V3 F = c.fn * n + c.ft, nxft = cross(n, c.ft);
      A.force += F, A.torque -= aa * nxft;
      B.force -= F, B.torque -= ab * nxft;
    }
    for (int wl = 0; wl < kWalls; ++wl) {
      F3& hist = sw_history_[a * kWalls + wl];
      const double gap = wall_gap(A.position, dm.box, wl);
      if (!dm.walls[wl] || A.fixed || gap >= A.radius) {
        hist = F3{};
        continue;
      }
      const V3 n = wall_normal(wl);
      const double delta = A.radius - gap, aa = A.radius - 0.5 * delta;
      const V3 vr = A.velocity - aa * cross(A.omega, n);
      const ContactForce c =
          linear_contact(params_.walls[wl].sphere_law, n, delta, vr, A.mass, dt, hist);
      A.force += c.fn * n + c.ft;
      A.torque -= aa * cross(n, c.ft);
    }
  }
  timings_.contact_forces += since(t0);
}

// A deterministic reduction (fixed chunks, fixed order of the partial sums): the same bits at
// any thread count, for history.csv and the settle rule.
double DemSolver::kinetic_energy() const {
  double ke = tbb::parallel_deterministic_reduce(
      tbb::blocked_range<std::size_t>(0, p_.size(), 8192), 0.0,
      [&](const auto& r, double acc) {
        for (std::size_t i = r.begin(); i < r.end(); ++i)
          if (p_.inv_mass[i] > 0.0)
            acc += 0.5 * (norm2(p_.velocity[i]) / p_.inv_mass[i] +
                          norm2(p_.omega[i]) / p_.inv_inertia[i]);
        return acc;
      },
      [](double a, double b) { return a + b; });
  for (const SphereBody& b : spheres_)
    if (!b.fixed) ke += 0.5 * (b.mass * norm2(b.velocity) + b.inertia * norm2(b.omega));
  return ke;
}

Overlap DemSolver::max_overlap() const {
  const Domain& dm = params_.domain;
  auto deeper = [](const Overlap& a, const Overlap& b) {  // ties: the lower index (any threads)
    return b.ratio > a.ratio || (b.ratio == a.ratio && b.ratio > 0.0 && b.particle < a.particle)
               ? b
               : a;
  };
  return tbb::parallel_reduce(
      tbb::blocked_range<std::size_t>(0, p_.size(), 4096), Overlap{},
      [&](const tbb::blocked_range<std::size_t>& r, Overlap o) {
        for (std::size_t i = r.begin(); i < r.end(); ++i)
          for (std::uint32_t k = list_.offset[i]; k < list_.offset[i + 1]; ++k) {
            const std::uint32_t j = list_.other[k];
            const double ri = p_.radius[i];
            double delta, r = ri;
            if (is_particle(j)) {
              delta = ri + p_.radius[j] - norm(dm.separation(p_.position[i], p_.position[j]));
              r = std::min(ri, p_.radius[j]);
            } else if (is_wall(j)) {
              delta = ri - wall_gap(p_.position[i], dm.box, int(j - kWallTag));
            } else {
              const SphereBody& b = spheres_[j - kSphereTag];
              delta = ri + b.radius - norm(dm.separation(p_.position[i], b.position));
            }
            if (delta > 0.0) o = deeper(o, Overlap{delta / r, i, j});
          }
        return o;
      },
      deeper);
}

std::size_t DemSolver::bytes() const {
  return p_.bytes() + list_.bytes() + search_.bytes() + spring_set_.capacity() +
         x_ref_.capacity() * sizeof(V3) + sphere_acc_.capacity() * sizeof(V3);
}

}  // namespace fictio::dem
