// The particles' integration (core/dem/integration.hpp): the reference loop against the
// velocity-Verlet formulas [Eqs. 23–24], and the AVX-512 loop of a bed of one particle kind
// against the same formulas written out operation by operation and, in GCC's optimized build,
// against the reference loop, bit for bit.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "core/dem/dem_solver.hpp"
#include "core/dem/integration.hpp"
#include "helpers.hpp"
#include "tests/relative.hpp"

using namespace fictio::dem;
using namespace fictio::dem::detail;
using namespace fictio::dem::test;

namespace {
// n particles' arrays filled with values of several magnitudes, as a bed's are
struct Arrays {
  std::vector<V3> x, v, w, f, t, ext, x_ref;
  explicit Arrays(std::size_t n, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto fill = [&](std::vector<V3>& a, double scale) {
      a.resize(n);
      for (V3& e : a) e = V3{scale * u(rng), scale * u(rng), scale * u(rng)};
    };
    fill(x, 0.1), fill(v, 0.5), fill(w, 30.0), fill(f, 1e-3), fill(t, 1e-7), fill(ext, 1e-4);
    x_ref = x;
    for (V3& e : x_ref) e += V3{1e-4 * u(rng), 1e-4 * u(rng), 1e-4 * u(rng)};
  }
  ParticleMotion motion(bool with_ext) {
    return {x.data(),     v.data(), w.data(), f.data(), t.data(), with_ext ? ext.data() : nullptr,
            x_ref.data(), nullptr,  nullptr};
  }
  bool same_bits(const Arrays& o) const {
    auto eq = [](const std::vector<V3>& a, const std::vector<V3>& b) {
      return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(V3)) == 0;
    };
    return eq(x, o.x) && eq(v, o.v) && eq(w, o.w) && eq(f, o.f) && eq(t, o.t);
  }
};
bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// A product the compiler cannot fuse with the sum it feeds (out of line): the model below
// rounds each operation where the vector loop does, whatever the compiler's contraction.
[[gnu::noinline]] double mul(double a, double b) { return a * b; }

// The vector loop's arithmetic, particle by particle: dv = h fma(f, 1/m, g), dw = (h/I) T,
// v + dv per kick, x = fma(Δt, v, x), |x − x_ref|² = fma(z, z, fma(x, x, y y)), the larger
// kept.
double model(const ParticleMotion& p, std::size_t i0, std::size_t i1, double uim, double uii,
             const KickDrift& k, double acc) {
  const double hi = mul(k.h, uii);
  for (std::size_t i = i0; i < i1; ++i) {
    double d[3];
    for (int c = 0; c < 3; ++c) {
      const double f = p.ext ? p.f[i][c] + p.ext[i][c] : p.f[i][c];
      const double dv = mul(k.h, std::fma(f, uim, k.g[c])), dw = mul(hi, p.t[i][c]);
      double v = p.v[i][c], w = p.w[i][c];
      for (int n = 0; n < k.kicks; ++n) v = v + dv, w = w + dw;
      p.v[i][c] = v, p.w[i][c] = w;
      if (!k.drift) continue;
      p.x[i][c] = std::fma(k.dt, v, p.x[i][c]);
      p.f[i][c] = 0.0, p.t[i][c] = 0.0;
      d[c] = p.x[i][c] - p.x_ref[i][c];
    }
    if (k.drift) acc = std::max(acc, std::fma(d[2], d[2], std::fma(d[0], d[0], mul(d[1], d[1]))));
  }
  return acc;
}
}  // namespace

