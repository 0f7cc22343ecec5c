#include "core/fractions/sphere_fraction.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace fictio {

SphereCells sphere_cells(const Grid& grid, const SphereShape& sphere, int subdivisions) {
  if (subdivisions < 1) throw std::invalid_argument("sphere_cells: subdivisions must be >= 1");
  const double h = grid.cell_size_m, r = sphere.radius_m, r2 = r * r;
  std::array<int, 3> lo{}, hi{};
  for (int d = 0; d < 3; ++d) {
    lo[d] = std::max(0, int(std::floor((sphere.centre_m[d] - r - grid.origin_m[d]) / h)));
    hi[d] =
        std::min(grid.n[d] - 1, int(std::floor((sphere.centre_m[d] + r - grid.origin_m[d]) / h)));
  }
  SphereCells out;
  const int n = subdivisions;
  const double sub = h / n, inv_n3 = 1.0 / (double(n) * n * n);
  // a cut cell's sub-cell centres along x (the same for each of its rows) and a count per x,
  // padded to a multiple of 8 (+∞: never inside; nor are those counts summed): each row's tests
  // then run as whole vectors, the counts summed once per cell (the same tests as one point at a
  // time, so the same counts)
  const int nx = (n + 7) / 8 * 8;
  std::vector<double> xs(static_cast<std::size_t>(nx), std::numeric_limits<double>::infinity());
  std::vector<int> count(static_cast<std::size_t>(nx));
  double* const xv = xs.data();
  int* const cv = count.data();
  for (int k = lo[2]; k <= hi[2]; ++k)
    for (int j = lo[1]; j <= hi[1]; ++j)
      for (int i = lo[0]; i <= hi[0]; ++i) {
        const Vec3 c0{grid.origin_m[0] + i * h, grid.origin_m[1] + j * h, grid.origin_m[2] + k * h};
        // nearest and farthest point of the cell box from the centre
        double near2 = 0.0, far2 = 0.0;
        for (int d = 0; d < 3; ++d) {
          const double a = c0[d] - sphere.centre_m[d], b = a + h;
          const double nd = (a > 0.0) ? a : (b < 0.0 ? b : 0.0);
          const double fd = std::max(std::abs(a), std::abs(b));
          near2 += nd * nd;
          far2 += fd * fd;
        }
        if (near2 >= r2) continue;  // box does not meet the sphere
        double fraction = 1.0;      // all 8 corners inside
        if (far2 > r2) {
          for (int a = 0; a < n; ++a) xv[a] = c0[0] + (a + 0.5) * sub - sphere.centre_m[0];
          std::fill(count.begin(), count.end(), 0);
          for (int c = 0; c < n; ++c) {
            const double z = c0[2] + (c + 0.5) * sub - sphere.centre_m[2];
            for (int b = 0; b < n; ++b) {
              const double y = c0[1] + (b + 0.5) * sub - sphere.centre_m[1];
              const double yz2 = y * y + z * z;
              for (int a = 0; a < nx; ++a) cv[a] += (xv[a] * xv[a] + yz2 < r2);
            }
          }
          int inside = 0;
          for (int a = 0; a < n; ++a) inside += cv[a];
          fraction = inside * inv_n3;
        }
        if (fraction > 0.0) {
          out.cell.push_back(std::uint32_t(grid.cell(i, j, k)));
          out.fraction.push_back(fraction);
        }
      }
  return out;
}

void add_sphere_fraction(const SphereCells& cells, Field& alpha_s) {
  for (std::size_t m = 0; m < cells.size(); ++m) alpha_s[cells.cell[m]] += cells.fraction[m];
}

}  // namespace fictio
