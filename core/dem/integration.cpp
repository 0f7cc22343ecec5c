#include "core/dem/integration.hpp"

#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>

#include <algorithm>
#include <cstdint>

#include "core/dem/avx512_xyz.hpp"

namespace fictio::dem::detail {

// Eight particles at a time: their x, y, z components are 24 consecutive doubles, loaded as
// three vectors (masked only for the last group: masked loads and stores of whole groups made
// the tall beds' pass of its own 1.7 times slower, 0.37 against 0.21 s for 300 steps of the
// 333,775 bed on 2 threads). The kicks and the drift act on components alike (the gravity
// pattern x, y, z repeats every 3 lanes, so each of the three vectors has its own), and only the
// displacement needs the components apart: sorted into x, y and z by the permutes of the
// rebuild's candidate test (avx512_xyz.hpp). The arithmetic is integrate_scalar's as GCC
// compiles it (dv = h fma(f, 1/m, g), dw = (h/I) T, v + dv per kick, x = fma(Δt, v, x),
// |x − x_ref|² = fma(z, z, fma(x, x, y y)); max keeps the larger, a NaN ignored as std::max
// does), so the same bits.
double integrate_uniform_avx512(const ParticleMotion& p, std::size_t i0, std::size_t i1, double uim,
                                double uii, const KickDrift& k, double acc) {
  const V3 g = k.g;
  const __m512d G0 = _mm512_setr_pd(g.x, g.y, g.z, g.x, g.y, g.z, g.x, g.y),
                G1 = _mm512_setr_pd(g.z, g.x, g.y, g.z, g.x, g.y, g.z, g.x),
                G2 = _mm512_setr_pd(g.y, g.z, g.x, g.y, g.z, g.x, g.y, g.z);
  const __m512d IM = _mm512_set1_pd(uim), H = _mm512_set1_pd(k.h), HI = _mm512_set1_pd(k.h * uii),
                DT = _mm512_set1_pd(k.dt), ZERO = _mm512_setzero_pd();
  __m512d ACC = _mm512_set1_pd(acc);
  for (std::size_t i = i0; i < i1; i += 8) {
    const unsigned left = unsigned(std::min<std::size_t>(8, i1 - i));
    const std::uint32_t m = left == 8 ? 0xFFFFFFu : (1u << (3 * left)) - 1u;
    const __mmask8 m0 = __mmask8(m), m1 = __mmask8(m >> 8), m2 = __mmask8(m >> 16);
    double *const x = &p.x[i].x, *const v = &p.v[i].x, *const w = &p.w[i].x, *const f = &p.f[i].x,
                  *const t = &p.t[i].x;
    const bool full = left == 8;
    const auto load3 = [&](const double* a, __m512d& a0, __m512d& a1, __m512d& a2) {
      if (full)
        a0 = _mm512_loadu_pd(a), a1 = _mm512_loadu_pd(a + 8), a2 = _mm512_loadu_pd(a + 16);
      else
        a0 = _mm512_maskz_loadu_pd(m0, a), a1 = _mm512_maskz_loadu_pd(m1, a + 8),
        a2 = _mm512_maskz_loadu_pd(m2, a + 16);
    };
    const auto store3 = [&](double* a, __m512d a0, __m512d a1, __m512d a2) {
      if (full)
        _mm512_storeu_pd(a, a0), _mm512_storeu_pd(a + 8, a1), _mm512_storeu_pd(a + 16, a2);
      else
        _mm512_mask_storeu_pd(a, m0, a0), _mm512_mask_storeu_pd(a + 8, m1, a1),
            _mm512_mask_storeu_pd(a + 16, m2, a2);
    };
    __m512d F0, F1, F2, T0, T1, T2, V0, V1, V2, W0, W1, W2;
    load3(f, F0, F1, F2);
    if (p.ext) {  // contacts + gas [Eq. 25]
      __m512d E0, E1, E2;
      load3(&p.ext[i].x, E0, E1, E2);
      F0 = _mm512_add_pd(F0, E0), F1 = _mm512_add_pd(F1, E1), F2 = _mm512_add_pd(F2, E2);
    }
    // [Eq. 23]
    const __m512d DV0 = _mm512_mul_pd(H, _mm512_fmadd_pd(F0, IM, G0)),
                  DV1 = _mm512_mul_pd(H, _mm512_fmadd_pd(F1, IM, G1)),
                  DV2 = _mm512_mul_pd(H, _mm512_fmadd_pd(F2, IM, G2));
    // [Eq. 24]
    load3(t, T0, T1, T2);
    const __m512d DW0 = _mm512_mul_pd(HI, T0), DW1 = _mm512_mul_pd(HI, T1),
                  DW2 = _mm512_mul_pd(HI, T2);
    load3(v, V0, V1, V2);
    load3(w, W0, W1, W2);
    for (int n = 0; n < k.kicks; ++n) {
      V0 = _mm512_add_pd(V0, DV0), V1 = _mm512_add_pd(V1, DV1), V2 = _mm512_add_pd(V2, DV2);
      W0 = _mm512_add_pd(W0, DW0), W1 = _mm512_add_pd(W1, DW1), W2 = _mm512_add_pd(W2, DW2);
    }
    store3(v, V0, V1, V2);
    store3(w, W0, W1, W2);
    if (!k.drift) continue;
    __m512d X0, X1, X2, R0, R1, R2;
    load3(x, X0, X1, X2);
    X0 = _mm512_fmadd_pd(DT, V0, X0), X1 = _mm512_fmadd_pd(DT, V1, X1),
    X2 = _mm512_fmadd_pd(DT, V2, X2);
    store3(x, X0, X1, X2);
    store3(f, ZERO, ZERO, ZERO);
    store3(t, ZERO, ZERO, ZERO);
    load3(&p.x_ref[i].x, R0, R1, R2);
    const __m512d D0 = _mm512_sub_pd(X0, R0), D1 = _mm512_sub_pd(X1, R1),
                  D2 = _mm512_sub_pd(X2, R2);
    const Xyz8 d = split_xyz(D0, D1, D2);
    const __m512d d2 =
        _mm512_fmadd_pd(d.z, d.z, _mm512_fmadd_pd(d.x, d.x, _mm512_mul_pd(d.y, d.y)));
    ACC = _mm512_mask_max_pd(ACC, __mmask8((1u << left) - 1u), d2, ACC);
  }
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, ACC);
  for (double d2 : lanes) acc = std::max(acc, d2);
  return acc;
}

}  // namespace fictio::dem::detail
#endif
