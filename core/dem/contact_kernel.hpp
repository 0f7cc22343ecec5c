// The contact-force kernel of DemSolver::contact_forces over a particle range [i0, i1) (internal
// to dem_solver.cpp). The law is contact_law.hpp's; this file only orders the work:
//   pass 1  per particle i, its particle entries: every one tested for overlap without
//           branching; the touching ones (with their separation) are appended to a batch.
//           Branch mispredictions on "touching or not" (about a third of the entries touch in
//           a dense bed) were most of the cost of a one-pass loop. A byte per entry says
//           whether it touched at the last pass (spring_set); a separated entry's history is
//           cleared only when it did (contacts that open: rare), so the separated entries'
//           histories (two thirds of them) are never read: 5.5 % of the kernel's time.
//           Each touching pair's partner data (v, ω, F, T of j) is prefetched here when
//           `prefetch` is set, and with `stream` the x, v, ω, F, T lines of the kStreamAhead
//           particles past the partners' front (the highest partner so far: the sweep first
//           touches a particle there, the bed's order putting the layer above ahead) and the
//           springs of the next kHistoryAhead owners' entries. The solver times the kernel with
//           each in windows through the run and keeps the fastest (hints only: the same bits in
//           every case; docs/dem-engine.md says what each gains where).
//   batch   up to kBatch touching pairs of consecutive owners, evaluated together when the
//           batch is full: one gather loop over all its pairs (velocities, spins, histories; in
//           cache by then; each pair's owner written into the batch by pass 1), then
//           the law in one loop without branches (sliding or sticking is a select), which the
//           compiler vectorizes.
//   scatter in the order of the one-contact-at-a-time loop: per owner, its pairs (F on i,
//           −F on j), then its wall and sphere entries (few: scalar, as before), then f[i].
// The bed's partner accesses miss the L2 (333,775 particles); the batch's delay between the
// prefetch and the use is what made this kernel 1.3× the one-pass one (docs/dem-benchmark.md).
// Uniform: every particle has the same mass and radius, so m_eff, γ and r_i + r_j of particle
// pairs are constants, and both contact-point lever arms are equal.
// Species (never with Uniform): the particle pair's law from the flat kMaxSpecies² table by the
// two species bytes; otherwise the one particle–particle law (compiled out).
#pragma once
#include <algorithm>
#include <atomic>
#include <cstdint>

#include "core/dem/bodies.hpp"
#include "core/dem/contact_law.hpp"
#include "core/dem/contact_search.hpp"

namespace fictio::dem::detail {

struct ContactKernel {
  V3 *x, *v, *w, *f, *tq;
  const double *rad, *im;
  const std::uint8_t* type;
  const ContactLaw* species_laws;
  const std::uint32_t *offset, *other;
  F3* history;
  // per particle entry: 1 when its spring may be set (it touched at the last evaluation); 0
  // guarantees history 0, so that a separated entry is cleared without reading its history
  // (wall and sphere entries' bytes are not kept: pass 1 does not visit them)
  std::uint8_t* spring_set;
  const Domain* dm;
  const ContactLaw *lpp, *lps;
  const WallSet* walls;
  const SphereBody* spheres;
  double dt, gamma_pp;
  // the guard: set when a contact overlaps by more than this share of the particle's radius
  double overlap_bound;
  bool* too_deep;        // written through std::atomic_ref (tasks race to set it)
  bool prefetch = true;  // the touching partners' v, ω, F, T, a batch before their use
  bool stream = false;   // the lines ahead of the partners' front (pass 1)
  std::uint32_t n_particles = 0;
  // Uniform: each wall's particle damping γ at the one 1/m (as linear_contact finds it)
  double gamma_wall[kWalls] = {};

  static constexpr std::uint32_t kStreamAhead = 256;  // 128 … 384 were equal (the §8.3 bed)
  static constexpr std::uint32_t kHistoryAhead = 32;  // owners (96 was equal)

  static constexpr int kBatch = 128;
  static constexpr int kOwnerRun = 16;

