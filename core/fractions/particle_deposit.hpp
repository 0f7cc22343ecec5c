// Particles → cells: the particle volume fraction ε_p and mean particle velocity U_p of each
// cell (docs/model.md §9: "choose a smooth, mass-conserving method"), and cells → particles: the
// gas quantities at a particle (for the force of [Eq. 25]), with the same weights.
//
// Kernel: cloud-in-cell (trilinear) on the cell centres. A particle's volume V_p goes to the 8
// cells whose centres surround its centre with weights w = Π_d (1 − |x_d − c_d|/Δx), so that
//   ε_p(c) = Σ_i w_ic V_i / V_cell,   U_p(c) = Σ_i w_ic V_i u_i / Σ_i w_ic V_i
// Why: Σ_c w_ic = 1 (solids volume is conserved exactly), ε_p moves continuously as a particle
// crosses a cell face (the centroid rule jumps by V_p/V_cell, which for d_p = 2.3 mm in 5.56 mm
// cells is 0.05 per particle and shows up as pressure noise), and the kernel is one cell wide
// so a bed surface stays sharp. Near a wall the weight that would fall outside goes to the wall
// cell (still conservative); a particle above the outlet, outside the gas grid, has no cells and
// takes no gas force (the DEM keeps it: it falls back ballistically). Using the same weights to
// interpolate the gas to the particle and to spread the particle's drag back makes the
// exchanged momentum sum to zero to round-off.
//
// Parallel and deterministic: particles are bucketed by the lower z-plane of their stencil
// (stable counting sort); even planes, then odd planes, run in parallel (a bucket writes only
// its plane and the next), each bucket in particle order.
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "core/grid/grid.hpp"

namespace fictio {

struct CicStencil {
  std::array<std::uint32_t, 8> cell{};
  std::array<double, 8> weight{};
};

// The cloud-in-cell geometry of a grid, taken out of the loops over particles.
struct CicGrid {
  explicit CicGrid(const Grid& g) : h(g.cell_size_m), top(g.origin_m[2] + g.n[2] * g.cell_size_m) {
    std::uint32_t cells = 1;
    for (int d = 0; d < 3; ++d) {
      origin[d] = g.origin_m[d];
      last[d] = g.n[d] - 1;
      upper[d] = std::max(g.n[d] - 2, 0);
      f_upper[d] = g.n[d] > 1 ? 1.0 : 0.0;
      layer[d] = cells;
      step[d] = g.n[d] > 1 ? cells : 0;
      cells *= std::uint32_t(g.n[d]);
    }
  }
  double origin[3], h;
  double top;         // the outlet: points above it have no cells
  int last[3];        // the last centre's index, n − 1
  int upper[3];       // the lower index of the last pair of centres, max(n − 2, 0)
  double f_upper[3];  // the upper side's weight past the last centre (0 in a one-cell direction)
  std::uint32_t layer[3];  // the cell index's factor per direction: 1, n_x, n_x n_y
  std::uint32_t step[3];   // from the lower corner to the upper one (0 in a one-cell direction)

  // Along d: the index of the centre at or below x_d (clamped to the grid) and the upper side's
  // weight f. Selects, not branches, so that a loop over points vectorizes.
  [[gnu::always_inline]] int lower(int d, double xd, double& f) const {
    const double s = (xd - origin[d]) / h - 0.5;
    int i0 = int(std::floor(s));
    f = s - i0;
    const bool below = i0 < 0;  // below the first centre
    i0 = below ? 0 : i0, f = below ? 0.0 : f;
    const bool beyond = i0 >= last[d];  // above the last
    i0 = beyond ? upper[d] : i0, f = beyond ? f_upper[d] : f;
    return i0;
  }
  // The 8 cells and weights from the lower corner's cell and the upper sides' weights.
  [[gnu::always_inline]] CicStencil corners(std::uint32_t base, double fx, double fy,
                                            double fz) const {
    const double side[3][2] = {{1.0 - fx, fx}, {1.0 - fy, fy}, {1.0 - fz, fz}};
    CicStencil st;
    for (int corner = 0; corner < 8; ++corner) {  // corner bit d: the upper side along d
      const int ux = corner & 1, uy = (corner >> 1) & 1, uz = (corner >> 2) & 1;
      st.cell[corner] = base + ux * step[0] + uy * step[1] + uz * step[2];
      st.weight[corner] = side[0][ux] * side[1][uy] * side[2][uz];
    }
    return st;
  }
};

// Cloud-in-cell stencil of a point (clamped at the walls); weights sum to 1, or are all 0 for a
// point above the outlet (z beyond the last cell's top face): outside the gas grid, a particle
// thrown out of an open-topped bed has no cells to share its volume with or take a force from.
template <class Point>
CicStencil cic_stencil(const Grid& g, const Point& x) {
  const CicGrid cg(g);
  if (x[2] > cg.top) return CicStencil{};
  double f[3];
  std::uint32_t base = 0;
  for (int d = 0; d < 3; ++d) base += std::uint32_t(cg.lower(d, x[d], f[d])) * cg.layer[d];
  return cg.corners(base, f[0], f[1], f[2]);
}

// The stencils of up to kSize points at once, in two loops: the lower corners and the weights'
// sides of all the points (one loop without branches, which the compiler vectorizes; timed
// alone, the stencils were 44 % of the quick scene's particle-force loop), then each point's
// corners (stencil()). The same arithmetic as cic_stencil, so the same bits.
struct CicChunk {
  static constexpr int kSize = 64;
  std::uint32_t base[kSize];
  double f[3][kSize];  // the upper sides' weights per direction
  bool above[kSize];   // above the outlet: no cells

