// Eight consecutive V3 (24 doubles, loaded as three vectors a, b, c) sorted into their x, y and
// z components by two permutes each (AVX-512 builds only): the rebuild's candidate test
// (contact_search.cpp) and the integration's displacement (integration.cpp).
#pragma once
#if defined(__AVX512F__) && defined(__AVX512VL__)
#include <immintrin.h>

namespace fictio::dem::detail {

struct Xyz8 {
  __m512d x, y, z;
};

inline Xyz8 split_xyz(__m512d a, __m512d b, __m512d c) {
  const __m512i ix_ab = _mm512_setr_epi64(0, 3, 6, 9, 12, 15, 0, 0),
                ix_c = _mm512_setr_epi64(0, 1, 2, 3, 4, 5, 10, 13),
                iy_ab = _mm512_setr_epi64(1, 4, 7, 10, 13, 0, 0, 0),
                iy_c = _mm512_setr_epi64(0, 1, 2, 3, 4, 8, 11, 14),
                iz_ab = _mm512_setr_epi64(2, 5, 8, 11, 14, 0, 0, 0),
                iz_c = _mm512_setr_epi64(0, 1, 2, 3, 4, 9, 12, 15);
  return {_mm512_permutex2var_pd(_mm512_permutex2var_pd(a, ix_ab, b), ix_c, c),
          _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, iy_ab, b), iy_c, c),
          _mm512_permutex2var_pd(_mm512_permutex2var_pd(a, iz_ab, b), iz_c, c)};
}

}  // namespace fictio::dem::detail
#endif