  // One batch of touching particle pairs, as scalar slots (a V3 stored as 8-byte halves and
  // reloaded as one 16-byte copy stalls store forwarding).
  struct Batch {
    int n = 0;                // pairs held
    std::uint32_t e[kBatch];  // entry (the partner is other[e])
    // each pair's owner, written kOwnerRun at a time (a later owner's run overwrites the rest)
    std::uint32_t own[kBatch + kOwnerRun];
    double sx[kBatch], sy[kBatch], sz[kBatch];  // separation x_i − x_j
    double r2[kBatch];
    // gathered: v_i − v_j, spins (Uniform: ω_i + ω_j in wa), history, per-pair constants
    double dvx[kBatch], dvy[kBatch], dvz[kBatch];
    double wax[kBatch], way[kBatch], waz[kBatch], wbx[kBatch], wby[kBatch], wbz[kBatch];
    double hx[kBatch], hy[kBatch], hz[kBatch];
    double ri[kBatch], rj[kBatch], gamma[kBatch], kn[kBatch], kt[kBatch], mu[kBatch];
    bool skip[kBatch];  // both bodies fixed: no force, history kept
    // results: force on i, torques on i and j
    double Fx[kBatch], Fy[kBatch], Fz[kBatch];
    double tix[kBatch], tiy[kBatch], tiz[kBatch], tjx[kBatch], tjy[kBatch], tjz[kBatch];
    // owners whose particle entries are all in: index, their last pair + 1, their tail entries
    int owners = 0;
    std::uint32_t owner[kBatch + 1], owner_end[kBatch + 1], tail0[kBatch + 1], tail1[kBatch + 1];
  };
  // The owner whose pairs are being summed across batches (more pairs than one batch holds).
  struct Open {
    V3 fi{}, ti{};
  };

  template <bool Periodic, bool Uniform, bool Species = false>
  void run(std::uint32_t i0, std::uint32_t i1, V3* acc) const {
    if (stream)
      sweep<Periodic, Uniform, Species, true>(i0, i1, acc);
    else
      sweep<Periodic, Uniform, Species, false>(i0, i1, acc);
  }

