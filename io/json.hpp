// Small JSON text helpers shared by the summary writers.
#pragma once
#include <cmath>
#include <iomanip>
#include <sstream>
#include <string>

#include "core/grid/grid.hpp"

namespace fictio::io {

inline std::string json_string(const std::string& s) {
  std::ostringstream o;
  o << '"';
  for (char c : s) {
    if (c == '"' || c == '\\')
      o << '\\' << c;
    else if (c == '\n')
      o << "\\n";
    else if (static_cast<unsigned char>(c) < 0x20)
      o << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
    else
      o << c;
  }
  o << '"';
  return o.str();
}

// Ten significant digits; NaN and infinities as null.
inline std::string json_number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream o;
  o.precision(10);
  o << x;
  return o.str();
}

// A real number always with a fraction or an exponent ("1000.0", not "1000"): a reader tells
// reals (scene numbers, seconds) from integers by the JSON alone.
inline std::string json_real(double x) {
  std::string t = json_number(x);
  if (t != "null" && t.find_first_of(".en") == std::string::npos) t += ".0";
  return t;
}

// Appended piece by piece: `"[" + std::string&&` (an insert at the front) trips a false
// -Wrestrict in GCC 12's libstdc++ at -O3.
inline std::string json_vec(const Vec3& v) {
  std::string s = "[";
  s += json_number(v[0]);
  s += ", ";
  s += json_number(v[1]);
  s += ", ";
  s += json_number(v[2]);
  s += "]";
  return s;
}

}  // namespace fictio::io
