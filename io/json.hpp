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
    if (c == '"' || c == '\\') o << '\\' << c;
    else if (c == '\n') o << "\\n";
    else if (static_cast<unsigned char>(c) < 0x20)
      o << "\\u" << std::hex << std::setw(4) << std::setfill('0') << int(c) << std::dec;
    else o << c;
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

inline std::string json_vec(const Vec3& v) {
  return "[" + json_number(v[0]) + ", " + json_number(v[1]) + ", " + json_number(v[2]) + "]";
}

}  // namespace fictio::io
