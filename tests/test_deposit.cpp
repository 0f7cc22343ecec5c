// Particle deposit (cloud-in-cell): conservation, smoothness, and the zero-sum momentum exchange.
#include <doctest/doctest.h>

#include <cmath>
#include <numeric>
#include <random>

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
}  // namespace

TEST_CASE("physics: deposit conserves solids volume and momentum exactly, walls included") {
  Grid g;
  g.n = {6, 5, 9};
  g.cell_size_m = 0.005;
  // 40,000 particles: the plane sort's several chunks of 16,384 (a particle lost or counted
  // twice where two chunks meet changes the total by 1/40,000)
  const Cloud c = random_cloud(g, 40000, 3);
  Field eps_p(g.cell_count());
  std::array<Field, 3> up;
  for (auto& f : up) f.assign(g.cell_count(), 0.0);
  DepositWork work;
  deposit_particles(
      g, c.x.size(), [&](std::size_t i) { return c.x[i]; },
      [&](std::size_t i) { return c.volume[i]; }, [&](std::size_t i) { return c.u[i]; }, work,
      eps_p, &up);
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
