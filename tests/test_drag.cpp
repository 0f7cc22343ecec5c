// Drag laws [Eqs. 10–14, 30] and the FPM mixture rule [Eqs. 8, 15, 22]: values by branch and limit.
#include <doctest/doctest.h>

#include <cmath>

#include "core/drag/drag_law.hpp"
#include "core/fpm/exchange.hpp"
#include "core/fpm/fpm.hpp"
#include "core/fractions/sphere_fraction.hpp"
#include "core/gas/simple.hpp"
#include "tests/relative.hpp"

using namespace fictio;
using fictio::test::relative;

namespace {
const GasProperties air{1.205, 1.81e-5};
// Hand-written reference formulas, straight from docs/model.md §5.
double ergun_ref(double eps, double d, double slip) {
  const double re = slip * air.density_kg_m3 * eps * d / air.viscosity_Pa_s;
  return air.viscosity_Pa_s * (1 - eps) / (d * d * eps) * (150 * (1 - eps) + 1.75 * re);
}
double wen_yu_ref(double eps, double d, double slip) {
  const double re = slip * air.density_kg_m3 * eps * d / air.viscosity_Pa_s;
  const double cd = re > 1000 ? 0.43 : 24 * (1 + 0.15 * std::pow(re, 0.687)) / re;
  return 0.75 * cd * air.viscosity_Pa_s * (1 - eps) / (d * d) * std::pow(eps, -2.7) * re;
}
}  // namespace

TEST_CASE("unit: Ergun branch (eps <= 0.8) [Eq. 10]") {
  const ErgunWenYu law;
  for (double eps : {0.26, 0.4, 0.8})
    for (double slip : {0.0, 0.01, 2.8})
      CHECK(law.beta(eps, 2e-3, slip, air) == relative(ergun_ref(eps, 2e-3, slip), 1e-12));
  // ε = 0.4, d = 2 mm, u0 = 1.127 m/s: ε dp/dz = β u0/ε gives Ergun's 16,858 Pa/m
  const double u0 = 1.127, beta = law.beta(0.4, 2e-3, u0 / 0.4, air);
  CHECK(beta * u0 / (0.4 * 0.4) == relative(16857.8, 1e-4));
}

TEST_CASE("unit: Wen-Yu branch (eps > 0.8) with Schiller-Naumann and Newton [Eqs. 11-13]") {
  const ErgunWenYu law;
  // Re < 1000 (Schiller–Naumann) and Re > 1000 (Newton, C_D = 0.43)
  for (double slip : {0.05, 1.0, 5.0, 20.0}) {
    CAPTURE(slip);
    CHECK(law.beta(0.9, 2e-3, slip, air) == relative(wen_yu_ref(0.9, 2e-3, slip), 1e-12));
  }
  CHECK(particle_reynolds(0.9, 2e-3, 20.0, air) > 1000.0);
  CHECK(drag_cd_schiller_naumann(2000.0, 0.43) == 0.43);
  // Re → 0: C_D Re → 24, β finite and equal to the Stokes limit
  const double stokes = 0.75 * 24 * air.viscosity_Pa_s * 0.1 / (4e-6) * std::pow(0.9, -2.7);
  CHECK(law.beta(0.9, 2e-3, 0.0, air) == relative(stokes, 1e-12));
  CHECK(law.beta(0.9, 2e-3, 1e-9, air) == relative(stokes, 1e-5));  // 0.15 Re^0.687 ≈ 2e-6
}

TEST_CASE("unit: Di Felice law behind the same interface") {
  const DragLaw law = make_drag_law("di-felice");
  const double eps = 0.6, d = 2e-3, slip = 1.0;
  const double re = particle_reynolds(eps, d, slip, air);
  const double cd = std::pow(0.63 + 4.8 / std::sqrt(re), 2);
  const double chi = 3.7 - 0.65 * std::exp(-std::pow(1.5 - std::log10(re), 2) / 2);
  const double ref =
      0.75 * cd * re * air.viscosity_Pa_s * (1 - eps) / (d * d) * std::pow(eps, 1 - chi);
  CHECK(drag_beta(law, eps, d, slip, air) == relative(ref, 1e-12));
  CHECK_THROWS_AS(make_drag_law("wen-yu-typo"), std::invalid_argument);
}

TEST_CASE("physics: Di Felice's voidage function with chi = 3.7 is Wen-Yu's") {
  // Di Felice (Int. J. Multiphase Flow 20, 1994) fits F = F_0 ε^(−χ) with χ ≈ 3.7 at large and
  // small Re, the voidage dependence of Wen & Yu (1966): in β at one Re (C_D cancels) the two
  // laws must scale alike with ε. At Re = 1e5, χ = 3.698: β_DF/β_WY equal at ε = 0.85 and 0.95
  // within 0.1 % (ε^0.002); one power of ε off would give 12 %.
  const DragLaw felice = make_drag_law("di-felice"), wen_yu = ErgunWenYu{};
  auto ratio = [&](double eps) {
    const double re = 1e5, d = 2e-3, slip = re * air.viscosity_Pa_s / (air.density_kg_m3 * eps * d);
    return drag_beta(felice, eps, d, slip, air) / drag_beta(wen_yu, eps, d, slip, air);
  };
  CHECK(ratio(0.85) == relative(ratio(0.95), 1e-3));
}