  // point(0) … point(n − 1), n ≤ kSize
  template <class PointAt>
  [[gnu::always_inline]] void find(const CicGrid& grid, int n, PointAt point) {
    const CicGrid cg = grid;  // (a local copy: the loop's stores cannot alias it)
#pragma GCC ivdep
    for (int q = 0; q < n; ++q) {
      const auto& x = point(q);
      base[q] = std::uint32_t(cg.lower(0, x[0], f[0][q])) +
                std::uint32_t(cg.lower(1, x[1], f[1][q])) * cg.layer[1] +
                std::uint32_t(cg.lower(2, x[2], f[2][q])) * cg.layer[2];
      above[q] = x[2] > cg.top;
    }
  }
  [[gnu::always_inline]] CicStencil stencil(const CicGrid& cg, int q) const {
    return above[q] ? CicStencil{} : cg.corners(base[q], f[0][q], f[1][q], f[2][q]);
  }
};

// Work arrays of the deterministic parallel scatter (kept between steps).
struct DepositWork {
  std::vector<std::uint32_t> order;         // particle indices bucketed by stencil plane
  std::vector<std::uint32_t> plane_start;   // n_z + 1 offsets into order
  std::vector<std::uint32_t> plane;         // each particle's bucket
  std::vector<std::uint32_t> chunk_offset;  // per chunk of particles × plane (the sort's)
  // per cell Σ w V and Σ w V u side by side (half a cache line per stencil corner, not four
  // lines), as one 4-lane vector: a corner's four sums are one multiply-add
  using Lanes4 = double __attribute__((vector_size(32)));
  struct alignas(32) Sums {  // (GCC aligns the vector type to 32 bytes only with AVX)
    Lanes4 v;
  };
  std::vector<Sums> sums;
};

// Buckets particles by the lower z-plane of their stencil: a stable counting sort (by plane,
// then index) in parallel over fixed chunks of particles, each counting and then filling its
// own share of every plane (the same order as one pass would give, whatever the threads).
template <class Position>
void bucket_by_plane(const Grid& g, std::size_t count, Position position, DepositWork& work) {
  const int nz = g.n[2];
  constexpr std::size_t kChunk = 16384;
  const std::size_t chunks = (count + kChunk - 1) / kChunk, planes = std::size_t(nz);
  std::vector<std::uint32_t>& plane = work.plane;
  std::vector<std::uint32_t>& at = work.chunk_offset;  // [chunk × plane]: count, then offset
  plane.resize(count);
  at.assign(chunks * planes, 0);
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t ch) {
    std::uint32_t* const n = &at[ch * planes];
    std::uint32_t* const of = plane.data();
    const CicGrid cg(g);  // (per task, a local: the loop's stores cannot alias it)
    const std::size_t i0 = ch * kChunk, i1 = std::min(count, (ch + 1) * kChunk);
#pragma GCC ivdep
    for (std::size_t i = i0; i < i1; ++i) {  // (vectorized), then counted
      double f;
      of[i] = std::uint32_t(cg.lower(2, position(i)[2], f));
    }
    for (std::size_t i = i0; i < i1; ++i) ++n[of[i]];
  });
  work.plane_start.assign(planes + 1, 0);
  std::uint32_t sum = 0;
  for (std::size_t k = 0; k < planes; ++k) {
    work.plane_start[k] = sum;
    for (std::size_t ch = 0; ch < chunks; ++ch) {
      const std::uint32_t n = at[ch * planes + k];
      at[ch * planes + k] = sum;
      sum += n;
    }
  }
  work.plane_start[planes] = sum;
  work.order.resize(count);
  tbb::parallel_for(std::size_t(0), chunks, [&](std::size_t ch) {
    std::uint32_t* const fill = &at[ch * planes];
    for (std::size_t i = ch * kChunk; i < std::min(count, (ch + 1) * kChunk); ++i)
      work.order[fill[plane[i]]++] = std::uint32_t(i);
  });
}

