// Particle deposit (cloud-in-cell): conservation, smoothness, and the zero-sum momentum exchange.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <vector>

#include "core/fractions/particle_deposit.hpp"
#include "tests/relative.hpp"

using namespace fictio;
using fictio::test::relative;

namespace {
struct Cloud {
  std::vector<Vec3> x, u;
  std::vector<double> volume;
};
Cloud random_cloud(const Grid& g, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  Cloud c;
  const Vec3 box = g.box_m();
  for (int i = 0; i < n; ++i) {
    c.x.push_back({U(rng) * box[0], U(rng) * box[1], U(rng) * box[2]});
    c.u.push_back({U(rng) - 0.5, U(rng) - 0.5, U(rng)});
    c.volume.push_back(M_PI / 6 * std::pow(1e-3 + 2e-3 * U(rng), 3));
  }
  return c;
}
// ε_p and U_p of a cloud's particles.
struct Deposited {
  Field eps_p;
  std::array<Field, 3> up;
};
Deposited deposit_cloud(const Grid& g, const Cloud& c) {
  Deposited d;
  d.eps_p.assign(g.cell_count(), 0.0);
  for (auto& f : d.up) f.assign(g.cell_count(), 0.0);
  DepositWork work;
  deposit_particles(
      g, c.x.size(), [&](std::size_t i) { return c.x[i]; },
      [&](std::size_t i) { return c.volume[i]; }, [&](std::size_t i) { return c.u[i]; }, work,
      d.eps_p, &d.up);
  return d;
}
}  // namespace

TEST_CASE("physics: deposit conserves solids volume and momentum exactly, walls included") {
  Grid g;
  g.n = {6, 5, 9};
  g.cell_size_m = 0.005;
  // 40,000 particles: the plane sort's several chunks of 16,384 (a particle lost or counted
  // twice where two chunks meet changes the total by 1/40,000)
  const Cloud c = random_cloud(g, 40000, 3);
  const auto [eps_p, up] = deposit_cloud(g, c);
  const double total = std::accumulate(c.volume.begin(), c.volume.end(), 0.0);
  double deposited = 0.0;
  Vec3 momentum_cells{0, 0, 0}, momentum_particles{0, 0, 0};
  for (std::size_t cell = 0; cell < g.cell_count(); ++cell) {
    deposited += eps_p[cell] * g.cell_volume();
    for (int d = 0; d < 3; ++d) momentum_cells[d] += eps_p[cell] * g.cell_volume() * up[d][cell];
  }
  for (std::size_t i = 0; i < c.x.size(); ++i)
    for (int d = 0; d < 3; ++d) momentum_particles[d] += c.volume[i] * c.u[i][d];
  CHECK(deposited == relative(total, 1e-12));
  for (int d = 0; d < 3; ++d) CHECK(momentum_cells[d] == relative(momentum_particles[d], 1e-10));
}

TEST_CASE(
    "unit: deposit is smooth as a particle crosses a cell face, and interpolation is exact for "
    "linear fields") {
  Grid g;
  g.n = {4, 4, 4};
  g.cell_size_m = 0.01;
  DepositWork work;
  Field eps_p(g.cell_count());
  double previous = -1.0, largest_jump = 0.0;
  for (int s = 0; s <= 100; ++s) {  // x from 0.012 to 0.028: crosses the face at x = 0.02
    const Vec3 x{0.012 + 0.00016 * s, 0.015, 0.015};
    deposit_particles(
        g, 1, [&](std::size_t) { return x; }, [](std::size_t) { return 1e-7; },
        [](std::size_t) {
          return Vec3{0, 0, 0};
        },
        work, eps_p, nullptr);
    const double here = eps_p[g.cell(1, 1, 1)];
    if (previous >= 0.0) largest_jump = std::max(largest_jump, std::abs(here - previous));
    previous = here;
  }
  // centroid rule would jump by V_p/V_cell = 0.1 at the face; CIC changes by ≤ 0.1/100 × 1.6 per
  // step
  CHECK(largest_jump < 0.1 * 0.02);
  // interpolation reproduces a linear field between centres
  Field lin(g.cell_count());
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 4; ++j)
      for (int i = 0; i < 4; ++i) {
        const Vec3 c = g.cell_centre(i, j, k);
        lin[g.cell(i, j, k)] = 2.0 * c[0] - 3.0 * c[1] + 0.5 * c[2];
      }
  const Vec3 p{0.0173, 0.0261, 0.0119};
  CHECK(interpolate_cells(g, lin, p) == relative(2.0 * p[0] - 3.0 * p[1] + 0.5 * p[2], 1e-12));
}

TEST_CASE("physics: drag spread with the interpolation weights sums to the particles' drag") {
  // [Eq. 25] reaction on the gas: spreading f_i with the CIC weights gives Σ_cells = Σ_i f_i.
  Grid g;
  g.n = {5, 5, 5};
  g.cell_size_m = 0.01;
  const Cloud c = random_cloud(g, 2000, 11);
  Field gas_source(g.cell_count(), 0.0);
  DepositWork work;
  scatter_particles(
      g, c.x.size(), [&](std::size_t i) { return c.x[i]; }, work,
      [&](std::uint32_t cell, double w, std::uint32_t i) { gas_source[cell] -= w * c.u[i][2]; });
  double on_gas = std::accumulate(gas_source.begin(), gas_source.end(), 0.0), on_particles = 0.0;
  for (const auto& u : c.u) on_particles += u[2];
  CHECK(on_gas + on_particles == doctest::Approx(0.0).scale(std::abs(on_particles)).epsilon(1e-12));
}

