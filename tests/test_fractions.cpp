// Sphere volume fraction by subdivision [§3, Eq. 18].
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "core/fractions/bed_measures.hpp"
#include "core/fractions/sphere_fraction.hpp"
#include "tests/relative.hpp"

using namespace fictio;
using fictio::test::relative;

namespace {
Grid cube_grid(int n, double h) {
  Grid g;
  g.n = {n, n, n};
  g.cell_size_m = h;
  return g;
}
double volume(const Grid& g, const SphereCells& sc) {
  double v = 0.0;
  for (double f : sc.fraction) v += f * g.cell_volume();
  return v;
}
}  // namespace

TEST_CASE("physics: sum of eps_sj V_cell matches pi d^3/6 and the error falls with subdivisions") {
  // d_s/Δx = 8 as in §8.2; RMS relative error over 32 random centres.
  const Grid g = cube_grid(30, 0.005);
  const double d = 0.04, exact = M_PI / 6.0 * d * d * d;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> centre(0.07, 0.08);
  std::vector<SphereShape> spheres;
  for (int t = 0; t < 32; ++t)
    spheres.push_back({{centre(rng), centre(rng), centre(rng)}, 0.5 * d});
  double previous = 1.0;
  for (int n : {1, 2, 4, 8, 16}) {
    double sum_sq = 0.0;
    for (const auto& s : spheres)
      sum_sq += std::pow((volume(g, sphere_cells(g, s, n)) - exact) / exact, 2);
    const double rms = std::sqrt(sum_sq / spheres.size());
    CAPTURE(n);
    CAPTURE(rms);
    CHECK(rms <
          previous);  // falls monotonically (about n^-2: 1.5e-2, 3.9e-3, 1.0e-3, 2.1e-4, 5.4e-5)
    previous = rms;
  }
  CHECK(previous < 1e-4);  // n = 16: within 0.01% of π d³/6
}

TEST_CASE("unit: a cut cell's eps_sj is its sub-cell centres inside, counted one by one") {
  // sphere_cells tests the centres of a cell's rows as vectors padded past n; the fraction must
  // be the count of the centres (x, y, z) with x² + y² + z² < r², the same test point by point,
  // for n a multiple of 8 and not, spheres centred anywhere in the grid (some cut by its faces),
  // on cell corners and on the sub-cells' planes
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Grid g = cube_grid(24, 0.005);
  const double h = g.cell_size_m;
  int cut = 0;
  for (int n : {1, 3, 7, 8, 10, 13, 16, 17}) {
    for (int t = 0; t < 12; ++t) {
      Vec3 c{0.12 * u(rng), 0.12 * u(rng), 0.12 * u(rng)};
      const double step = t % 3 == 0 ? h : (t % 3 == 1 ? h / n : 0.0);
      if (step > 0.0)
        for (int d = 0; d < 3; ++d) c[d] = step * std::round(c[d] / step);
      const SphereShape s{c, 0.004 + 0.03 * u(rng)};
      const SphereCells sc = sphere_cells(g, s, n);
      const double r2 = s.radius_m * s.radius_m, sub = h / n;
      for (std::size_t m = 0; m < sc.size(); ++m) {
        const std::size_t cell = sc.cell[m];
        const Vec3 c0{h * double(cell % 24), h * double((cell / 24) % 24), h * double(cell / 576)};
        double far2 = 0.0;  // the farthest corner, as sphere_cells finds it
        for (int d = 0; d < 3; ++d) {
          const double a = c0[d] - c[d], b = a + h;
          far2 += std::max(std::abs(a), std::abs(b)) * std::max(std::abs(a), std::abs(b));
        }
        if (far2 <= r2) continue;  // all corners inside: exactly 1, not counted
        int inside = 0;            // (the sums in sphere_cells' order: x² + (y² + z²))
        for (int kz = 0; kz < n; ++kz)
          for (int jy = 0; jy < n; ++jy) {
            const double y = c0[1] + (jy + 0.5) * sub - c[1], z = c0[2] + (kz + 0.5) * sub - c[2];
            const double yz2 = y * y + z * z;
            for (int ix = 0; ix < n; ++ix) {
              const double x = c0[0] + (ix + 0.5) * sub - c[0];
              inside += x * x + yz2 < r2;
            }
          }
        CAPTURE(n);
        CAPTURE(cell);
        REQUIRE(sc.fraction[m] == inside * (1.0 / (double(n) * n * n)));
        ++cut;
      }
    }
  }
  CHECK(cut > 1000);
}

