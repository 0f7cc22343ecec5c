// The gas loops' one way to run z-planes in parallel: pieces of whole planes that hold at least
// kMinCellsPerTask cells. A loop over a small grid or a coarse multigrid level then runs as one
// piece on the calling thread: handing planes of a few hundred cells to another thread cost
// more than their work (the quick scene's 14 × 14 × 40 grid ran its gas slower on 2 threads
// than on 1; 1024 was the fastest of 512 … 8192, docs/gas-speed.md). Pieces never share a
// cell, so the results do not depend on the split (each cell or face is written from one
// plane only; no reductions here).
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cstddef>

#include "core/grid/grid.hpp"

namespace fictio {

inline constexpr std::size_t kMinCellsPerTask = 1024;

// The grain of for_planes_in's TBB range: twice the fewest planes that hold kMinCellsPerTask.
// TBB halves a range while it is longer than its grain: pieces of [grain / 2, grain] planes.
inline int plane_grain(std::size_t cells_per_plane) {
  const std::size_t per_plane = std::max<std::size_t>(cells_per_plane, 1);
  const std::size_t planes = (kMinCellsPerTask + per_plane - 1) / per_plane;
  return int(2 * std::max<std::size_t>(planes, 1));
}

// body(k) for k in [k0, k1), planes of cells_per_plane cells (or faces) each.
template <class Body>
void for_planes_in(int k0, int k1, std::size_t cells_per_plane, Body&& body) {
  const int grain = plane_grain(cells_per_plane);
  if (k1 - k0 <= grain) {
    for (int k = k0; k < k1; ++k) body(k);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<int>(k0, k1, grain), [&](const tbb::blocked_range<int>& r) {
    for (int k = r.begin(); k < r.end(); ++k) body(k);
  });
}

// body(k) for every z-plane of a grid's cells.
template <class Body>
void for_planes(const Grid& g, Body&& body) {
  for_planes_in(0, g.n[2], std::size_t(g.n[0]) * g.n[1], body);
}

// body(m) for m in [0, n): flat arrays (a field's cells) in pieces of ≥ kMinCellsPerTask.
template <class Body>
void for_cells(std::size_t n, Body&& body) {
  if (n <= 2 * kMinCellsPerTask) {
    for (std::size_t m = 0; m < n; ++m) body(m);
    return;
  }
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, n, 2 * kMinCellsPerTask),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      for (std::size_t m = r.begin(); m < r.end(); ++m) body(m);
                    });
}

}  // namespace fictio
