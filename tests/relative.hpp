// doctest::Approx(x).epsilon(e) accepts |a − x| < e (1 + max(|a|, |x|)): for values well below 1
// (forces in N, lengths in m) that is an absolute tolerance e, far looser than it reads.
// relative(x, e) accepts |a − x| < e (1e-300 + max(|a|, |x|)): e is a relative tolerance at any
// magnitude (and 0 equals 0).
#pragma once
#include <doctest/doctest.h>

namespace fictio::test {
inline doctest::Approx relative(double x, double e) {
  return doctest::Approx(x).epsilon(e).scale(1e-300);
}
}  // namespace fictio::test
