// Minimum fluidization velocity from a ramped pressure-drop curve (cases/min_fluidization.toml):
// the plateau Δp_fl is the median Δp over the top quarter of the ramp; the fixed-bed branch
// (points below 0.7 Δp_fl) is fitted by Δp = a u + b u² (Ergun's form, through the origin,
// least squares); u_mf solves a u + b u² = Δp_fl. Returns −1 when the curve has no plateau (the
// top quarter rises by more than 10 % of Δp_fl across it, by its least-squares slope, or u_mf
// lies inside the top quarter) or too few fixed-bed points.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace fictio {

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
  // normal equations of dp = a u + b u²
  double s2 = 0, s3 = 0, s4 = 0, t1 = 0, t2 = 0;
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(dp[i] < 0.7 * plateau) || u[i] <= 0.0) continue;
    const double x = u[i];
    s2 += x * x, s3 += x * x * x, s4 += x * x * x * x, t1 += x * dp[i], t2 += x * x * dp[i];
    ++used;
  }
  if (used < 4) return -1.0;
  const double det = s2 * s4 - s3 * s3;
  if (std::abs(det) < 1e-300) return -1.0;
  const double a = (t1 * s4 - t2 * s3) / det, b = (s2 * t2 - s3 * t1) / det;
  double root = -1.0;
  if (std::abs(b) < 1e-12 * std::abs(a)) {
    if (a > 0) root = plateau / a;
  } else {
    const double disc = a * a + 4.0 * b * plateau;
    if (disc >= 0.0) root = (-a + std::sqrt(disc)) / (2.0 * b);
  }
  // the plateau must begin before the top quarter that measured it
  return root > 0.0 && root < top_start ? root : -1.0;
}

}  // namespace fictio
