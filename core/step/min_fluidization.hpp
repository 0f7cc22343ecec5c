// Minimum fluidization velocity from a ramped pressure-drop curve (cases/min_fluidization.toml):
// the plateau Δp_fl is the median Δp over the top quarter of the ramp; the fixed-bed branch
// (points below 0.7 Δp_fl) is fitted by Δp = a u + b u² (Ergun's form, through the origin,
// least squares); u_mf solves a u + b u² = Δp_fl. Returns −1 when the curve has no plateau or
// too few fixed-bed points.
#pragma once
#include <algorithm>
#include <cmath>
#include <vector>

namespace fictio {

inline double minimum_fluidization_velocity(const std::vector<double>& u, const std::vector<double>& dp) {
  const std::size_t n = std::min(u.size(), dp.size());
  if (n < 8) return -1.0;
  const double u_max = *std::max_element(u.begin(), u.begin() + long(n));
  const double u_min = *std::min_element(u.begin(), u.begin() + long(n));
  std::vector<double> top;
  for (std::size_t i = 0; i < n; ++i)
    if (u[i] >= u_max - 0.25 * (u_max - u_min)) top.push_back(dp[i]);
  if (top.empty()) return -1.0;
  std::nth_element(top.begin(), top.begin() + long(top.size() / 2), top.end());
  const double plateau = top[top.size() / 2];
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
  if (std::abs(b) < 1e-12 * std::abs(a)) return a > 0 ? plateau / a : -1.0;
  const double disc = a * a + 4.0 * b * plateau;
  if (disc < 0.0) return -1.0;
  const double root = (-a + std::sqrt(disc)) / (2.0 * b);
  return root > 0.0 ? root : -1.0;
}

}  // namespace fictio
