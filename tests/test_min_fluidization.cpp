// Minimum fluidization velocity from a ramped pressure-drop curve (core/step/min_fluidization.hpp)
// on synthetic curves whose u_mf is known: an Ergun-form fixed-bed branch Δp = a u + b u² meeting
// a plateau Δp_fl (Kunii & Levenspiel, Fluidization Engineering, 2nd ed., §3.3: u_mf where the
// fixed-bed line meets the bed weight per area).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "core/step/min_fluidization.hpp"

using namespace fictio;

namespace {
constexpr double kA = 600.0, kB = 400.0, kPlateau = 1140.0;  // Pa/(m/s), Pa/(m/s)², Pa
// the root of a u + b u² = Δp_fl, written out
double exact_umf(double plateau) {
  return (-kA + std::sqrt(kA * kA + 4 * kB * plateau)) / (2 * kB);
}

struct Curve {
  std::vector<double> u, dp;
};
// a ramp from 0.2 to 2.0 m/s in 201 points; past u_mf the pressure drop is `fluidized(u)`
template <class F>
Curve ramp(F fluidized) {
  Curve c;
  for (int i = 0; i <= 200; ++i) {
    const double u = 0.2 + 1.8 * i / 200.0, fixed = kA * u + kB * u * u;
    c.u.push_back(u);
    c.dp.push_back(fixed < kPlateau ? fixed : fluidized(u));
  }
  return c;
}
}  // namespace

TEST_CASE("unit: u_mf of an Ergun branch meeting a flat plateau is where the two meet") {
  const Curve c = ramp([](double) { return kPlateau; });
  CHECK(minimum_fluidization_velocity(c.u, c.dp) ==
        doctest::Approx(exact_umf(kPlateau)).epsilon(1e-9));
}

TEST_CASE(
    "unit: u_mf uses the median pressure drop over the top quarter of the ramp as the plateau") {
  // a bubbling bed's Δp sags past u_mf (docs/min-fluidization: −20 % by the end of the ramp), so
  // the plateau value depends on which points measure it: the rule is the median of the top quarter
  const double u_fl = exact_umf(kPlateau);
  const Curve c =
      ramp([&](double u) { return kPlateau * (1.0 - 0.2 * (u - u_fl) / (2.0 - u_fl)); });
  std::vector<double> top;
  for (std::size_t i = 0; i < c.u.size(); ++i)
    if (c.u[i] >= 2.0 - 0.25 * 1.8) top.push_back(c.dp[i]);
  std::sort(top.begin(), top.end());
  const double median = top[top.size() / 2];  // an odd count (51): the middle value
  REQUIRE(top.size() % 2 == 1);
  CHECK(minimum_fluidization_velocity(c.u, c.dp) ==
        doctest::Approx(exact_umf(median)).epsilon(1e-9));
}

TEST_CASE("unit: u_mf is not found on a curve without a plateau or without a fixed-bed branch") {
  // a pure Ergun curve: the bed never fluidized in the ramp
  const Curve ergun = ramp([](double u) { return kA * u + kB * u * u; });
  CHECK(minimum_fluidization_velocity(ergun.u, ergun.dp) == -1.0);
  // fluidized from the first point: no fixed-bed branch to fit
  const std::vector<double> u{0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8},
      flat(u.size(), kPlateau);
  CHECK(minimum_fluidization_velocity(u, flat) == -1.0);
  // too few points
  CHECK(minimum_fluidization_velocity({0.1, 0.2, 0.3}, {10.0, 20.0, 30.0}) == -1.0);
}