 private:
  // (Stream compiled in or out: without it this is the loop as it was before the stream)
  template <bool Periodic, bool Uniform, bool Species, bool Stream>
  void sweep(std::uint32_t i0, std::uint32_t i1, V3* acc) const {
    static_assert(!(Uniform && Species));
    Batch b;
    Open open;
    // pass 1's arrays as locals: its byte stores (spring_set) may alias any member, which the
    // compiler would otherwise load again after each one
    const V3* const xs = x;
    const std::uint32_t* const others = other;
    std::uint8_t* const springs = spring_set;
    F3* const histories = history;
    // the stream's state: the partners' front, the first particle and the first entry whose
    // lines are not fetched yet
    std::uint32_t front = i0, streamed = i0, hist_streamed = offset[i0];
    for (std::uint32_t i = i0; i < i1; ++i) {
      // the stream: the lines of the bed up to kStreamAhead past the front, 8 particles at a time
      if constexpr (Stream) {
        const std::uint32_t end = std::min(front + kStreamAhead, n_particles);
        streamed = std::max(streamed, front);  // (a block's front jumps a layer: skip the gap)
        for (; streamed + 8 <= end; streamed += 8)
          for (const V3* a : {x, v, w, f, tq}) {
            const char* c = reinterpret_cast<const char*>(a + streamed);
            __builtin_prefetch(c), __builtin_prefetch(c + 64), __builtin_prefetch(c + 128);
          }
        // and the springs of the entries up to kHistoryAhead owners on (read by the flush only,
        // for the touching entries: sparse once the bed is fluidized)
        const std::uint32_t entries_end = offset[std::min(i + kHistoryAhead, i1)];
        for (; hist_streamed + 16 <= entries_end; hist_streamed += 16) {
          const char* c = reinterpret_cast<const char*>(histories + hist_streamed);
          __builtin_prefetch(c), __builtin_prefetch(c + 64), __builtin_prefetch(c + 128);
        }
      }
      const V3 xi = x[i];
      const double r_i = rad[i];
      std::uint32_t e = offset[i];
      const std::uint32_t e_end = offset[i + 1];
      bool particles_left = true;
      while (particles_left && e < e_end) {
        if (b.n == kBatch) flush<Uniform, Species>(b, open, acc);
        const std::uint32_t e_stop = std::min<std::uint32_t>(e_end, e + (kBatch - b.n));
        int nt = b.n;
        for (; e < e_stop; ++e) {  // pass 1: branch-free compaction (particles come first)
          const std::uint32_t jj = others[e];
          if (!is_particle(jj)) {
            particles_left = false;
            break;
          }
          const V3 d = Periodic ? dm->separation(xi, xs[jj]) : xi - xs[jj];
          const double R = Uniform ? r_i + r_i : r_i + rad[jj], r2 = norm2(d);
          const bool t = r2 < R * R;
          b.e[nt] = e, b.sx[nt] = d.x, b.sy[nt] = d.y, b.sz[nt] = d.z;
          b.r2[nt] = r2;
          nt += t;
          const bool was = springs[e];  // separated now: forget the history (rare)
          springs[e] = t;
          if (was > t) histories[e] = F3{};
        }
        if (prefetch)
          for (int q = b.n; q < nt; ++q) {  // what the flush reads and writes, on its way now
            const std::uint32_t jj = others[b.e[q]];
            __builtin_prefetch(&v[jj]), __builtin_prefetch(&w[jj]);
            __builtin_prefetch(&f[jj], 1), __builtin_prefetch(&tq[jj], 1);
          }
        // the owner of the new pairs, kOwnerRun at a time (without a test: most owners have
        // fewer pairs, some none)
        std::fill_n(b.own + b.n, kOwnerRun, i);
        for (int q = b.n + kOwnerRun; q < nt; q += kOwnerRun) std::fill_n(b.own + q, kOwnerRun, i);
        b.n = nt;
      }
      // the front: the last particle entry, the highest partner (the list's runs ascend; where a
      // periodic stencil wraps, the last run is a low row and the front waits: a hint lost)
      if (Stream && e > offset[i]) front = std::max(front, others[e - 1]);
      const int o = b.owners++;
      b.owner[o] = i, b.owner_end[o] = std::uint32_t(b.n), b.tail0[o] = e, b.tail1[o] = e_end;
      if (b.owners == kBatch) flush<Uniform, Species>(b, open, acc);
    }
    flush<Uniform, Species>(b, open, acc);
  }

  // What pass 2 needs of pairs [0, n), gathered into the batch's slots in one loop, each pair's
  // owner by b.own (a loop per owner mispredicted its exit once per owner).
  template <bool Uniform, bool Species>
  void gather(Batch& b) const {
    for (int q = 0; q < b.n; ++q) {
      const std::uint32_t i = b.own[q], jj = other[b.e[q]];
      const V3 dv = v[i] - v[jj], wi = w[i], wj = w[jj], h = history[b.e[q]].v();
      b.dvx[q] = dv.x, b.dvy[q] = dv.y, b.dvz[q] = dv.z;
      b.hx[q] = h.x, b.hy[q] = h.y, b.hz[q] = h.z;
      if constexpr (Uniform) {
        const V3 ws = wi + wj;
        b.wax[q] = ws.x, b.way[q] = ws.y, b.waz[q] = ws.z;
      } else {
        const double imi = im[i];
        const ContactLaw& lw = Species ? species_laws[type[i] * kMaxSpecies + type[jj]] : *lpp;
        b.wax[q] = wi.x, b.way[q] = wi.y, b.waz[q] = wi.z;
        b.wbx[q] = wj.x, b.wby[q] = wj.y, b.wbz[q] = wj.z;
        b.ri[q] = rad[i], b.rj[q] = rad[jj];
        const double inv_m = imi + im[jj];
        b.skip[q] = inv_m == 0.0;
        b.gamma[q] = inv_m == 0.0 ? 0.0 : lw.contact_damping(1.0 / inv_m);  // (0: skipped)
        b.kn[q] = lw.kn, b.kt[q] = lw.kt, b.mu[q] = lw.friction;
      }
    }
  }

