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