TEST_CASE("unit: u_mf fits only the fixed-bed branch below 0.7 of the plateau") {
  // a knee that overshoots before the bed fluidizes (wall friction, interlocking: Kunii &
  // Levenspiel §3.3) lifts the points between 0.7 Δp_fl and Δp_fl by 5 %; the rule leaves them
  // out of the fit, so u_mf stays where the Ergun branch meets the plateau
  Curve c = ramp([](double) { return kPlateau; });
  for (double& dp : c.dp)
    if (dp >= 0.7 * kPlateau && dp < kPlateau) dp *= 1.05;
  CHECK(minimum_fluidization_velocity(c.u, c.dp) ==
        doctest::Approx(exact_umf(kPlateau)).epsilon(1e-9));
}

TEST_CASE("unit: u_mf is not found while the top quarter of the ramp still rises") {
  // past the Ergun branch the pressure drop keeps rising by 40 % to the end of the ramp (a bed
  // that channels or is held by the walls, not fluidized): across the top quarter it rises by
  // 15 % of its median, more than the 10 % a plateau may, so there is no Δp_fl to read
  const double u_fl = exact_umf(kPlateau);
  const Curve c =
      ramp([&](double u) { return kPlateau * (1.0 + 0.4 * (u - u_fl) / (2.0 - u_fl)); });
  CHECK(minimum_fluidization_velocity(c.u, c.dp) == -1.0);
}

// fluidization_intersection: u_mf where the fixed-bed line meets the plateau, the mean Δp within
// 5 % of the bed weight per area W (Kunii & Levenspiel §3.3; read on the falling branch in
// practice). Here W = kPlateau.
namespace {
// the points of a curve in the order given
Curve points(const std::vector<double>& u, double (*dp)(double)) {
  Curve c;
  for (double x : u) c.u.push_back(x), c.dp.push_back(dp(x));
  return c;
}
double fixed_or_plateau(double u) { return u < 1.05 ? kA * u + kB * u * u : kPlateau; }
// a looser fixed bed, as the falling branch leaves it (smaller a, b: more voids)
constexpr double kA2 = 500.0, kB2 = 330.0;
double loose_or_plateau(double u) { return u < 1.25 ? kA2 * u + kB2 * u * u : kPlateau; }
double exact_umf_loose(double plateau) {
  return (-kA2 + std::sqrt(kA2 * kA2 + 4 * kB2 * plateau)) / (2 * kB2);
}
}  // namespace

TEST_CASE("unit: u_mf at the plateau: a fixed-bed branch and a flat plateau at the bed weight") {
  // fixed bed at u = 0.1 … 1.0 m/s (below 0.7 W up to u = 0.8, the fit's points; 0.9 and 1.0
  // lie between 0.7 W and 0.95 W, in neither the fit nor the window), plateau at W from 1.1 to
  // 2.0: u_mf is the root of a u + b u² = W (1.097 m/s), exactly
  std::vector<double> u;
  for (int i = 1; i <= 20; ++i) u.push_back(0.1 * i);
  const Curve c = points(u, fixed_or_plateau);
  const FluidizationIntersection r = fluidization_intersection(c.u, c.dp, kPlateau);
  CHECK(r.not_found.empty());
  CHECK(r.fixed_bed.points == 8);
  CHECK(r.window_points == 10);
  CHECK(r.plateau_Pa == doctest::Approx(kPlateau).epsilon(1e-12));
  CHECK(r.fixed_bed.a == doctest::Approx(kA).epsilon(1e-9));
  CHECK(r.fixed_bed.b == doctest::Approx(kB).epsilon(1e-9));
  CHECK(r.u_mf_m_per_s == doctest::Approx(exact_umf(kPlateau)).epsilon(1e-9));
}

