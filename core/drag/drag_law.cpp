#include "core/drag/drag_law.hpp"

#include <cassert>
#include <cmath>
#include <stdexcept>

namespace fictio {

double particle_reynolds(double void_fraction, double diameter_m, double slip_m_s,
                         const GasProperties& gas) {
  return std::abs(slip_m_s) * gas.density_kg_m3 * void_fraction * diameter_m / gas.viscosity_Pa_s;
}

double drag_cd_schiller_naumann(double reynolds, double newton_cd) {
  assert(reynolds > 0.0);
  if (reynolds > 1000.0) return newton_cd;                            // [Eq. 13]
  return 24.0 * (1.0 + 0.15 * std::pow(reynolds, 0.687)) / reynolds;  // [Eq. 12]
}

double beta_ergun(double void_fraction, double diameter_m, double reynolds,
                  const GasProperties& gas) {
  const double solid = 1.0 - void_fraction;
  return gas.viscosity_Pa_s * solid / (diameter_m * diameter_m * void_fraction) *
         (150.0 * solid + 1.75 * reynolds);
}

double ErgunWenYu::beta(double void_fraction, double diameter_m, double slip_m_s,
                        const GasProperties& gas) const {
  assert(void_fraction > 0.0 && void_fraction <= 1.0 && diameter_m > 0.0);
  const double re = particle_reynolds(void_fraction, diameter_m, slip_m_s, gas);
  if (void_fraction <= kErgunLimit)
    return beta_ergun(void_fraction, diameter_m, re, gas);  // [Eq. 10]
  // [Eq. 11] Wen–Yu; C_D·Re stays finite as Re → 0 (24 (1 + 0.15 Re^0.687))
  const double cd_re = (re > 0.0) ? drag_cd_schiller_naumann(re, newton_cd) * re : 24.0;
  return 0.75 * cd_re * gas.viscosity_Pa_s * (1.0 - void_fraction) / (diameter_m * diameter_m) *
         std::pow(void_fraction, -2.7);
}

double DiFelice::beta(double void_fraction, double diameter_m, double slip_m_s,
                      const GasProperties& gas) const {
  assert(void_fraction > 0.0 && void_fraction <= 1.0 && diameter_m > 0.0);
  const double re = std::max(particle_reynolds(void_fraction, diameter_m, slip_m_s, gas), 1e-12);
  const double sqrt_re = std::sqrt(re);
  const double cd_re = std::pow(0.63 * sqrt_re + 4.8, 2.0);  // C_D Re with C_D = (0.63 + 4.8/√Re)²
  const double log_re = std::log10(re);
  const double chi = 3.7 - 0.65 * std::exp(-0.5 * (1.5 - log_re) * (1.5 - log_re));
  // Di Felice's F = F_0 ε^(−χ) (F_0 at the superficial slip) in the Re form of Eq. 11 carries
  // ε^(1 − χ): with χ = 3.7 it is Wen–Yu's ε^(−2.7)
  return 0.75 * cd_re * gas.viscosity_Pa_s * (1.0 - void_fraction) / (diameter_m * diameter_m) *
         std::pow(void_fraction, 1.0 - chi);
}

const std::vector<std::string>& drag_law_names() {
  static const std::vector<std::string> names{"ergun-wen-yu", "di-felice"};
  return names;
}

DragLaw make_drag_law(std::string_view name) {
  if (name == "ergun-wen-yu") return ErgunWenYu{};
  if (name == "di-felice") return DiFelice{};
  throw std::invalid_argument("unknown drag law '" + std::string(name) + "'");
}

}  // namespace fictio
