// Small 3-vector for the DEM kernels (value type, inlined arithmetic).
#pragma once
#include <cmath>

#include "core/grid/grid.hpp"

namespace fictio::dem {

struct V3 {
  double x = 0.0, y = 0.0, z = 0.0;
  constexpr V3() = default;
  constexpr V3(double a, double b, double c) : x(a), y(b), z(c) {}
  explicit V3(const Vec3& v) : x(v[0]), y(v[1]), z(v[2]) {}
  Vec3 array() const { return {x, y, z}; }
  double& operator[](int d) { return d == 0 ? x : (d == 1 ? y : z); }
  double operator[](int d) const { return d == 0 ? x : (d == 1 ? y : z); }
  V3& operator+=(const V3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  V3& operator-=(const V3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  V3& operator*=(double s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
};
inline V3 operator+(V3 a, const V3& b) { return a += b; }
inline V3 operator-(V3 a, const V3& b) { return a -= b; }
inline V3 operator-(const V3& a) { return {-a.x, -a.y, -a.z}; }
inline V3 operator*(double s, V3 a) { return a *= s; }
inline V3 operator*(V3 a, double s) { return a *= s; }
inline double dot(const V3& a, const V3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
inline V3 cross(const V3& a, const V3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
inline double norm2(const V3& a) { return dot(a, a); }
inline double norm(const V3& a) { return std::sqrt(dot(a, a)); }

// Tangential spring history, single precision (12 bytes per contact).
struct F3 {
  float x = 0.f, y = 0.f, z = 0.f;
  V3 v() const { return {x, y, z}; }
  static F3 of(const V3& a) { return {float(a.x), float(a.y), float(a.z)}; }
};

}  // namespace fictio::dem
