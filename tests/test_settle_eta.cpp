// The progress line's likely end of a coupled run (app/settle_eta.hpp).
#include <doctest/doctest.h>

#include <cmath>

#include "app/settle_eta.hpp"

using namespace fictio;

TEST_CASE("unit: ETA: the likely end of the settle phase, not its cap") {
  PhaseConfig ph;
  ph.fluidize_s = 1.0, ph.settle_s = 0.6, ph.settle_min_s = 0.1, ph.settle_ke_per_particle_J = 1e-9;
  const double dt = 2.8e-4;
  // KE/N = 1e-6 exp(-λ (t - 1)) from the gas stop: crosses 1e-9 at 1 + ln(1000)/λ
  auto settle = [&](double lambda, double until) {
    app::SettleEstimate e(ph);
    e.add(0.5, "fluidize", 1e-3);
    for (double t = 1.0; t <= until; t += dt)
      e.add(t, "settle", 1e-6 * std::exp(-lambda * (t - 1.0)));
    return e.end_s();
  };
  app::SettleEstimate fresh(ph);
  CHECK(fresh.end_s() == doctest::Approx(1.1));  // before settling: fluidize + settle_min
  fresh.add(0.5, "fluidize", 1e-3);
  CHECK(fresh.end_s() == doctest::Approx(1.1));
  CHECK(settle(50.0, 1.03) == doctest::Approx(1.0 + std::log(1000.0) / 50.0).epsilon(1e-3));
  CHECK(settle(5.0, 1.03) == doctest::Approx(1.6));     // slow decay: the cap
  CHECK(settle(500.0, 1.012) == doctest::Approx(1.1));  // fast decay: settle_min
  // below the threshold: settle_min; rising: settle_min while ahead, then the cap
  app::SettleEstimate low(ph), rising(ph);
  for (double t = 1.0; t <= 1.05; t += dt)
    low.add(t, "settle", 1e-10), rising.add(t, "settle", 1e-6 * (t + 1));
  CHECK(low.end_s() == doctest::Approx(1.1));
  CHECK(rising.end_s() == doctest::Approx(1.1));
  for (double t = 1.05; t <= 1.15; t += dt)
    low.add(t, "settle", 1e-10), rising.add(t, "settle", 1e-6 * (t + 1));
  CHECK(rising.end_s() == doctest::Approx(1.6));
  CHECK(low.end_s() >= 1.15 - dt);  // never before now
  ph.settle_s = 0.0;
  CHECK(app::SettleEstimate(ph).end_s() == doctest::Approx(1.0));
}

TEST_CASE("unit: ETA: a falling ramp (phases.ramp_down) delays the gas stop") {
  PhaseConfig ph;
  ph.fluidize_s = 1.0, ph.ramp_to_m_s = 2.0, ph.ramp_down_s = 0.5, ph.settle_s = 0.6;
  ph.settle_min_s = 0.1;
  app::SettleEstimate e(ph);
  e.add(1.2, "defluidize", 1e-3);
  CHECK(e.end_s() == doctest::Approx(1.6));  // fluidize + ramp_down + settle_min
  ph.settle_s = 0.0;
  CHECK(app::SettleEstimate(ph).end_s() == doctest::Approx(1.5));  // no settling: the gas stop
}
