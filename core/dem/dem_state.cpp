// What carries a DEM run across files: the tangential springs of a packed bed (.fbed) and the
// whole state of a checkpoint (DemState).
#include <stdexcept>

#include "core/dem/dem_solver.hpp"

namespace fictio::dem {

std::vector<ContactHistory> DemSolver::contact_histories() const {
  std::vector<ContactHistory> out;
  for (std::size_t i = 0; i < p_.size(); ++i)
    for (std::uint32_t k = list_.offset[i]; k < list_.offset[i + 1]; ++k) {
      const F3 h = list_.history[k];
      if (h.x == 0.f && h.y == 0.f && h.z == 0.f) continue;
      const std::uint32_t e = list_.other[k];
      out.push_back({p_.id[i], is_particle(e) ? p_.id[e] : e, h});
    }
  return out;
}

std::size_t DemSolver::set_contact_histories(const std::vector<ContactHistory>& records) {
  if (need_rebuild_) rebuild();
  constexpr std::uint32_t kNone = 0xFFFFFFFFu;
  std::uint32_t max_id = 0;
  for (std::uint32_t id : p_.id) max_id = std::max(max_id, id);
  std::vector<std::uint32_t> index(p_.size() ? std::size_t(max_id) + 1 : 0, kNone);  // id → index
  for (std::size_t i = 0; i < p_.size(); ++i) index[p_.id[i]] = std::uint32_t(i);
  auto lookup = [&](std::uint32_t id) { return id < index.size() ? index[id] : kNone; };
  auto entry = [&](std::uint32_t i, std::uint32_t e) -> F3* {
    for (std::uint32_t k = list_.offset[i]; k < list_.offset[i + 1]; ++k)
      if (list_.other[k] == e) return &list_.history[k];
    return nullptr;
  };
  // writes each record into its entry (pair owned by b: −ξ); returns the count placed
  auto place = [&] {
    std::size_t placed = 0;
    for (const ContactHistory& r : records) {
      const std::uint32_t i = lookup(r.a);
      if (i == kNone) continue;
      F3* h = nullptr;
      float sign = 1.f;
      if (is_particle(r.b)) {
        const std::uint32_t j = lookup(r.b);
        if (j == kNone) continue;
        h = entry(i, j);
        if (!h && (h = entry(j, i))) sign = -1.f;
      } else {
        h = entry(i, r.b);
      }
      if (!h) continue;
      *h = F3{sign * r.xi.x, sign * r.xi.y, sign * r.xi.z};
      ++placed;
    }
    return placed;
  };
  // the construction's forces again, from the placed histories (the others from zero, as
  // there); then the placed values exactly as recorded
  std::fill(list_.history.begin(), list_.history.end(), F3{});
  std::fill(ss_history_.begin(), ss_history_.end(), F3{});
  std::fill(sw_history_.begin(), sw_history_.end(), F3{});
  place();
  std::fill(p_.force.begin(), p_.force.end(), V3{});
  std::fill(p_.torque.begin(), p_.torque.end(), V3{});
  for (SphereBody& b : spheres_) b.force = {}, b.torque = {};
  contact_forces();
  return place();
}

DemState DemSolver::state() const {
  return DemState{
      p_,          spheres_,      list_,   x_ref_,         sphere_x_ref_,    ss_history_,
      sw_history_, need_rebuild_, time_s_, timings_.steps, timings_.rebuilds};
}

void DemSolver::restore(DemState s) {
  const std::size_t n = s.particles.size(), S = s.spheres.size();
  const ParticleStore& p = s.particles;
  const bool sizes_agree =
      p.velocity.size() == n && p.omega.size() == n && p.force.size() == n &&
      p.torque.size() == n && p.radius.size() == n && p.inv_mass.size() == n &&
      p.inv_inertia.size() == n && p.type.size() == n && p.id.size() == n &&
      (p.external_force.empty() || p.external_force.size() == n) && s.list.offset.size() == n + 1 &&
      s.list.other.size() == s.list.history.size() && s.list.offset.back() == s.list.other.size() &&
      s.x_ref.size() == n && s.sphere_x_ref.size() == S && s.ss_history.size() == S * S &&
      s.sw_history.size() == S * kWalls && S == spheres_.size();
  if (!sizes_agree) throw std::invalid_argument("DEM state: its arrays' sizes disagree");
  // the force phases' particle ranges, per z-layer and per row of the search grid
  const auto cells = search_.cells();
  if (s.list.layer_start.size() != std::size_t(cells[2]) + 1 ||
      s.list.row_start.size() != std::size_t(cells[1]) * cells[2] + 1 ||
      s.list.rows_per_layer != cells[1] || s.list.layer_start.back() != n ||
      s.list.row_start.back() != n)
    throw std::invalid_argument("DEM state: its neighbour list is not on this search grid");
  for (std::uint32_t e : s.list.other)
    if (is_particle(e) ? e >= n : (!is_wall(e) && e - kSphereTag >= S))
      throw std::invalid_argument("DEM state: a neighbour-list entry names no body");
  p_ = std::move(s.particles);
  spheres_ = std::move(s.spheres);
  list_ = std::move(s.list);
  x_ref_ = std::move(s.x_ref);
  sphere_x_ref_ = std::move(s.sphere_x_ref);
  ss_history_ = std::move(s.ss_history);
  sw_history_ = std::move(s.sw_history);
  need_rebuild_ = s.need_rebuild;
  max_disp2_ = 0.0;     // the next drift measures it from x_ref
  find_uniform_mass();  // as the last rebuild found it: the masses have not changed since
  time_s_ = s.time_s;
  timings_.steps = s.steps;
  timings_.rebuilds = s.rebuilds;
}

}  // namespace fictio::dem