TEST_CASE("unit: u_mf at the plateau: the falling branch, in falling order, off a looser bed") {
  // the ramp down from 2.0 to 0.1 m/s: fluidized at W, then the looser fixed bed; the order of
  // the points does not matter, the construction gives the root of the looser bed's line
  std::vector<double> u;
  for (int i = 20; i >= 1; --i) u.push_back(0.1 * i);
  const Curve c = points(u, loose_or_plateau);
  const FluidizationIntersection r = fluidization_intersection(c.u, c.dp, kPlateau);
  REQUIRE(r.not_found.empty());
  CHECK(r.u_mf_m_per_s == doctest::Approx(exact_umf_loose(kPlateau)).epsilon(1e-9));
  // the same points rising give the same u_mf
  std::vector<double> u_up(u.rbegin(), u.rend()), dp_up(c.dp.rbegin(), c.dp.rend());
  CHECK(fluidization_intersection(u_up, dp_up, kPlateau).u_mf_m_per_s ==
        doctest::Approx(r.u_mf_m_per_s).epsilon(1e-12));
  // and the rising branch of the denser bed meets W earlier: the loose line lies below it
  CHECK(exact_umf(kPlateau) < r.u_mf_m_per_s);
}

TEST_CASE("unit: u_mf at the plateau: the plateau is the mean over the 5 % window") {
  // a dense falling ramp whose fluidized Δp fluctuates by ±4 % about 1.02 W (bubbles; a bed
  // pushed a little by the walls), and whose fixed-bed knee runs through the window: Δp_fl is
  // the mean of every point within 5 % of W, knee points included, and u_mf the root at it
  const double w = kPlateau / 1.02;
  Curve c;
  for (int i = 0; i <= 400; ++i) {
    const double u = 2.0 - 1.8 * i / 400.0, fixed = kA * u + kB * u * u;
    c.u.push_back(u);
    c.dp.push_back(
        fixed < kPlateau ? fixed : kPlateau * (1.0 + 0.04 * std::sin(2 * 3.14159265 * u / 0.13)));
  }
  double sum = 0.0;
  int in = 0;
  for (double dp : c.dp)
    if (dp >= 0.95 * w && dp <= 1.05 * w) sum += dp, ++in;
  const FluidizationIntersection r = fluidization_intersection(c.u, c.dp, w);
  REQUIRE(r.not_found.empty());
  CHECK(r.window_points == std::size_t(in));
  CHECK(r.plateau_Pa == doctest::Approx(sum / in).epsilon(1e-12));
  CHECK(r.u_mf_m_per_s == doctest::Approx(exact_umf(sum / in)).epsilon(1e-9));
  // points above 1.05 W (the peaks of 1.02 W × 1.04) are out of the mean
  CHECK(r.window_points < std::size_t(std::count_if(
                              c.dp.begin(), c.dp.end(), [&](double p) { return p >= 0.95 * w; })));
}

TEST_CASE(
    "unit: u_mf at the plateau: dips of the fluidized bed below 0.7 Δp_fl are not the fixed bed") {
  // a dense rising ramp, flat at W past the knee but for a dip to 0.6 W over 1.95 … 1.99 m/s (a
  // bubble bursting at the top of the ramp, as in the quick bed's run): the fixed bed is the
  // points below 0.7 Δp_fl at velocities under the window's lowest, so u_mf stays where the
  // Ergun branch meets the plateau
  const Curve flat = ramp([](double) { return kPlateau; });
  Curve c = ramp([](double u) { return u >= 1.95 && u <= 1.99 ? 0.6 * kPlateau : kPlateau; });
  const FluidizationIntersection r0 = fluidization_intersection(flat.u, flat.dp, kPlateau);
  const FluidizationIntersection r = fluidization_intersection(c.u, c.dp, kPlateau);
  REQUIRE(r.not_found.empty());
  CHECK(r.fixed_bed.points == r0.fixed_bed.points);
  CHECK(r.fixed_bed.a == doctest::Approx(kA).epsilon(1e-9));
  CHECK(r.fixed_bed.b == doctest::Approx(kB).epsilon(1e-9));
  CHECK(r.u_mf_m_per_s == doctest::Approx(exact_umf(r.plateau_Pa)).epsilon(1e-9));
  // the top-quarter rule takes the dip into its fit (every point below 0.7 of its plateau)
  CHECK(minimum_fluidization_velocity(c.u, c.dp) !=
        doctest::Approx(minimum_fluidization_velocity(flat.u, flat.dp)).epsilon(1e-3));
}

