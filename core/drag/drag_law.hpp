// Gas–solid drag correlations behind one interface.
// A drag law maps (void fraction ε, mean diameter ⟨d⟩, slip speed |U − u|) to the
// momentum-exchange coefficient β [kg m⁻³ s⁻¹] of f = (β/ρ_f)(U − u) [Eq. 9].
// It knows neither the grid nor the particle store.
//   ErgunWenYu: the paper's pair [Eqs. 10–13], Ergun for ε ≤ 0.8, Wen–Yu above.
//   DiFelice:   Di Felice (1994) voidage function, C_D = (0.63 + 4.8/√Re)², same β convention.
#pragma once
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace fictio {

struct GasProperties {
  double density_kg_m3 = 1.205;
  double viscosity_Pa_s = 1.81e-5;
};

// [Eq. 14] Re = |U − u| ρ_f ε ⟨d⟩ / μ_f
double particle_reynolds(double void_fraction, double diameter_m, double slip_m_s,
                         const GasProperties& gas);

// [Eqs. 12–13] Schiller–Naumann below Re = 1000, Newton's constant above.
double drag_cd_schiller_naumann(double reynolds, double newton_cd);

// [Eq. 30] / [Eq. 10] Ergun: β = μ (1−ε)/(d² ε) [150 (1−ε) + 1.75 Re]
double beta_ergun(double void_fraction, double diameter_m, double reynolds,
                  const GasProperties& gas);

struct ErgunWenYu {
  static constexpr double kErgunLimit = 0.8;  // ε above which Wen–Yu applies
  double newton_cd = 0.43;                    // [Eq. 13] the paper's constant (many codes use 0.44)
  double beta(double void_fraction, double diameter_m, double slip_m_s,
              const GasProperties& gas) const;
};

struct DiFelice {
  double beta(double void_fraction, double diameter_m, double slip_m_s,
              const GasProperties& gas) const;
};

using DragLaw = std::variant<ErgunWenYu, DiFelice>;

inline double drag_beta(const DragLaw& law, double void_fraction, double diameter_m,
                        double slip_m_s, const GasProperties& gas) {
  return std::visit([&](const auto& m) { return m.beta(void_fraction, diameter_m, slip_m_s, gas); },
                    law);
}

// Names accepted by make_drag_law ("ergun-wen-yu", "di-felice").
const std::vector<std::string>& drag_law_names();
DragLaw make_drag_law(std::string_view name);  // throws std::invalid_argument

}  // namespace fictio