// Scatters a value of every particle to cells: value(i) is taken once per particle (a copy, so
// that the writes to cells cannot alias what it read), then add(cell, weight, value) is called
// once per stencil corner, race-free.
template <class Position, class Value, class Add>
void scatter_values(const Grid& g, std::size_t count, Position position, DepositWork& work,
                    Value value, Add add) {
  bucket_by_plane(g, count, position, work);
  const int nz = g.n[2];
  const CicGrid cg(g);
  const std::uint32_t* const order = work.order.data();
  for (int parity = 0; parity < 2; ++parity) {
    tbb::parallel_for(0, (nz + 1 - parity) / 2, [&](int b) {
      const int k = 2 * b + parity;
      if (k >= nz) return;
      CicChunk chunk;
      const std::uint32_t m1 = work.plane_start[std::size_t(k) + 1];
      for (std::uint32_t m0 = work.plane_start[std::size_t(k)]; m0 < m1; m0 += CicChunk::kSize) {
        const int n = int(std::min<std::uint32_t>(CicChunk::kSize, m1 - m0));
        chunk.find(cg, n, [&](int q) { return position(order[m0 + std::uint32_t(q)]); });
        for (int q = 0; q < n; ++q) {
          const std::uint32_t i = order[m0 + std::uint32_t(q)];
          const CicStencil st = chunk.stencil(cg, q);
          const auto v = value(i);
          for (int c = 0; c < 8; ++c)
            if (st.weight[c] != 0.0) add(st.cell[c], st.weight[c], v);
        }
      }
    });
  }
}

// The same with add(cell, weight, i): any fixed set of scalars of particle i.
template <class Position, class Add>
void scatter_particles(const Grid& g, std::size_t count, Position position, DepositWork& work,
                       Add add) {
  scatter_values(
      g, count, position, work, [](std::uint32_t i) { return i; }, add);
}

// ε_p and (when particle_velocity is given) U_p of every cell.
template <class Position, class Volume, class Velocity>
void deposit_particles(const Grid& g, std::size_t count, Position position, Volume volume,
                       Velocity velocity, DepositWork& work, Field& particle_fraction,
                       std::array<Field, 3>* particle_velocity) {
  std::vector<DepositWork::Sums>& sums = work.sums;
  sums.assign(particle_fraction.size(), DepositWork::Sums{});
  if (particle_velocity)
    scatter_values(
        g, count, position, work,
        [&](std::uint32_t i) {
          const auto& u = velocity(i);
          return std::pair{volume(i), DepositWork::Lanes4{1.0, u[0], u[1], u[2]}};
        },
        [&](std::uint32_t c, double w, const std::pair<double, DepositWork::Lanes4>& p) {
          sums[c].v += (w * p.first) * p.second;  // w V (1, u): one multiply-add of 4 lanes
        });
  else
    scatter_values(
        g, count, position, work, [&](std::uint32_t i) { return volume(i); },
        [&](std::uint32_t c, double w, double v) { sums[c].v[0] += w * v; });
  const double inv_cell = 1.0 / g.cell_volume();
  tbb::parallel_for(std::size_t(0), particle_fraction.size(), [&](std::size_t c) {
    const double v = sums[c].v[0];
    if (particle_velocity)
      for (int d = 0; d < 3; ++d) (*particle_velocity)[d][c] = v > 0.0 ? sums[c].v[1 + d] / v : 0.0;
    particle_fraction[c] = v * inv_cell;
  });
}

// The Sauter mean diameter of each cell's particles, with the deposit's weights:
//   d_32(c) = Σ_i w_ic V_i / Σ_i w_ic V_i / d_i        (0 where no particle reaches)
// the d_p of [Eq. 22] in a bed of several sizes (ε_p/d_32 = Σ_i w_ic V_i / (d_i V_cell)).
template <class Position, class Volume, class Diameter>
void deposit_sauter_mean(const Grid& g, std::size_t count, Position position, Volume volume,
                         Diameter diameter, DepositWork& work, Field& sauter) {
  Field over_d(sauter.size(), 0.0);
  std::fill(sauter.begin(), sauter.end(), 0.0);
  scatter_particles(g, count, position, work, [&](std::uint32_t c, double w, std::uint32_t i) {
    const double wv = w * volume(i);
    sauter[c] += wv;
    over_d[c] += wv / diameter(i);
  });
  tbb::parallel_for(std::size_t(0), sauter.size(), [&](std::size_t c) {
    sauter[c] = over_d[c] > 0.0 ? sauter[c] / over_d[c] : 0.0;
  });
}

// A cell field at a point, with the deposit's weights (the adjoint of the scatter).
template <class Point>
double interpolate_cells(const Grid& g, const Field& cells, const Point& x) {
  const CicStencil st = cic_stencil(g, x);
  double v = 0.0;
  for (int c = 0; c < 8; ++c) v += st.weight[c] * cells[st.cell[c]];
  return v;
}

}  // namespace fictio