  // The law [docs/model.md §7] on pairs [0, n): rotate_history and contact_update of
  // contact_law.hpp (no branches: the loop vectorizes); each pair's new history is stored.
  template <bool Uniform>
  void evaluate(Batch& b) const {
    const ContactLaw& law = *lpp;
    const double r0 = rad[other[b.e[0]]];  // Uniform: every radius
    int deep = 0;
#pragma GCC ivdep
    for (int q = 0; q < b.n; ++q) {
      const double ri = Uniform ? r0 : b.ri[q], rj = Uniform ? r0 : b.rj[q];
      const double kn = Uniform ? law.kn : b.kn[q], kt = Uniform ? law.kt : b.kt[q];
      const double mu = Uniform ? law.friction : b.mu[q], gamma = Uniform ? gamma_pp : b.gamma[q];
      const double dist = std::sqrt(b.r2[q]), delta = ri + rj - dist;
      bool too_deep_here = delta > overlap_bound * (Uniform ? ri : std::min(ri, rj));
      if constexpr (!Uniform) too_deep_here = too_deep_here & !b.skip[q];
      deep |= int(too_deep_here);
      const double inv = 1.0 / dist;
      const V3 n{inv * b.sx[q], inv * b.sy[q], inv * b.sz[q]};
      V3 xi = rotate_history(V3{b.hx[q], b.hy[q], b.hz[q]}, n, 1.0), ft;
      const double ai = ri - 0.5 * delta, aj = Uniform ? ai : rj - 0.5 * delta;
      const V3 dv{b.dvx[q], b.dvy[q], b.dvz[q]}, wa{b.wax[q], b.way[q], b.waz[q]};
      const V3 vr = Uniform ? dv - cross(ai * wa, n)
                            : dv - cross(ai * wa + aj * V3{b.wbx[q], b.wby[q], b.wbz[q]}, n);
      const double fn = contact_update(kn, kt, mu, gamma, n, delta, vr, dt, xi, ft);
      b.hx[q] = xi.x, b.hy[q] = xi.y, b.hz[q] = xi.z;
      const V3 F = fn * n + ft, nxft = cross(n, ft), ti = ai * nxft;
      b.Fx[q] = F.x, b.Fy[q] = F.y, b.Fz[q] = F.z;
      b.tix[q] = ti.x, b.tiy[q] = ti.y, b.tiz[q] = ti.z;
      if constexpr (!Uniform) {
        const V3 tj = aj * nxft;
        b.tjx[q] = tj.x, b.tjy[q] = tj.y, b.tjz[q] = tj.z;
      }
    }
    if (deep) std::atomic_ref<bool>(*too_deep).store(true, std::memory_order_relaxed);
  }

  // Gathers and evaluates the batch, and adds its forces in the one-at-a-time order; owners
  // complete in it get their tails and their totals. Pairs after the last complete owner belong
  // to the particle pass 1 is on, whose sums carry over to the next batch.
  template <bool Uniform, bool Species>
  void flush(Batch& b, Open& open, V3* acc) const {
    gather<Uniform, Species>(b);
    if (b.n > 0) evaluate<Uniform>(b);
    int q = 0;
    // the owner's sums in locals, handed to tail() in a copy only when it has wall or sphere
    // entries: an object whose address escapes stays in memory, and there its 16-byte reloads
    // of halves stored apart stalled store forwarding once per owner
    V3 fi = open.fi, ti_sum = open.ti;
    auto add_pairs = [&](int q_end) {
      for (; q < q_end; ++q) {
        const std::uint32_t jj = other[b.e[q]];
        if constexpr (!Uniform)
          if (b.skip[q]) continue;
        const V3 F{b.Fx[q], b.Fy[q], b.Fz[q]}, ti{b.tix[q], b.tiy[q], b.tiz[q]};
        history[b.e[q]] = F3::of(V3{b.hx[q], b.hy[q], b.hz[q]});
        fi += F;
        ti_sum -= ti;
        f[jj] -= F;
        tq[jj] -= Uniform ? ti : V3{b.tjx[q], b.tjy[q], b.tjz[q]};
      }
    };
    for (int o = 0; o < b.owners; ++o) {
      const std::uint32_t i = b.owner[o];
      add_pairs(int(b.owner_end[o]));
      if (b.tail0[o] != b.tail1[o]) {
        Open sums{fi, ti_sum};
        tail<Uniform>(i, b.tail0[o], b.tail1[o], sums, acc);
        fi = sums.fi, ti_sum = sums.ti;
      }
      f[i] += fi;
      tq[i] += ti_sum;
      fi = V3{}, ti_sum = V3{};
    }
    add_pairs(b.n);
    open = Open{fi, ti_sum};
    b.n = 0;
    b.owners = 0;
  }

