#include "core/dem/bodies.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <sstream>
#include <stdexcept>

namespace fictio::dem {

void ParticleStore::reserve(std::size_t n) {
  position.reserve(n), velocity.reserve(n), omega.reserve(n), force.reserve(n), torque.reserve(n);
  radius.reserve(n), inv_mass.reserve(n), inv_inertia.reserve(n), type.reserve(n), id.reserve(n);
}

std::size_t ParticleStore::add(const V3& x, double r, double rho, const V3& v, bool fixed,
                               std::uint8_t t) {
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  position.push_back(x);
  velocity.push_back(v);
  omega.push_back({});
  force.push_back({});
  torque.push_back({});
  radius.push_back(r);
  inv_mass.push_back(fixed ? 0.0 : 1.0 / m);
  inv_inertia.push_back(fixed ? 0.0 : 1.0 / (0.4 * m * r * r));
  type.push_back(t);
  id.push_back(std::uint32_t(id.size()));
  return position.size() - 1;
}

std::size_t ParticleStore::add_copy(const ParticleStore& src, std::size_t i, const V3& x,
                                    const V3& v) {
  position.push_back(x);
  velocity.push_back(v);
  omega.push_back({});
  force.push_back({});
  torque.push_back({});
  radius.push_back(src.radius[i]);
  inv_mass.push_back(src.inv_mass[i]);
  inv_inertia.push_back(src.inv_inertia[i]);
  type.push_back(src.type[i]);
  id.push_back(std::uint32_t(id.size()));
  return position.size() - 1;
}

namespace {
template <class T>
void apply(std::vector<T>& a, const std::vector<std::uint32_t>& perm, std::vector<T>& tmp) {
  tmp.resize(a.size());
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, perm.size(), 8192), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) tmp[i] = a[perm[i]];
  });
  a.swap(tmp);
}
}  // namespace

void ParticleStore::permute(const std::vector<std::uint32_t>& perm, PermuteScratch& scratch) {
  apply(position, perm, scratch.v3), apply(velocity, perm, scratch.v3),
      apply(omega, perm, scratch.v3);
  apply(force, perm, scratch.v3), apply(torque, perm, scratch.v3);
  if (!external_force.empty()) apply(external_force, perm, scratch.v3);
  // the scalars, three at a time, through one V3 each of the spent vector buffer and back (no
  // scratch arrays of their own: 4.3 MB in the §8.3 bed); a double holds an id or a species
  // exactly
  std::vector<V3>& tmp = scratch.v3;
  tmp.resize(perm.size());
  auto gather_back = [&](auto&& get, auto&& put) {  // (every value gathered before any is put)
    const tbb::blocked_range<std::size_t> all(0, perm.size(), 8192);
    tbb::parallel_for(all, [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) tmp[i] = get(perm[i]);
    });
    tbb::parallel_for(all, [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) put(i, tmp[i]);
    });
  };
  gather_back(
      [&](std::size_t j) {
        return V3{radius[j], inv_mass[j], inv_inertia[j]};
      },
      [&](std::size_t i, const V3& v) {
        radius[i] = v.x, inv_mass[i] = v.y, inv_inertia[i] = v.z;
      });
  gather_back(
      [&](std::size_t j) {
        return V3{double(id[j]), double(type[j]), 0.0};
      },
      [&](std::size_t i, const V3& v) { id[i] = std::uint32_t(v.x), type[i] = std::uint8_t(v.y); });
}

std::size_t ParticleStore::bytes() const {
  return (position.capacity() + velocity.capacity() + omega.capacity() + force.capacity() +
          torque.capacity() + external_force.capacity()) *
             sizeof(V3) +
         (radius.capacity() + inv_mass.capacity() + inv_inertia.capacity()) * sizeof(double) +
         type.capacity() + id.capacity() * sizeof(std::uint32_t);
}

std::array<bool, kWalls> parse_walls(const std::string& text) {
  std::array<bool, kWalls> on{};
  std::istringstream in(text);
  std::string w;
  static const char* names[kWalls] = {"x0", "x1", "y0", "y1", "z0", "z1"};
  while (in >> w) {
    for (char& c : w)
      if (c == ',') c = ' ';
    std::istringstream parts(w);
    std::string p;
    while (parts >> p) {
      if (p == "all") {
        on.fill(true);
        continue;
      }
      if (p == "none") {
        on.fill(false);
        continue;
      }
      bool found = false;
      for (int k = 0; k < kWalls; ++k)
        if (p == names[k]) on[k] = true, found = true;
      if (!found)
        throw std::invalid_argument("unknown wall '" + p +
                                    "' (expected x0 x1 y0 y1 z0 z1, all or none)");
    }
  }
  return on;
}

std::array<bool, 3> parse_periodic(const std::string& text) {
  std::array<bool, 3> p{};
  for (char c : text) {
    if (c == 'x')
      p[0] = true;
    else if (c == 'y')
      p[1] = true;
    else if (c == 'z')
      p[2] = true;
    else if (c != ' ' && c != ',')
      throw std::invalid_argument(std::string("unknown periodic direction '") + c +
                                  "' (expected x, y, z)");
  }
  return p;
}

}  // namespace fictio::dem
