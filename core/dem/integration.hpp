// The particles' part of velocity Verlet [Eqs. 23–24] over an index range (internal to
// dem_solver.cpp): `kicks` half kicks with the current forces, then (drift) the drift and the
// zeroing of F and T, and the largest squared displacement since the last rebuild (the
// neighbour list's skin test). kick() = (1, no drift), kick_drift() = (1, drift),
// kick_kick_drift() = (2, drift): the second half kick of a step fused with the first of the
// next, the same operations in the same order per particle as the two passes, so bit for bit the
// same result.
//
// A bed of one particle kind (one 1/m > 0, one 1/I: no fixed particle) in a build with AVX-512
// (-march=native on such a CPU) takes integrate_uniform_avx512: eight particles (24 doubles,
// three vectors) at a time, the scalar loop's operations on the same values in the same order,
// so the same bits as GCC's optimized build of the scalar loop (tests/dem/test_integration.cpp
// compares them, and the vector loop with the formulas written out with std::fma).
#pragma once
#include <algorithm>
#include <cstddef>

#include "core/dem/vec3.hpp"

namespace fictio::dem::detail {

// The particles' arrays (ext, inv_mass, inv_inertia may be null where unused).
struct ParticleMotion {
  V3 *x, *v, *w, *f, *t;
  const V3* ext;    // the gas's force per particle [Eq. 25], or null
  const V3* x_ref;  // positions at the last rebuild
  const double *inv_mass, *inv_inertia;
};

struct KickDrift {
  double h, dt;  // the half step and the step
  V3 g;
  int kicks;
  bool drift;
};

// The reference loop. Uniform: every particle has 1/m = uim and 1/I = uii (read once, not per
// particle: this pass is bound by memory traffic); otherwise per particle, 1/m = 0 fixed.
template <bool Uniform>
double integrate_scalar(const ParticleMotion& p, std::size_t i0, std::size_t i1, double uim,
                        double uii, const KickDrift& k, double acc) {
  for (std::size_t i = i0; i < i1; ++i) {
    const double im = Uniform ? uim : p.inv_mass[i];
    if (!Uniform && im == 0.0) {
      if (k.drift) p.f[i] = {}, p.t[i] = {};
      continue;
    }
    V3 v = p.v[i], w = p.w[i];
    const V3 f = p.ext ? p.f[i] + p.ext[i] : p.f[i];                    // contacts + gas [Eq. 25]
    const V3 dv = k.h * (im * f + k.g);                                 // [Eq. 23]
    const V3 dw = (k.h * (Uniform ? uii : p.inv_inertia[i])) * p.t[i];  // [Eq. 24]
    for (int n = 0; n < k.kicks; ++n) v += dv, w += dw;
    p.v[i] = v, p.w[i] = w;
    if (!k.drift) continue;
    p.x[i] += k.dt * v;
    p.f[i] = {}, p.t[i] = {};
    acc = std::max(acc, norm2(p.x[i] - p.x_ref[i]));
  }
  return acc;
}

#if defined(__AVX512F__) && defined(__AVX512VL__)
inline constexpr bool kIntegrationAvx512 = true;
// The uniform loop on AVX-512 (integration.cpp).
double integrate_uniform_avx512(const ParticleMotion& p, std::size_t i0, std::size_t i1, double uim,
                                double uii, const KickDrift& k, double acc);
#else
inline constexpr bool kIntegrationAvx512 = false;
#endif

// Particles [i0, i1); returns the largest of acc and their squared displacements.
template <bool Uniform>
double integrate(const ParticleMotion& p, std::size_t i0, std::size_t i1, double uim, double uii,
                 const KickDrift& k, double acc) {
#if defined(__AVX512F__) && defined(__AVX512VL__)
  if constexpr (Uniform)
    return integrate_uniform_avx512(p, i0, i1, uim, uii, k, acc);
  else
#endif
    return integrate_scalar<Uniform>(p, i0, i1, uim, uii, k, acc);
}

}  // namespace fictio::dem::detail
