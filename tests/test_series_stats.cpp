// The statistics of a sweep's series.csv (io/series_stats.hpp, called by app/sweep.cpp): mean,
// sample standard deviation over n − 1, min, max of the members that ran without trouble and
// gave a finite value. Expected values computed by hand.
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "io/series_stats.hpp"

using fictio::io::series_stats;
using fictio::io::SeriesStats;

TEST_CASE("unit: series_stats of {1, 2, 3, 4}: mean 2.5, sample s.d. sqrt(5/3), min 1, max 4") {
  // Σ(x − 2.5)² = 2.25 + 0.25 + 0.25 + 2.25 = 5; over n − 1 = 3
  const SeriesStats s = series_stats({1.0, 2.0, 3.0, 4.0}, {true, true, true, true});
  CHECK(s.runs == 4);
  CHECK(s.mean == doctest::Approx(2.5).epsilon(1e-15));
  CHECK(s.sd == doctest::Approx(std::sqrt(5.0 / 3.0)).epsilon(1e-14));
  CHECK(s.min == 1.0);
  CHECK(s.max == 4.0);
}

TEST_CASE("unit: series_stats leaves out a member with trouble and a non-finite one") {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // 100 ran into trouble, NaN (no settled height) is not finite: left {2, 4}
  const SeriesStats s = series_stats({2.0, 100.0, nan, 4.0}, {true, false, true, true});
  CHECK(s.runs == 2);
  CHECK(s.mean == doctest::Approx(3.0).epsilon(1e-15));
  CHECK(s.sd == doctest::Approx(std::sqrt(2.0)).epsilon(1e-14));  // (1 + 1) / 1
  CHECK(s.min == 2.0);
  CHECK(s.max == 4.0);
  const SeriesStats inf = series_stats({5.0, INFINITY}, {true, true});
  CHECK(inf.runs == 1);
  CHECK(inf.max == 5.0);
}

TEST_CASE("unit: series_stats of one member: its value, s.d. 0") {
  const SeriesStats s = series_stats({0.782}, {true});
  CHECK(s.runs == 1);
  CHECK(s.mean == 0.782);
  CHECK(s.sd == 0.0);
  CHECK(s.min == 0.782);
  CHECK(s.max == 0.782);
}

TEST_CASE("unit: series_stats of no counted member: NaN mean, min and max, s.d. 0") {
  for (const SeriesStats& s : {series_stats({}, {}), series_stats({1.0, 2.0}, {false, false})}) {
    CHECK(s.runs == 0);
    CHECK(std::isnan(s.mean));
    CHECK(std::isnan(s.min));
    CHECK(std::isnan(s.max));
    CHECK(s.sd == 0.0);
  }
}
