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

// Cloud-in-cell stencil of a point (clamped at the walls); weights sum to 1, or are all 0 for a
// point above the outlet (z beyond the last cell's top face): outside the gas grid, a particle
// thrown out of an open-topped bed has no cells to share its volume with or take a force from.
// (Always inlined: the scatter and the force loop keep the stencil in registers.)
template <class Point>
[[gnu::always_inline]] inline CicStencil cic_stencil(const Grid& g, const Point& x) {
  if (x[2] > g.origin_m[2] + g.n[2] * g.cell_size_m) return CicStencil{};
  // the lower corner's cell, the index step to the upper one (0 in a one-cell direction) and
  // the weights of the lower and upper side per direction
  std::size_t base = 0, step[3], layer = 1;
  double side[3][2];
  for (int d = 0; d < 3; ++d) {
    const double s = (x[d] - g.origin_m[d]) / g.cell_size_m - 0.5;
    int i0 = int(std::floor(s));
    double f = s - i0;
    if (i0 < 0) i0 = 0, f = 0.0;  // below the first centre
    if (i0 >= g.n[d] - 1)
      i0 = std::max(g.n[d] - 2, 0), f = (g.n[d] > 1 ? 1.0 : 0.0);  // above the last
    base += std::size_t(i0) * layer;
    step[d] = g.n[d] > 1 ? layer : 0;
    layer *= std::size_t(g.n[d]);
    side[d][0] = 1.0 - f, side[d][1] = f;
  }
  CicStencil st;
  for (int corner = 0; corner < 8; ++corner) {  // corner bit d: the upper side along d
    const int ux = corner & 1, uy = (corner >> 1) & 1, uz = (corner >> 2) & 1;
    st.cell[corner] = std::uint32_t(base + ux * step[0] + uy * step[1] + uz * step[2]);
    st.weight[corner] = side[0][ux] * side[1][uy] * side[2][uz];
  }
  return st;
}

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
    for (std::size_t i = ch * kChunk; i < std::min(count, (ch + 1) * kChunk); ++i) {
      const double s = (position(i)[2] - g.origin_m[2]) / g.cell_size_m - 0.5;
      plane[i] = std::uint32_t(std::clamp(int(std::floor(s)), 0, std::max(nz - 2, 0)));
      ++n[plane[i]];
    }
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
  for (int parity = 0; parity < 2; ++parity) {
    tbb::parallel_for(0, (nz + 1 - parity) / 2, [&](int b) {
      const int k = 2 * b + parity;
      if (k >= nz) return;
      for (std::uint32_t m = work.plane_start[std::size_t(k)];
           m < work.plane_start[std::size_t(k) + 1]; ++m) {
        const std::uint32_t i = work.order[m];
        const CicStencil st = cic_stencil(g, position(i));
        const auto v = value(i);
        for (int c = 0; c < 8; ++c)
          if (st.weight[c] != 0.0) add(st.cell[c], st.weight[c], v);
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
