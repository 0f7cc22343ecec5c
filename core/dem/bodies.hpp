// DEM bodies: particles as a struct of arrays (one array per property, waLBerla
// ParticleStorage-style; kernels take indices and the store), large spheres as their own
// kind (few, each with its own mass and inertia, fixed or free), and the box walls.
// Solid spheres: I = (2/5) m r². A fixed body has 1/m = 1/I = 0 and ignores gravity.
#pragma once
#include <array>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "core/dem/contact_law.hpp"
#include "core/dem/vec3.hpp"

namespace fictio::dem {

struct ParticleStore {
  std::vector<V3> position, velocity, omega, force, torque;  // m, m/s, rad/s, N, N m
  std::vector<double> radius, inv_mass, inv_inertia;         // m, 1/kg, 1/(kg m²)
  std::vector<std::uint8_t> type;                            // material / size class
  std::vector<std::uint32_t> id;  // stable identity (storage is re-sorted)
  // Gas force [Eq. 25] held over the DEM sub-steps of one gas step; empty when uncoupled.
  std::vector<V3> external_force;

  std::size_t size() const { return position.size(); }
  void reserve(std::size_t n);
  // Appends a particle of density rho [kg/m³]; returns its index.
  std::size_t add(const V3& x, double r, double rho, const V3& v = {}, bool fixed = false,
                  std::uint8_t type = 0);
  // Appends particle i of `src` (radius, mass, inertia and species as they are) at x, v.
  std::size_t add_copy(const ParticleStore& src, std::size_t i, const V3& x, const V3& v = {});
  double mass(std::size_t i) const { return inv_mass[i] > 0.0 ? 1.0 / inv_mass[i] : 0.0; }
  double inertia(std::size_t i) const { return inv_inertia[i] > 0.0 ? 1.0 / inv_inertia[i] : 0.0; }
  // Applies a permutation: new index i holds old index perm[i]. The scratch keeps the old
  // arrays' storage for the next call (no page faults on fresh buffers at every rebuild).
  struct PermuteScratch {
    std::vector<V3> v3;
  };
  void permute(const std::vector<std::uint32_t>& perm, PermuteScratch& scratch);
  void permute(const std::vector<std::uint32_t>& perm) {
    PermuteScratch s;
    permute(perm, s);
  }
  std::size_t bytes() const;  // heap bytes held
};

struct SphereBody {
  V3 position, velocity, omega, force, torque;
  V3 external_force, external_torque;  // gas load [Eqs. 27–28] held over the DEM sub-steps
  double radius = 0.0, mass = 0.0, inertia = 0.0;
  bool fixed = false;
  static SphereBody make(const V3& x, double r, double rho, bool fixed) {
    SphereBody s;
    s.position = x;
    s.radius = r;
    s.mass = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
    s.inertia = 0.4 * s.mass * r * r;
    s.fixed = fixed;
    return s;
  }
  double inv_mass() const { return fixed ? 0.0 : 1.0 / mass; }
  double inv_inertia() const { return fixed ? 0.0 : 1.0 / inertia; }
};

// Walls: the planes of the box [0, L]. Index w = 2 d + side (side 0: x_d = 0, normal +e_d;
// side 1: x_d = L_d, normal −e_d). Each has its own laws for particles and for spheres.
struct Wall {
  bool enabled = false;
  ContactLaw particle_law, sphere_law;
};
inline constexpr int kWalls = 6;
using WallSet = std::array<Wall, kWalls>;
// "x0 x1 y0 z0", "all", "none" → enabled flags (throws on an unknown name)
std::array<bool, kWalls> parse_walls(const std::string& text);
std::array<bool, 3> parse_periodic(const std::string& text);  // "xy" → x, y periodic

}  // namespace fictio::dem
