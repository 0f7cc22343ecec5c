// What a bubbling bed looks like at one instant, from the void fraction ε of the cells:
//   surface_height_m   the top of the highest cell layer whose plane-mean ε is below the
//                      bubble level (0.8: the isosurface the outputs draw); above it lies the
//                      freeboard, with splashes. A slug that fills a whole layer below it does
//                      not end the bed.
//   bubble_fraction    the share of the bed's volume (the layers up to the surface) in cells
//                      with ε above the bubble level: the gas in bubbles and slugs.
// 0 and 0 when no layer is below the level (no bed).
#pragma once
#include "core/grid/grid.hpp"

namespace fictio {

struct BedMeasures {
  double surface_height_m = 0.0;
  double bubble_fraction = 0.0;
};

inline BedMeasures bed_measures(const Grid& g, const Field& void_fraction,
                                double bubble_level = 0.8) {
  const std::size_t layer = std::size_t(g.n[0]) * g.n[1];
  int top = -1;  // the highest layer with a plane-mean ε below the level
  for (int k = g.n[2] - 1; k >= 0 && top < 0; --k) {
    double sum = 0.0;
    for (std::size_t c = std::size_t(k) * layer; c < std::size_t(k + 1) * layer; ++c)
      sum += void_fraction[c];
    if (sum < bubble_level * double(layer)) top = k;
  }
  BedMeasures m;
  if (top < 0) return m;
  std::size_t bubble_cells = 0;
  for (std::size_t c = 0; c < std::size_t(top + 1) * layer; ++c)
    bubble_cells += void_fraction[c] > bubble_level;
  m.surface_height_m = g.origin_m[2] + (top + 1) * g.cell_size_m;
  m.bubble_fraction = double(bubble_cells) / double(std::size_t(top + 1) * layer);
  return m;
}

}  // namespace fictio
