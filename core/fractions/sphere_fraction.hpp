// Sphere volume fraction by subdivision volume counting [§3 of docs/model.md, Eq. 18].
//   cell with all 8 corners inside the sphere   -> ε_sj = 1 exactly
//   cell whose box does not meet the sphere     -> ε_sj = 0 exactly
//   otherwise (cut cell): split into n×n×n sub-cells, ε_sj = (sub-cell centres inside) / n³
// Only cells in the sphere's bounding box are visited.
#pragma once
#include <cstdint>
#include <vector>

#include "core/grid/grid.hpp"

namespace fictio {

struct SphereShape {
  Vec3 centre_m{};
  double radius_m = 0.0;
};

// The cells one sphere touches and its volume fraction in each (sparse; 0 < fraction ≤ 1).
struct SphereCells {
  std::vector<std::uint32_t> cell;
  std::vector<double> fraction;
  std::size_t size() const { return cell.size(); }
};

SphereCells sphere_cells(const Grid& grid, const SphereShape& sphere, int subdivisions);

// α_s = Σ_j ε_sj: adds one sphere's fractions into a cell field (several spheres may share a cell).
void add_sphere_fraction(const SphereCells& cells, Field& alpha_s);

}  // namespace fictio
