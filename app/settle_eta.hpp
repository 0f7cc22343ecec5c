// The likely end of a coupled run, for the progress line's ETA. The settle phase ends at the
// first gas step past phases.settle_min with KE/N below phases.settle_kinetic_energy, or at its
// cap phases.settle (the rule: core/step/coupled_monitor.cpp; the cap:
// CoupledSimulation::phase(), core/step/coupled.cpp). The estimate of its end:
//   - before settling: fluidize (+ ramp_down) + settle_min (the quick bed's runs settled after
//     0.100 to 0.117 s, docs/density-series/2026-12-15-five-beds/sweep.csv);
//   - settling, KE/N above the threshold and falling: the later of start + settle_min and the
//     time at which ln(KE/N), extrapolated on its least-squares slope over the last
//     kWindow_s of simulated time, reaches the threshold;
//   - settling, KE/N below the threshold: start + settle_min;
//   - settling, KE/N above it and not falling: start + settle_min while that lies ahead, then
//     the cap (the end cannot be told);
// never past the cap, never before the current time.
#pragma once
#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <utility>

#include "core/step/coupled.hpp"

namespace fictio::app {

class SettleEstimate {
 public:
  static constexpr double kWindow_s = 0.02;
  explicit SettleEstimate(const PhaseConfig& phases) : ph_(phases) {}

  // One gas step: its time, phase ("fluidize", "defluidize", "settle", "done") and KE / N [J].
  void add(double t, const std::string& phase, double ke_per_particle) {
    t_ = t;
    ke_ = ke_per_particle;
    if (phase != "settle") return;
    if (start_ < 0.0) start_ = t;
    samples_.emplace_back(t, std::log(std::max(ke_per_particle, 1e-300)));
    while (samples_.size() > 2 && samples_.front().first < t - kWindow_s) samples_.pop_front();
  }

  // Estimated simulated end time [s].
  double end_s() const {
    const double cap = ph_.gas_off_s() + std::max(ph_.settle_s, 0.0);
    if (ph_.settle_s <= 0.0) return std::max(t_, cap);
    const double start = start_ < 0.0 ? ph_.gas_off_s() : start_;
    const double earliest = std::min(start + ph_.settle_min_s, cap);
    double end = earliest;
    if (start_ >= 0.0 && ke_ >= ph_.settle_ke_per_particle_J) {
      const double slope = decay_slope();  // d ln(KE/N) / dt
      if (slope < 0.0)
        end = std::max(earliest,
                       t_ + (std::log(ph_.settle_ke_per_particle_J) - std::log(ke_)) / slope);
      else if (t_ >= earliest)
        end = cap;
    }
    return std::clamp(end, t_, std::max(t_, cap));
  }

 private:
  double decay_slope() const {
    if (samples_.size() < 3) return 0.0;
    double st = 0, sy = 0, stt = 0, sty = 0;
    for (const auto& [time, y] : samples_) {
      const double t = time - samples_.front().first;  // centred: no cancellation
      st += t, sy += y, stt += t * t, sty += t * y;
    }
    const double n = double(samples_.size()), d = n * stt - st * st;
    return d > 0.0 ? (n * sty - st * sy) / d : 0.0;
  }

  PhaseConfig ph_;
  double t_ = 0.0, ke_ = 0.0, start_ = -1.0;
  std::deque<std::pair<double, double>> samples_;  // (t, ln KE/N) in the window
};

}  // namespace fictio::app
