// Minimum fluidization velocity from a ramped pressure-drop curve (cases/min_fluidization.toml),
// two constructions on the same fixed-bed fit, Δp = a u + b u² (Ergun's form, through the origin,
// least squares over the points below 0.7 Δp_fl):
//
// minimum_fluidization_velocity (the rising ramp, since 2026-12-15): the plateau Δp_fl is the
// median Δp over the top quarter of the ramp; u_mf solves a u + b u² = Δp_fl. Returns −1 when the
// curve has no plateau (the top quarter rises by more than 10 % of Δp_fl across it, by its
// least-squares slope, or u_mf lies inside the top quarter) or too few fixed-bed points. Its
// fixed bed is every point below 0.7 Δp_fl, at any u: on the quick bed the bubbling dips near the
// top of the ramp join the fit, bend it (b < 0), and it finds no root (docs/bubbling-bed.md).
//
// fluidization_intersection (either branch; the common practice reads the falling one, Kunii &
// Levenspiel, Fluidization Engineering, 2nd ed., §3.3): with W the bed weight per area,
//   plateau:   Δp_fl = mean Δp over the window |Δp − W| ≤ 0.05 W
//   fixed bed: the points with Δp < 0.7 Δp_fl and 0 < u < u_w, fitted as above, u_w the lowest
//              velocity in the window: a fluidized bed's Δp that dips below 0.7 Δp_fl (a bubble
//              bursting, near the top of the ramp) is not the fixed bed
//   u_mf:      where the fixed-bed line meets the plateau, a u + b u² = Δp_fl
// Not found (u_mf = −1, `not_found` says why) when W ≤ 0 or the curve has fewer than 8 points;
// fewer than 3 points lie in the window (the bed never carried its weight); fewer than 4 fixed-bed
// points or no root; the root lies outside the curve's (u_min, u_max); or the curve does not stay
// on the plateau: fewer than half the points at u ≥ u_mf lie in the window (a fixed-bed curve that
// only crosses W, a bed that climbs above it or sags below it).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

namespace fictio {

// Δp = a u + b u² through the origin, least squares over the points with Δp below `below` and
// 0 < u < u_below (the fixed bed); `solve` gives the positive u where it reaches `dp`, −1 if none.
struct ErgunFit {
  double a = 0.0, b = 0.0;  // Pa/(m/s), Pa/(m/s)²
  std::size_t points = 0;
  bool valid = false;  // at least 4 points and the normal equations not singular
  double solve(double dp_Pa) const {
    if (!valid) return -1.0;
    double root = -1.0;
    if (std::abs(b) < 1e-12 * std::abs(a)) {
      if (a > 0) root = dp_Pa / a;
    } else {
      const double disc = a * a + 4.0 * b * dp_Pa;
      if (disc >= 0.0) root = (-a + std::sqrt(disc)) / (2.0 * b);
    }
    return root;
  }
};

inline ErgunFit fit_fixed_bed(const std::vector<double>& u, const std::vector<double>& dp,
                              std::size_t n, double below, double u_below = HUGE_VAL) {
  // normal equations of dp = a u + b u²
  double s2 = 0, s3 = 0, s4 = 0, t1 = 0, t2 = 0;
  ErgunFit fit;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(dp[i] < below) || u[i] <= 0.0 || !(u[i] < u_below)) continue;
    const double x = u[i];
    s2 += x * x, s3 += x * x * x, s4 += x * x * x * x, t1 += x * dp[i], t2 += x * x * dp[i];
    ++fit.points;
  }
  if (fit.points < 4) return fit;
  const double det = s2 * s4 - s3 * s3;
  if (std::abs(det) < 1e-300) return fit;
  fit.a = (t1 * s4 - t2 * s3) / det, fit.b = (s2 * t2 - s3 * t1) / det;
  fit.valid = true;
  return fit;
}

