// Renaming the particles of contact-history records when particles are dropped or reordered
// (a loaded bed with particles carved out, a bed written in record order).
#pragma once
#include <cstdint>
#include <vector>

#include "core/dem/contact_search.hpp"
#include "core/dem/dem_solver.hpp"

namespace fictio::dem {

// new_id[old id] = kRemoved: the particle is gone.
inline constexpr std::uint32_t kRemoved = 0xFFFFFFFFu;

// Renames the particles of history records: new_id[old id] (kRemoved: the particle is gone, its
// records are dropped; ids past the end likewise). Walls and spheres keep their tags.
inline void renumber_histories(std::vector<ContactHistory>& h,
                               const std::vector<std::uint32_t>& new_id) {
  auto rename = [&](std::uint32_t id) { return id < new_id.size() ? new_id[id] : kRemoved; };
  std::size_t kept = 0;
  for (ContactHistory r : h) {
    r.a = rename(r.a);
    if (is_particle(r.b)) r.b = rename(r.b);
    if (r.a != kRemoved && r.b != kRemoved) h[kept++] = r;
  }
  h.resize(kept);
}

}  // namespace fictio::dem
