// Uniform Cartesian grid with a staggered (MAC) layout.
//   cells   (i, j, k), i < nx, ...           scalars: ε, α_s, β, p
//   x-faces (i, j, k), i ≤ nx  (normal x)    u; y-faces and z-faces likewise
// Cell c = i + nx (j + ny k); a face array of direction d has n[d] + 1 entries along d.
#pragma once
#include <array>
#include <cstddef>
#include <vector>

namespace fictio {

using Vec3 = std::array<double, 3>;

struct Grid {
  std::array<int, 3> n{};    // cells per direction
  double cell_size_m = 0.0;  // h
  Vec3 origin_m{0.0, 0.0, 0.0};

  std::size_t cell_count() const { return std::size_t(n[0]) * n[1] * n[2]; }
  std::size_t cell(int i, int j, int k) const {
    return std::size_t(i) + std::size_t(n[0]) * (std::size_t(j) + std::size_t(n[1]) * k);
  }
  std::array<int, 3> face_dims(int d) const {
    auto f = n;
    f[d] += 1;
    return f;
  }
  std::size_t face_count(int d) const {
    auto f = face_dims(d);
    return std::size_t(f[0]) * f[1] * f[2];
  }
  std::size_t face(int d, int i, int j, int k) const {
    auto f = face_dims(d);
    return std::size_t(i) + std::size_t(f[0]) * (std::size_t(j) + std::size_t(f[1]) * k);
  }
  Vec3 cell_centre(int i, int j, int k) const {
    return {origin_m[0] + (i + 0.5) * cell_size_m, origin_m[1] + (j + 0.5) * cell_size_m,
            origin_m[2] + (k + 0.5) * cell_size_m};
  }
  double cell_volume() const { return cell_size_m * cell_size_m * cell_size_m; }
  double face_area() const { return cell_size_m * cell_size_m; }
  Vec3 box_m() const { return {n[0] * cell_size_m, n[1] * cell_size_m, n[2] * cell_size_m}; }
};

// A scalar field on cells, or a velocity component on the faces of one direction.
using Field = std::vector<double>;

}  // namespace fictio
