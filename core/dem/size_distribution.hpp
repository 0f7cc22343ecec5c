// Particle size distributions of a bed (scene keys bed.size_distribution.*):
//   single:     every particle of diameter d (bed.particle_diameter)
//   list:       classes (d_k, f_k), Σ f_k = 1
//   normal:     d ~ N(mean, sd) truncated to [min, max]
//   lognormal:  ln d ~ N(μ, σ) with the mean and sd of d itself (as MFiX's PSD_MEAN, PSD_STDEV):
//               σ² = ln(1 + sd²/mean²), μ = ln(mean) − σ²/2; truncated to [min, max]
// basis = volume: the fractions (or the law) are of the solids volume (mass for one density);
// the number density is then n(d) ∝ v(d) / d³. basis = number: n(d) is the law itself.
//   Sauter mean  d_32 = ∫ n d³ dd / ∫ n d² dd        (lists exact, laws by quadrature)
// Sampling draws by number: a list by its number weights w_k (f_k, or f_k / d_k³ by volume); a
// law by rejection inside [min, max], by volume accepted with probability (min / d)³.
#pragma once
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <vector>

namespace fictio::dem {

struct SizeDistribution {
  enum class Kind { Single, List, Normal, LogNormal };
  Kind kind = Kind::Single;
  bool by_volume = true;
  std::vector<double> diameters{2e-3}, fractions{1.0};  // single: diameters[0]
  double mean = 0.0, sd = 0.0, min = 0.0, max = 0.0;    // m (normal, lognormal)

  bool uniform() const { return kind == Kind::Single; }
  double min_diameter() const {
    return is_law() ? min : *std::min_element(diameters.begin(), diameters.end());
  }
  double max_diameter() const {
    return is_law() ? max : *std::max_element(diameters.begin(), diameters.end());
  }
  // Throws std::invalid_argument saying what is wrong (the scene adds the key).
  void validate() const {
    if (is_law()) {
      if (!(mean > 0.0 && sd > 0.0)) throw std::invalid_argument("mean and sd must be > 0");
      if (!(min > 0.0 && max > min)) throw std::invalid_argument("expected 0 < min < max");
      if (law_moment(0) <= 0.0)
        throw std::invalid_argument("the law has no weight inside [min, max]");
      return;
    }
    if (diameters.empty() || diameters.size() != fractions.size())
      throw std::invalid_argument("diameters and fractions must have the same length");
    double sum = 0.0;
    for (std::size_t k = 0; k < diameters.size(); ++k) {
      if (!(diameters[k] > 0.0)) throw std::invalid_argument("diameters must be > 0");
      if (!(fractions[k] >= 0.0)) throw std::invalid_argument("fractions must be >= 0");
      sum += fractions[k];
    }
    if (std::abs(sum - 1.0) > 1e-6)
      throw std::invalid_argument("fractions must sum to 1 (they sum to " + std::to_string(sum) +
                                  ")");
  }
  // ∫ n(d) d^k dd (a list: Σ w_k d_k^k), unnormalised.
  double moment(int k) const {
    if (is_law()) return law_moment(k);
    double m = 0.0;
    for (std::size_t c = 0; c < diameters.size(); ++c)
      m += number_weight(c) * std::pow(diameters[c], k);
    return m;
  }
  double sauter_mean() const { return moment(3) / moment(2); }  // d_32
  double mean_volume() const {                                  // E[V_p] by number
    return std::numbers::pi / 6.0 * moment(3) / moment(0);
  }
  template <class Rng>
  double sample(Rng& rng) const {
    std::uniform_real_distribution<double> u(0.0, 1.0);
    if (!is_law()) {
      if (diameters.size() == 1) return diameters[0];
      double total = 0.0;
      for (std::size_t c = 0; c < diameters.size(); ++c) total += number_weight(c);
      double x = u(rng) * total;
      for (std::size_t c = 0; c + 1 < diameters.size(); ++c)
        if ((x -= number_weight(c)) < 0.0) return diameters[c];
      return diameters.back();
    }
    const auto [mu, sigma] = gauss_parameters();
    std::normal_distribution<double> g(mu, sigma);
    for (int tries = 0; tries < 1000000; ++tries) {
      const double y = g(rng), d = kind == Kind::LogNormal ? std::exp(y) : y;
      if (d < min || d > max) continue;
      if (by_volume && u(rng) >= std::pow(min / d, 3)) continue;
      return d;
    }
    throw std::runtime_error("size distribution: no diameter drawn inside [min, max]");
  }

 private:
  bool is_law() const { return kind == Kind::Normal || kind == Kind::LogNormal; }
  double number_weight(std::size_t c) const {
    return by_volume ? fractions[c] / std::pow(diameters[c], 3) : fractions[c];
  }
  std::pair<double, double> gauss_parameters() const {  // of d (normal) or ln d (lognormal)
    if (kind == Kind::Normal) return {mean, sd};
    const double s2 = std::log(1.0 + sd * sd / (mean * mean));
    return {std::log(mean) - 0.5 * s2, std::sqrt(s2)};
  }
  double law_pdf(double d) const {  // unnormalised density of the law in d
    const auto [mu, sigma] = gauss_parameters();
    if (kind == Kind::Normal) return std::exp(-0.5 * std::pow((d - mu) / sigma, 2));
    return std::exp(-0.5 * std::pow((std::log(d) - mu) / sigma, 2)) / d;
  }
  double law_moment(int k) const {  // midpoint rule, 4000 points over [min, max]
    constexpr int n = 4000;
    const double h = (max - min) / n;
    double m = 0.0;
    for (int q = 0; q < n; ++q) {
      const double d = min + (q + 0.5) * h;
      m += law_pdf(d) * std::pow(d, by_volume ? k - 3 : k);
    }
    return m * h;
  }
};

}  // namespace fictio::dem