TEST_CASE("unit: FPM mixture, particles only, sphere only, mixed, and alpha_s = 1") {
  const DragLaw law = ErgunWenYu{};
  FpmParameters fpm;
  fpm.particle_diameter_m = 2e-3;
  fpm.fictitious_diameter_m = 1e-3;
  fpm.fictitious_fraction = 0.74;
  fpm.beta_inside = beta_inside_from_factor(1000.0, 2e-3, 1.127, air);
  const double slip = 1.5;

  SUBCASE("particles only: the classic DEM-CFD drag with d_p") {
    CHECK(fpm_void_fraction(0.6, 0.0, 0.74) == doctest::Approx(0.4));
    CHECK(fpm_mean_diameter(0.6, 0.0, fpm) == doctest::Approx(2e-3));
    CHECK(fpm_beta(law, fpm, air, 0.6, 0.0, slip) == doctest::Approx(ergun_ref(0.4, 2e-3, slip)));
  }
  SUBCASE("sphere only, cut cell: fictitious particles of d_fic") {
    const double eps = 1 - 0.5 * 0.74;  // [Eq. 8]
    CHECK(fpm_mean_diameter(0.0, 0.5, fpm) == doctest::Approx(1e-3));
    CHECK(fpm_beta(law, fpm, air, 0.0, 0.5, slip) == doctest::Approx(ergun_ref(eps, 1e-3, slip)));
  }
  SUBCASE("mixed cell: Sauter mean [Eq. 22]") {
    const double ep = 0.3, as = 0.4, fic = as * 0.74, eps = 1 - ep - fic;
    const double d = (ep + fic) / (ep / 2e-3 + fic / 1e-3);
    CHECK(fpm_mean_diameter(ep, as, fpm) == doctest::Approx(d));
    CHECK(d > 1e-3);
    CHECK(d < 2e-3);
    CHECK(fpm_beta(law, fpm, air, ep, as, slip) == doctest::Approx(ergun_ref(eps, d, slip)));
  }
  SUBCASE("dilute cut cell uses Wen-Yu") {
    const double as = 0.1, eps = 1 - 0.074;
    CHECK(fpm_beta(law, fpm, air, 0.0, as, slip) == doctest::Approx(wen_yu_ref(eps, 1e-3, slip)));
  }
  SUBCASE(
      "alpha_s = 1: beta set directly, 10^3 x beta_Ergun(0.4, d_p) at Re = rho u0 d_p / mu [Eq. "
      "30]") {
    const double re = air.density_kg_m3 * 1.127 * 2e-3 / air.viscosity_Pa_s;
    const double ref = 1000 * air.viscosity_Pa_s * 0.6 / (4e-6 * 0.4) * (90 + 1.75 * re);
    CHECK(fpm.beta_inside == doctest::Approx(ref));
    CHECK(fpm_beta(law, fpm, air, 0.0, 1.0, 0.0) == fpm.beta_inside);
    CHECK(fpm_beta(law, fpm, air, 0.0, 1.0, 10.0) == fpm.beta_inside);
  }
  SUBCASE("gas only") { CHECK(fpm_beta(law, fpm, air, 0.0, 0.0, slip) == 0.0); }
  SUBCASE("solid velocity of the mixture [Eq. 15]") {
    const double ep = 0.3, as = 0.4;
    const double u = fpm_solid_velocity(ep, 0.2, as, -0.5, 0.74);
    CHECK(u == doctest::Approx((0.3 * 0.2 + 0.4 * 0.74 * -0.5) / (0.3 + 0.4 * 0.74)));
  }
}

TEST_CASE(
    "physics: fixed-sphere load of a spinning sphere in still gas opposes the spin [Eqs. 27-28]") {
  // gas at rest, p = 0: each sphere cell pushes back on the surface motion ω × r with
  // f = −ε_sj V β ε_fic/(1 − ε) (ω × r), so T = Σ r × f, T_z = −ω Σ ε_sj V κ (r_x² + r_y²) < 0,
  // written out here; no net force and no torque off the axis (symmetric sphere on a cell node)
  Grid g;
  g.n = {8, 8, 8};
  g.cell_size_m = 0.01;
  const GasSolver gas(g, GasParameters{});
  FpmParameters fpm;
  const Vec3 centre{0.04, 0.04, 0.04};
  const SphereCells sc = sphere_cells(g, SphereShape{centre, 0.025}, 10);
  Field alpha(g.cell_count(), 0.0), eps(g.cell_count(), 1.0), beta(g.cell_count(), 0.0);
  add_sphere_fraction(sc, alpha);
  for (std::size_t c = 0; c < alpha.size(); ++c) {
    eps[c] = fpm_void_fraction(0.0, alpha[c], fpm.fictitious_fraction);
    beta[c] = alpha[c] > 0.0 ? 5e4 : 0.0;
  }
  SphereMotion motion;
  motion.centre_m = centre;
  const double w = 3.0;
  motion.angular_velocity_rad_s = {0.0, 0.0, w};
  CellExchange exchange;
  cell_exchange(gas, eps, beta, exchange);
  const FluidLoad load = sphere_load(g, exchange, sc, motion, fpm.fictitious_fraction);
  double expected = 0.0;
  for (std::size_t m = 0; m < sc.size(); ++m) {
    const std::size_t c = sc.cell[m];
    const int i = int(c % 8), j = int((c / 8) % 8), k = int(c / 64);
    const Vec3 x = g.cell_centre(i, j, k);
    const double rx = x[0] - centre[0], ry = x[1] - centre[1];
    expected -= w * sc.fraction[m] * g.cell_volume() * beta[c] * fpm.fictitious_fraction /
                (1.0 - eps[c]) * (rx * rx + ry * ry);
  }
  REQUIRE(expected < 0.0);
  CHECK(load.torque_Nm[2] == relative(expected, 1e-12));
  CHECK(std::abs(load.torque_Nm[0]) < 1e-12 * std::abs(expected));
  CHECK(std::abs(load.torque_Nm[1]) < 1e-12 * std::abs(expected));
  for (int d = 0; d < 3; ++d) CHECK(std::abs(load.force_N[d]) < 1e-12 * std::abs(expected) / 0.025);
}