TEST_CASE("unit: u_mf at the plateau: not found, and why") {
  auto why = [](const Curve& c, double w) { return fluidization_intersection(c.u, c.dp, w); };
  // the ramp stops short: the bed never carries its weight (fixed bed up to 0.93 W)
  const Curve short_ramp = [] {
    Curve c;
    for (int i = 0; i <= 100; ++i) {
      const double u = 0.1 + 0.95 * i / 100.0;
      c.u.push_back(u), c.dp.push_back(kA * u + kB * u * u);
    }
    return c;
  }();
  REQUIRE(short_ramp.dp.back() < 0.95 * kPlateau);
  const FluidizationIntersection a = why(short_ramp, kPlateau);
  CHECK(a.u_mf_m_per_s == -1.0);
  CHECK(a.not_found == "fewer than 3 points within 5 % of the bed weight per area");
  // a fixed-bed curve that only crosses W: past the crossing it lies above the window
  const Curve ergun = ramp([](double u) { return kA * u + kB * u * u; });
  const FluidizationIntersection b = why(ergun, kPlateau);
  CHECK(b.u_mf_m_per_s == -1.0);
  CHECK(b.window_points >= 3);
  CHECK(b.not_found ==
        "fewer than half the points past the intersection within 5 % of the bed weight per area");
  // a bed that climbs 40 % above W past the knee (channels, held by the walls)
  const double u_fl = exact_umf(kPlateau);
  const Curve climbs =
      ramp([&](double u) { return kPlateau * (1.0 + 0.4 * (u - u_fl) / (2.0 - u_fl)); });
  CHECK(why(climbs, kPlateau).not_found == b.not_found);
  // a bed whose Δp sags 30 % below W past the knee: within 5 % only for the first sixth
  const Curve sags =
      ramp([&](double u) { return kPlateau * (1.0 - 0.3 * (u - u_fl) / (2.0 - u_fl)); });
  CHECK(why(sags, kPlateau).not_found == b.not_found);
  // fluidized from the first point: no fixed-bed branch to fit
  std::vector<double> u9{0.2, 0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8};
  const Curve flat{u9, std::vector<double>(u9.size(), kPlateau)};
  CHECK(why(flat, kPlateau).not_found == "fewer than 4 fixed-bed points");
  // a fixed bed whose line reaches W only beyond the ramp (a jump to the plateau at 1.0 m/s)
  Curve jump;
  for (int i = 1; i <= 20; ++i) {
    const double u = 0.1 * i;
    jump.u.push_back(u), jump.dp.push_back(u < 0.95 ? 100.0 * u + 50.0 * u * u : kPlateau);
  }
  REQUIRE((-100.0 + std::sqrt(1e4 + 200.0 * kPlateau)) / 100.0 > 2.0);  // its root: 3.88 m/s
  CHECK(why(jump, kPlateau).not_found == "the intersection lies outside the curve's velocities");
  // no weight, or too few points
  const Curve ok = ramp([](double) { return kPlateau; });
  CHECK(why(ok, 0.0).not_found == "bed weight per area not positive");
  CHECK(why(ok, -1.0).u_mf_m_per_s == -1.0);
  const Curve few{{0.1, 0.2, 0.3}, {10.0, 20.0, 30.0}};
  CHECK(why(few, kPlateau).not_found == "fewer than 8 points");
  // and the flat ramp itself is found, where the two meet (the knee points in the window pull
  // Δp_fl a little below W)
  const FluidizationIntersection f = why(ok, kPlateau);
  CHECK(f.not_found.empty());
  CHECK(f.plateau_Pa < kPlateau);
  CHECK(f.plateau_Pa > 0.99 * kPlateau);
  CHECK(f.u_mf_m_per_s == doctest::Approx(exact_umf(f.plateau_Pa)).epsilon(1e-9));
}
