// What carries a DEM run across files: the tangential springs of a packed bed (.fbed) and the
// whole state of a checkpoint (DemState).
#include <algorithm>
#include <stdexcept>
#include <string>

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
  spring_set_stale_ = true;
  std::fill(p_.force.begin(), p_.force.end(), V3{});
  std::fill(p_.torque.begin(), p_.torque.end(), V3{});
  for (SphereBody& b : spheres_) b.force = {}, b.torque = {};
  contact_forces();
  const std::size_t placed = place();  // (after the pass: its spring_set bytes are stale again)
  spring_set_stale_ = true;
  return placed;
}

DemState DemSolver::state() const {
  return DemState{
      p_,          spheres_,      list_,   x_ref_,         sphere_x_ref_,    ss_history_,
      sw_history_, need_rebuild_, time_s_, timings_.steps, timings_.rebuilds};
}

std::string DemState::inconsistency() const {
  const ParticleStore& p = particles;
  const std::size_t n = p.size(), S = spheres.size();
  for (std::size_t len :
       {p.velocity.size(), p.omega.size(), p.force.size(), p.torque.size(), p.radius.size(),
        p.inv_mass.size(), p.inv_inertia.size(), p.type.size(), p.id.size(), x_ref.size()})
    if (len != n)
      return "a particle array holds " + std::to_string(len) + " of " + std::to_string(n) +
             " particles";
  if (!(p.external_force.empty() || p.external_force.size() == n))
    return "the particles' gas forces do not match the particles";
  if (sphere_x_ref.size() != S || ss_history.size() != S * S || sw_history.size() != S * kWalls)
    return "a sphere array does not match the " + std::to_string(S) + " spheres";
  std::vector<char> seen(n, 0);
  for (std::uint32_t id : p.id) {
    if (id >= n || seen[id]) return "particle ids are not 0 … N − 1, each once";
    seen[id] = 1;
  }
  const NeighbourList& l = list;
  if (l.offset.size() != n + 1 || l.offset.front() != 0 || l.offset.back() != l.other.size() ||
      l.history.size() != l.other.size() || !std::is_sorted(l.offset.begin(), l.offset.end()))
    return "the neighbour list's offsets do not fit its entries";
  for (std::uint32_t e : l.other)
    if (is_particle(e) ? e >= n
        : is_wall(e)   ? e - kWallTag >= std::uint32_t(kWalls)
                       : e - kSphereTag >= S)
      return "a neighbour-list entry names no particle, sphere or wall";
  for (const auto* ranges : {&l.layer_start, &l.row_start})
    if (ranges->empty() || !std::is_sorted(ranges->begin(), ranges->end()) || ranges->back() > n ||
        ranges->front() != 0)
      return "the neighbour list's layer or row ranges are not particle ranges";
  return {};
}

void DemSolver::restore(DemState s) {
  const std::size_t n = s.particles.size();
  if (const std::string bad = s.inconsistency(); !bad.empty())
    throw std::invalid_argument("DEM state: " + bad);
  if (s.spheres.size() != spheres_.size())
    throw std::invalid_argument("DEM state: " + std::to_string(s.spheres.size()) +
                                " spheres, the solver " + std::to_string(spheres_.size()));
  // the force phases' particle ranges, per z-layer and per row of the search grid
  const auto cells = search_.cells();
  if (s.list.layer_start.size() != std::size_t(cells[2]) + 1 ||
      s.list.row_start.size() != std::size_t(cells[1]) * cells[2] + 1 ||
      s.list.rows_per_layer != cells[1] || s.list.layer_start.back() != n ||
      s.list.row_start.back() != n)
    throw std::invalid_argument("DEM state: its neighbour list is not on this search grid");
  p_ = std::move(s.particles);
  spheres_ = std::move(s.spheres);
  list_ = std::move(s.list);
  spring_set_stale_ = true;
  last_writer_stale_ = true;
  block_graph_stale_ = true;
  fused_kicks_ = 0;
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