TEST_CASE("unit: the parallel scatter is deterministic") {
  Grid g;
  g.n = {8, 8, 16};
  g.cell_size_m = 0.005;
  const Cloud c = random_cloud(g, 20000, 5);
  auto run = [&]() {
    Field eps_p(g.cell_count());
    DepositWork work;
    deposit_particles(
        g, c.x.size(), [&](std::size_t i) { return c.x[i]; },
        [&](std::size_t i) { return c.volume[i]; }, [&](std::size_t i) { return c.u[i]; }, work,
        eps_p, nullptr);
    return eps_p;
  };
  const Field a = run(), b = run();
  CHECK(a == b);
}

TEST_CASE(
    "unit: stencils found a chunk at a time are cic_stencil's, and cic_stencil's weights are the "
    "trilinear ones, at the walls and above the outlet too") {
  Grid g;
  g.n = {5, 1, 7};  // y: a one-cell direction (no upper side: weight 0, step 0)
  g.cell_size_m = 0.01;
  g.origin_m = {0.1, -0.2, 0.05};
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> U(-0.2, 1.2);  // beyond the box on every side
  std::vector<Vec3> points;
  for (int i = 0; i < 150; ++i)  // chunks of 64, 64 and 22
    points.push_back({g.origin_m[0] + U(rng) * 0.05, g.origin_m[1] + U(rng) * 0.01,
                      g.origin_m[2] + U(rng) * 0.07});
  const double top = g.origin_m[2] + g.n[2] * g.cell_size_m;
  points[5] = {0.125, -0.195, top};                        // the outlet's face: still in the grid
  points[70] = {0.125, -0.195, std::nextafter(top, 1.0)};  // just above it: no cells
  points[149] = g.cell_centre(4, 0, 6);                    // the last centre
  const CicGrid cg(g);
  for (int size : {1, 22, 63, CicChunk::kSize}) {  // chunks of several lengths
    CicChunk chunk;
    for (std::size_t p0 = 0; p0 < points.size(); p0 += std::size_t(size)) {
      const int n = int(std::min<std::size_t>(std::size_t(size), points.size() - p0));
      chunk.find(cg, n, [&](int q) { return points[p0 + std::size_t(q)]; });
      for (int q = 0; q < n; ++q) {
        const CicStencil a = chunk.stencil(cg, q), b = cic_stencil(g, points[p0 + std::size_t(q)]);
        CHECK(a.cell == b.cell);
        CHECK(a.weight == b.weight);  // bit for bit
      }
    }
  }
  // each cell's weight, summed over the stencil's corners (a one-cell direction lists a cell
  // twice with weight 0 once), against Π_d (1 − |x_d − c_d| / h) with the point clamped to the
  // centres' range per direction, and nothing above the outlet
  for (const Vec3& x : points) {
    const CicStencil st = cic_stencil(g, x);
    std::vector<double> w(g.cell_count(), 0.0);
    for (int m = 0; m < 8; ++m) w[st.cell[m]] += st.weight[m];
    const bool above = x[2] > top;
    for (int k = 0; k < g.n[2]; ++k)
      for (int j = 0; j < g.n[1]; ++j)
        for (int i = 0; i < g.n[0]; ++i) {
          const Vec3 c = g.cell_centre(i, j, k);
          double expected = above ? 0.0 : 1.0;
          for (int d = 0; d < 3; ++d) {
            const double lo = g.origin_m[d] + 0.5 * g.cell_size_m,
                         hi = g.origin_m[d] + (g.n[d] - 0.5) * g.cell_size_m;
            const double xd = std::clamp(x[d], lo, hi);
            expected *= std::max(0.0, 1.0 - std::abs(xd - c[d]) / g.cell_size_m);
          }
          CHECK(w[g.cell(i, j, k)] == doctest::Approx(expected).epsilon(1e-12));
        }
  }
}

TEST_CASE(
    "unit: the deposit per cell is the sum of each particle's own stencil, and U_p its mean") {
  // the scatter visits the particles by plane, 64 stencils at a time: each particle must keep
  // its own stencil and volume (totals alone would not notice two particles swapping places)
  Grid g;
  g.n = {6, 5, 4};
  g.cell_size_m = 0.005;
  const Cloud c = random_cloud(g, 3000, 23);  // about 750 a plane: chunks of 64 and a rest
  const auto [eps_p, up] = deposit_cloud(g, c);
  std::vector<double> volume(g.cell_count(), 0.0);
  std::array<std::vector<double>, 3> momentum;
  for (auto& m : momentum) m.assign(g.cell_count(), 0.0);
  for (std::size_t i = 0; i < c.x.size(); ++i) {
    const CicStencil st = cic_stencil(g, c.x[i]);
    for (int m = 0; m < 8; ++m) {
      volume[st.cell[m]] += st.weight[m] * c.volume[i];
      for (int d = 0; d < 3; ++d) momentum[d][st.cell[m]] += st.weight[m] * c.volume[i] * c.u[i][d];
    }
  }
  for (std::size_t cell = 0; cell < g.cell_count(); ++cell) {
    REQUIRE(volume[cell] > 0.0);  // (3000 particles in 120 cells: every cell reached)
    CHECK(eps_p[cell] == relative(volume[cell] / g.cell_volume(), 1e-12));
    for (int d = 0; d < 3; ++d)
      CHECK(up[d][cell] == doctest::Approx(momentum[d][cell] / volume[cell]).epsilon(1e-10));
  }
}