TEST_SUITE("dem_integration") {
  TEST_CASE("the reference loop: half kicks, drift and the skin's displacement [Eqs. 23-24]") {
    // one particle of 1/m = 2, 1/I = 5: two half kicks with F and T, a drift of Δt, F and T
    // zeroed, and |x − x_ref|² returned where it exceeds acc
    const double im = 2.0, ii = 5.0, dt = 1e-4, h = 0.5 * dt;
    const V3 g{0.0, 0.0, -9.81};
    std::vector<V3> x{{0.1, 0.2, 0.3}}, v{{1.0, -1.0, 0.5}}, w{{10.0, 0.0, -10.0}},
        f{{0.3, 0.2, 0.1}}, t{{1e-3, 2e-3, 3e-3}}, x_ref{{0.1, 0.2, 0.3}};
    const double inv_mass = im, inv_inertia = ii;
    const ParticleMotion p{x.data(), v.data(),     w.data(),  f.data(),    t.data(),
                           nullptr,  x_ref.data(), &inv_mass, &inv_inertia};
    const double acc =
        integrate_scalar<false>(p, 0, 1, 0.0, 0.0, KickDrift{h, dt, g, 2, true}, 0.0);
    const V3 v1{1.0 + dt * (im * 0.3), -1.0 + dt * (im * 0.2), 0.5 + dt * (im * 0.1 - 9.81)};
    const V3 w1{10.0 + dt * ii * 1e-3, dt * ii * 2e-3, -10.0 + dt * ii * 3e-3};
    for (int d = 0; d < 3; ++d) {
      CHECK(v[0][d] == doctest::Approx(v1[d]).epsilon(1e-14));
      CHECK(w[0][d] == doctest::Approx(w1[d]).epsilon(1e-14));
      CHECK(x[0][d] == doctest::Approx(x_ref[0][d] + dt * v1[d]).epsilon(1e-14));
      CHECK(f[0][d] == 0.0);
      CHECK(t[0][d] == 0.0);
    }
    CHECK(acc == doctest::Approx(dt * dt * norm2(v1)).epsilon(1e-12));
    // a fixed particle (1/m = 0) keeps its velocity and position; its F and T are zeroed
    const double fixed = 0.0;
    const ParticleMotion q{x.data(), v.data(),     w.data(), f.data(),    t.data(),
                           nullptr,  x_ref.data(), &fixed,   &inv_inertia};
    const V3 x0 = x[0], v0 = v[0], w0 = w[0];
    f[0] = V3{1.0, 1.0, 1.0}, t[0] = V3{1.0, 1.0, 1.0};
    CHECK(integrate_scalar<false>(q, 0, 1, 0.0, 0.0, KickDrift{h, dt, g, 1, true}, 0.25) == 0.25);
    for (int d = 0; d < 3; ++d) {
      CHECK(x[0][d] == x0[d]);
      CHECK(v[0][d] == v0[d]);
      CHECK(w[0][d] == w0[d]);
      CHECK(f[0][d] == 0.0);
      CHECK(t[0][d] == 0.0);
    }
  }

  TEST_CASE("the AVX-512 loop: the formulas' and the reference loop's bits" *
            doctest::skip(!kIntegrationAvx512)) {
#if defined(__AVX512F__) && defined(__AVX512VL__)
    const double im = 1.0 / 1.6e-5, ii = 1.0 / 8.5e-12, dt = 7e-5;
    const KickDrift base{0.5 * dt, dt, V3{0.3, -0.2, -9.81}, 1, true};
    // every length of a last group (0 to 7 particles past the full groups) from three offsets
    std::vector<std::size_t> lengths;
    for (std::size_t n = 0; n <= 17; ++n) lengths.push_back(n);
    for (std::size_t n : {23u, 24u, 25u, 166u}) lengths.push_back(n);
    for (std::size_t i0 : {0u, 1u, 5u})
      for (std::size_t n : lengths)
        for (int kicks : {1, 2})
          for (bool drift : {false, true})
            for (bool ext : {false, true}) {
              Arrays a(i0 + n + 9, 1000 * i0 + n), b = a, c = a, d = a;
              // a NaN force in the second group (its displacement ignored, as std::max does)
              // and the largest displacement in the first: a max that let the NaN through or
              // lost the first group would differ
              if (n > 11) {
                for (Arrays* q : {&a, &b, &c, &d})
                  q->f[i0 + 10].y = std::numeric_limits<double>::quiet_NaN();
                for (Arrays* q : {&a, &b, &c, &d}) q->x_ref[i0 + 2].x += 1e-2;
              }
              KickDrift k = base;
              k.kicks = kicks, k.drift = drift;
              const double acc0 = 1e-12;
              const double rv =
                  integrate_uniform_avx512(a.motion(ext), i0, i0 + n, im, ii, k, acc0);
              const double rm = model(b.motion(ext), i0, i0 + n, im, ii, k, acc0);
              INFO("i0 " << i0 << ", n " << n << ", kicks " << kicks << ", drift " << drift
                         << ", ext " << ext);
              CHECK(a.same_bits(b));  // the particles outside the range untouched in both
              CHECK(same_bits(rv, rm));
#if defined(__GNUC__) && !defined(__clang__) && defined(__OPTIMIZE__)
              // GCC's optimized reference loop, through the dispatch and without it
              const double rs = integrate_scalar<true>(c.motion(ext), i0, i0 + n, im, ii, k, acc0);
              CHECK(c.same_bits(a));
              CHECK(same_bits(rs, rv));
              CHECK(same_bits(integrate<true>(d.motion(ext), i0, i0 + n, im, ii, k, acc0), rv));
              CHECK(d.same_bits(a));
#endif
            }
    // the lanes past a range's end do not count: zero-filled, they would move under gravity
    // alone (|Δx|² ≈ (Δt² g)²), while the range's particles are held (F = −m g) and do not
    for (std::size_t n : {1u, 3u, 9u}) {
      Arrays a(n, 7), b = a;
      const KickDrift k{0.5 * dt, dt, V3{0.0, 0.0, -1e4}, 2, true};
      for (Arrays* q : {&a, &b})
        for (std::size_t i = 0; i < n; ++i)
          q->f[i] = V3{0.0, 0.0, 1e4 / im}, q->v[i] = V3{}, q->x_ref[i] = q->x[i];
      const double rv = integrate_uniform_avx512(a.motion(false), 0, n, im, ii, k, 0.0);
      CHECK(rv < 1e-20);
      CHECK(same_bits(rv, model(b.motion(false), 0, n, im, ii, k, 0.0)));
    }
#endif
  }

  // What the coupled step's corrected explicit coupling adds for a change of the held gas force
  // (core/step/coupled.cpp) must be what run(n) gives: one free particle and one free sphere
  // with gravity, run with and without an extra held force; their differences against
  // held_acceleration_response.
  TEST_CASE("held_acceleration_response is what run(n) adds for an extra held force") {
    DemParameters prm = free_space(ContactLaw::from(800, 200, 0.9, 0.5), 7e-5, {0.1, 0.1, 0.1});
    prm.gravity = {0, 0, -9.81};
    const V3 extra{3e-5, -2e-5, 1e-4};  // N
    const V3 torque{1e-6, 0, -2e-6};    // N m, the sphere's
    for (const int n : {1, 4, 7}) {
      CAPTURE(n);
      DemState out[2];
      for (int with = 0; with < 2; ++with) {
        ParticleStore p;
        p.add({0.02, 0.05, 0.05}, kR, kRho, {0.1, 0, 0.2});
        p.external_force.assign(1, with ? extra : V3{});
        std::vector<SphereBody> spheres{SphereBody::make({0.07, 0.05, 0.05}, 0.01, 1530.0, false)};
        spheres[0].external_force = with ? 100.0 * extra : V3{};
        spheres[0].external_torque = with ? torque : V3{};
        DemSolver s(prm, std::move(p), spheres);
        s.run(n);
        out[with] = s.state();
      }
      const HeldAccelerationResponse r = held_acceleration_response(prm.dt_s, n);
      const ParticleStore &p0 = out[0].particles, &p1 = out[1].particles;
      const V3 a = extra * p0.inv_mass[0];
      const SphereBody &b0 = out[0].spheres[0], &b1 = out[1].spheres[0];
      const V3 ab = 100.0 * extra * b0.inv_mass(), alpha = torque * b0.inv_inertia();
      for (int d = 0; d < 3; ++d) {
        // relative: a difference of positions near 0.05 m keeps 8–9 digits at n = 1 (Δx ≈ 3e-9
        // m); a wrong factor (the ½, a step too many) is off by 15 % or more
        const double tol = 1e-6;
        CHECK(p1.velocity[0][d] - p0.velocity[0][d] ==
              fictio::test::relative(a[d] * r.velocity_s, tol));
        CHECK(p1.position[0][d] - p0.position[0][d] ==
              fictio::test::relative(a[d] * r.position_s2, tol));
        CHECK(b1.velocity[d] - b0.velocity[d] == fictio::test::relative(ab[d] * r.velocity_s, tol));
        CHECK(b1.position[d] - b0.position[d] ==
              fictio::test::relative(ab[d] * r.position_s2, tol));
        CHECK(b1.omega[d] - b0.omega[d] == fictio::test::relative(alpha[d] * r.velocity_s, tol));
      }
    }
  }
}