inline double minimum_fluidization_velocity(const std::vector<double>& u,
                                            const std::vector<double>& dp) {
  const std::size_t n = std::min(u.size(), dp.size());
  if (n < 8) return -1.0;
  const double u_max = *std::max_element(u.begin(), u.begin() + long(n));
  const double u_min = *std::min_element(u.begin(), u.begin() + long(n));
  const double top_start = u_max - 0.25 * (u_max - u_min);
  std::vector<double> top;
  double su = 0, sp = 0, suu = 0, sup = 0;  // least-squares slope of Δp over the top quarter
  for (std::size_t i = 0; i < n; ++i)
    if (u[i] >= top_start) {
      top.push_back(dp[i]);
      su += u[i], sp += dp[i], suu += u[i] * u[i], sup += u[i] * dp[i];
    }
  if (top.size() < 3) return -1.0;
  std::nth_element(top.begin(), top.begin() + long(top.size() / 2), top.end());
  const double plateau = top[top.size() / 2];
  const double m = double(top.size()), var = suu - su * su / m;
  const double slope = var > 0.0 ? (sup - su * sp / m) / var : 0.0;
  if (!(plateau > 0.0) || slope * (u_max - top_start) > 0.1 * plateau) return -1.0;  // still rising
  const ErgunFit fit = fit_fixed_bed(u, dp, n, 0.7 * plateau);
  if (fit.points < 4) return -1.0;
  const double root = fit.solve(plateau);
  // the plateau must begin before the top quarter that measured it
  return root > 0.0 && root < top_start ? root : -1.0;
}

// The intersection construction on one branch (either order); see the file's head.
struct FluidizationIntersection {
  double u_mf_m_per_s = -1.0;  // < 0: not found
  double plateau_Pa = 0.0;     // Δp_fl, the mean over the window
  ErgunFit fixed_bed;
  std::size_t window_points = 0;     // |Δp − W| ≤ 0.05 W
  std::size_t fluidized_points = 0;  // u ≥ u_mf
  std::size_t fluidized_in_window = 0;
  std::string not_found;  // empty when found
};

inline FluidizationIntersection fluidization_intersection(const std::vector<double>& u,
                                                          const std::vector<double>& dp,
                                                          double weight_per_area_Pa) {
  FluidizationIntersection r;
  auto none = [&r](const char* why) {
    r.not_found = why;
    return r;
  };
  const std::size_t n = std::min(u.size(), dp.size());
  const double w = weight_per_area_Pa;
  if (!(w > 0.0)) return none("bed weight per area not positive");
  if (n < 8) return none("fewer than 8 points");
  double sum = 0.0, u_window = HUGE_VAL;  // the lowest velocity in the window
  for (std::size_t i = 0; i < n; ++i)
    if (std::abs(dp[i] - w) <= 0.05 * w)
      sum += dp[i], ++r.window_points, u_window = std::min(u_window, u[i]);
  if (r.window_points < 3) return none("fewer than 3 points within 5 % of the bed weight per area");
  r.plateau_Pa = sum / double(r.window_points);
  r.fixed_bed = fit_fixed_bed(u, dp, n, 0.7 * r.plateau_Pa, u_window);
  const double root = r.fixed_bed.solve(r.plateau_Pa);
  if (!(root > 0.0))
    return none(r.fixed_bed.points < 4 ? "fewer than 4 fixed-bed points"
                                       : "the fixed-bed line does not reach the plateau");
  const double u_min = *std::min_element(u.begin(), u.begin() + long(n));
  const double u_max = *std::max_element(u.begin(), u.begin() + long(n));
  if (!(root > u_min && root < u_max))
    return none("the intersection lies outside the curve's velocities");
  for (std::size_t i = 0; i < n; ++i)
    if (u[i] >= root) {
      ++r.fluidized_points;
      if (std::abs(dp[i] - w) <= 0.05 * w) ++r.fluidized_in_window;
    }
  if (2 * r.fluidized_in_window < r.fluidized_points)
    return none(
        "fewer than half the points past the intersection within 5 % of the bed "
        "weight per area");
  r.u_mf_m_per_s = root;
  return r;
}

}  // namespace fictio