TEST_CASE("unit: cells fully inside are exactly 1, cells clear of the surface are absent") {
  const Grid g = cube_grid(20, 0.005);
  const SphereShape s{{0.0503, 0.0497, 0.0511}, 0.021};
  const SphereCells sc = sphere_cells(g, s, 6);
  const double h = g.cell_size_m;
  int full = 0;
  for (std::size_t m = 0; m < sc.size(); ++m) {
    const std::size_t c = sc.cell[m];
    const int i = int(c % 20), j = int((c / 20) % 20), k = int(c / 400);
    bool all_in = true;
    for (int corner = 0; corner < 8; ++corner) {
      const double x = (i + (corner & 1)) * h - s.centre_m[0],
                   y = (j + ((corner >> 1) & 1)) * h - s.centre_m[1],
                   z = (k + ((corner >> 2) & 1)) * h - s.centre_m[2];
      all_in &= x * x + y * y + z * z < s.radius_m * s.radius_m;
    }
    if (all_in) {
      CHECK(sc.fraction[m] == 1.0);
      ++full;
    }
    CHECK(sc.fraction[m] > 0.0);
    CHECK(sc.fraction[m] <= 1.0);
    // every listed cell's box meets the sphere
    const Vec3 ctr = g.cell_centre(i, j, k);
    const double dist =
        std::sqrt(std::pow(ctr[0] - s.centre_m[0], 2) + std::pow(ctr[1] - s.centre_m[1], 2) +
                  std::pow(ctr[2] - s.centre_m[2], 2));
    CHECK(dist < s.radius_m + 0.5 * std::sqrt(3.0) * h);
  }
  CHECK(full > 0);
}

TEST_CASE("unit: several spheres may share a cell") {
  const Grid g = cube_grid(4, 0.01);
  Field alpha(g.cell_count(), 0.0);
  // two small spheres inside cell (1,1,1), each 1/8 of... computed by subdivision
  const SphereShape a{{0.013, 0.015, 0.015}, 0.002}, b{{0.017, 0.015, 0.015}, 0.0015};
  const SphereCells ca = sphere_cells(g, a, 32), cb = sphere_cells(g, b, 32);
  add_sphere_fraction(ca, alpha);
  add_sphere_fraction(cb, alpha);
  const std::size_t c = g.cell(1, 1, 1);
  const double expected =
      (4.0 / 3.0 * M_PI * (std::pow(0.002, 3) + std::pow(0.0015, 3))) / g.cell_volume();
  CHECK(ca.size() == 1);
  CHECK(cb.size() == 1);
  CHECK(alpha[c] == relative(expected, 0.03));  // 32³ sub-cells resolve r = 0.15 h to ~3%
}

TEST_CASE("unit: the bed's surface and bubble fraction from the void fraction") {
  Grid g;
  g.n = {4, 4, 20};
  g.cell_size_m = 0.005;
  const std::size_t layer = 16;
  Field eps(g.cell_count(), 1.0);                                     // freeboard
  for (std::size_t c = 0; c < 10 * layer; ++c) eps[c] = 0.45;         // a bed of 10 layers
  for (std::size_t c = 5 * layer; c < 6 * layer; ++c) eps[c] = 0.95;  // a slug across layer 5
  for (int i = 0; i < 3; ++i) eps[g.cell(i, 1, 2)] = 0.9;  // a bubble of 3 cells in layer 2
  eps[g.cell(0, 0, 12)] = 0.3;  // a splash above the bed: its layer's mean stays above 0.8
  const BedMeasures m = bed_measures(g, eps);
  CHECK(m.surface_height_m == doctest::Approx(10 * 0.005).epsilon(1e-12));
  CHECK(m.bubble_fraction == doctest::Approx((16.0 + 3.0) / 160.0).epsilon(1e-12));
  // a cell exactly at the level is not a bubble; no bed at all gives zeros
  eps[g.cell(3, 3, 0)] = 0.8;
  CHECK(bed_measures(g, eps).bubble_fraction == doctest::Approx(19.0 / 160.0).epsilon(1e-12));
  const BedMeasures none = bed_measures(g, Field(g.cell_count(), 1.0));
  CHECK(none.surface_height_m == 0.0);
  CHECK(none.bubble_fraction == 0.0);
}