  // Owner i's sphere and wall entries [e0, e1) (the tail of its entry list).
  // (Uniform: r and 1/m are the first particle's, in cache, where the owner's 1/m would miss:
  // the uniform kernel reads no other 1/m)
  template <bool Uniform>
  void tail(std::uint32_t i, std::uint32_t e0, std::uint32_t e1, Open& open, V3* acc) const {
    if (e0 == e1) return;
    const V3 xi = x[i], vi = v[i], wi = w[i];
    const double ri = rad[Uniform ? 0 : i], imi = im[Uniform ? 0 : i];
    for (std::uint32_t e = e0; e < e1; ++e) {
      const std::uint32_t j = other[e];
      F3& hist = history[e];
      if (is_wall(j)) {
        const int wl = int(j - kWallTag);
        const double gap = wall_gap(xi, dm->box, wl);
        if (gap >= ri || imi == 0.0) {
          hist = F3{};
          continue;
        }
        const V3 n = wall_normal(wl);
        const double delta = ri - gap, ai = ri - 0.5 * delta;
        if (delta > overlap_bound * ri)
          std::atomic_ref<bool>(*too_deep).store(true, std::memory_order_relaxed);
        const V3 vr = vi - ai * cross(wi, n);
        const ContactLaw& law = (*walls)[wl].particle_law;
        // a wall's normal never turns: its spring, once written, has no normal part, and the
        // rotation returns it unchanged (r = ξ, |ξ|²/|r|² = 1; at most a zero component's sign
        // may differ), so it is skipped then
        const V3 h = hist.v();
        const V3 xi_rot = dot(h, n) == 0.0 ? h : rotate_history(h, n, 1.0);
        const double gamma = Uniform ? gamma_wall[wl] : law.contact_damping(1.0 / imi);
        const ContactForce c = linear_contact_rotated(law, gamma, n, delta, vr, dt, xi_rot, hist);
        open.fi += c.fn * n + c.ft;
        open.ti -= ai * cross(n, c.ft);
      } else {  // a large sphere: exact geometry on its own radius
        const std::uint32_t s = j - kSphereTag;
        const SphereBody& sb = spheres[s];
        const V3 d = dm->any_periodic() ? dm->separation(xi, sb.position) : xi - sb.position;
        const double R = ri + sb.radius, r2 = norm2(d);
        if (r2 >= R * R) {
          hist = F3{};
          continue;
        }
        const double inv_m = imi + sb.inv_mass();
        if (inv_m == 0.0) continue;
        const double dist = std::sqrt(r2), delta = R - dist;
        if (delta > overlap_bound * ri)
          std::atomic_ref<bool>(*too_deep).store(true, std::memory_order_relaxed);
        const V3 n = (1.0 / dist) * d;  // from the sphere centre to the particle
        const double ai = ri - 0.5 * delta,
                     as = sb.radius - 0.5 * delta;  // contact point on the line of centres
        const V3 vr = vi - sb.velocity - cross(ai * wi + as * sb.omega, n);
        const ContactForce c = linear_contact(*lps, n, delta, vr, 1.0 / inv_m, dt, hist);
        const V3 F = c.fn * n + c.ft;
        const V3 nxft = cross(n, c.ft);
        open.fi += F;
        open.ti -= ai * nxft;
        acc[2 * s] -= F;
        acc[2 * s + 1] -= as * nxft;
      }
    }
  }
};

}  // namespace fictio::dem::detail
