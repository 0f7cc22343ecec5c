// Statistics of one row of a sweep's series.csv: the members of one combination of varied
// values, each with its result and whether it ran without trouble. Pure (no I/O).
#pragma once
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace fictio::io {

struct SeriesStats {
  std::size_t runs = 0;  // members counted: ok and finite
  double mean = NAN;     // NaN when no member counts
  double sd = 0.0;       // sample standard deviation (n − 1); 0 for fewer than two members
  double min = NAN, max = NAN;
};

// values[m], ok[m]: member m's result and false when it ran into trouble. Members that are not
// ok, or whose value is not finite, are left out.
inline SeriesStats series_stats(const std::vector<double>& values, const std::vector<bool>& ok) {
  std::vector<double> g;
  for (std::size_t m = 0; m < values.size(); ++m)
    if (m < ok.size() && ok[m] && std::isfinite(values[m])) g.push_back(values[m]);
  SeriesStats s;
  s.runs = g.size();
  if (g.empty()) return s;
  double mean = 0.0, var = 0.0;
  for (double x : g) mean += x / double(g.size());
  for (double x : g) var += (x - mean) * (x - mean);
  s.mean = mean;
  s.sd = g.size() > 1 ? std::sqrt(var / double(g.size() - 1)) : 0.0;
  s.min = *std::min_element(g.begin(), g.end());
  s.max = *std::max_element(g.begin(), g.end());
  return s;
}

}  // namespace fictio::io
