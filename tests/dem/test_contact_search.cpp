// Cell-linked-list contacts against brute force (waLBerla LinkedCellsVsBruteForce-style).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "core/dem/dem_solver.hpp"
#include "helpers.hpp"

using namespace fictio::dem;
using namespace fictio::dem::test;

namespace {
struct Config {
  ParticleStore p;
  std::vector<SphereBody> spheres;
  Domain domain;
};

// polydisperse: radii in 0.7–1.3 r; otherwise every particle has r (the search's one cut-off)
Config random_config(std::uint64_t seed, std::array<bool, 3> periodic, std::size_t n, int spheres,
                     bool polydisperse = true) {
  Config c;
  c.domain.box = {20 * kD, 17 * kD, 23 * kD};
  c.domain.periodic = periodic;
  c.domain.walls.fill(true);
  for (int d = 0; d < 3; ++d)
    if (periodic[d]) c.domain.walls[2 * d] = c.domain.walls[2 * d + 1] = false;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t i = 0; i < n; ++i) {
    const double r = polydisperse ? kR * (0.7 + 0.6 * u(rng)) : kR;
    V3 x{u(rng) * c.domain.box.x, u(rng) * c.domain.box.y, u(rng) * c.domain.box.z};
    c.p.add(x, r, kRho);
  }
  // particles in the eight corner cells, some touching two or three walls, one slightly out
  for (int k = 0; k < 8; ++k) {
    V3 x;
    for (int d = 0; d < 3; ++d) x[d] = ((k >> d) & 1) ? c.domain.box[d] - 0.3 * kR : 0.4 * kR;
    c.p.add(x, kR, kRho);
    V3 y = x;
    y.x = ((k & 1) ? c.domain.box.x + 0.1 * kR : -0.1 * kR);
    c.p.add(y, kR, kRho);
  }
  for (int s = 0; s < spheres; ++s) {
    const double R = 20 * kR * (s == 0 ? 1.0 : 0.5);
    V3 x{u(rng) * c.domain.box.x, u(rng) * c.domain.box.y, u(rng) * c.domain.box.z};
    if (s == 1)
      x = {0.5 * R, 0.5 * R, c.domain.box.z - 0.5 * R};  // across a corner (and a periodic seam)
    c.spheres.push_back(SphereBody::make(x, R, kRho, s == 0));
  }
  return c;
}

// The order of each owner's entries, which fixes the order forces are summed in (so a rebuild
// written another way must keep it to keep a run's bits): its particles first, by their cell's
// place in the half stencil (its own cell, then the 13 forward cells of contact_search.cpp, in
// that order) and by index within a cell; then the spheres and walls. Returns the owners out of
// that order.
std::size_t owners_out_of_order(const ParticleStore& p, const Domain& dm, const ContactSearch& s,
                                const NeighbourList& list) {
  static const int fwd[13][3] = {{1, 0, 0},  {-1, 1, 0}, {0, 1, 0},  {1, 1, 0}, {-1, -1, 1},
                                 {0, -1, 1}, {1, -1, 1}, {-1, 0, 1}, {0, 0, 1}, {1, 0, 1},
                                 {-1, 1, 1}, {0, 1, 1},  {1, 1, 1}};
  const auto n = s.cells();
  auto cell = [&](std::size_t i, int d) {
    return std::clamp(int(std::floor(p.position[i][d] / s.cell_size(d))), 0, n[d] - 1);
  };
  std::size_t bad = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    long last = -1;
    bool tail = false, ok = true;
    for (std::uint32_t k = list.offset[i]; k < list.offset[i + 1] && ok; ++k) {
      const std::uint32_t j = list.other[k];
      if (!is_particle(j)) {
        tail = true;
        continue;
      }
      int rank = -1, dl[3];
      for (int d = 0; d < 3; ++d) {
        dl[d] = cell(j, d) - cell(i, d);
        if (dm.periodic[d]) dl[d] = ((dl[d] + 1) % n[d] + n[d]) % n[d] - 1;  // into −1 … 1
      }
      if (dl[0] == 0 && dl[1] == 0 && dl[2] == 0) rank = 0;
      for (int f = 0; f < 13 && rank < 0; ++f)
        if (dl[0] == fwd[f][0] && dl[1] == fwd[f][1] && dl[2] == fwd[f][2]) rank = f + 1;
      const long key = long(rank) * long(p.size()) + long(j);
      ok = !tail && rank >= 0 && key > last;
      last = key;
    }
    bad += !ok;
  }
  return bad;
}

void check_equal(Config c) {
  const double skin = 0.5 * kD;
  ContactSearch search;
  search.configure(c.domain, skin, 0.65 * kD);
  NeighbourList list;
  search.rebuild(c.p, c.spheres, list);
  CHECK(owners_out_of_order(c.p, c.domain, search, list) == 0);
  // rebuild wraps periodic positions: brute force after it
  for (double gap : {0.0, 0.5 * skin, 0.999 * skin}) {
    CAPTURE(gap);
    const auto brute = brute_force_pairs(c.p, c.spheres, c.domain, gap);
    const auto cells = list_pairs(c.p, c.spheres, c.domain, list, gap);
    CHECK(brute.size() == cells.size());
    CHECK(brute == cells);
  }
  // each pair appears once
  auto all = list_pairs(c.p, c.spheres, c.domain, list, 10.0);
  CHECK(std::adjacent_find(all.begin(), all.end()) == all.end());
  // moved by less than skin/2 without a rebuild: every contact still in the list
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double step = 0.49 * skin / std::sqrt(3.0);
  for (std::size_t i = 0; i < c.p.size(); ++i)
    c.p.position[i] += V3{u(rng) * step, u(rng) * step, u(rng) * step};
  for (auto& s : c.spheres) s.position += V3{step, -step, step};
  // the sphere moved too: a relative displacement up to skin, still covered
  CHECK(brute_force_pairs(c.p, c.spheres, c.domain, 0.0) ==
        list_pairs(c.p, c.spheres, c.domain, list, 0.0));
}
}  // namespace

TEST_SUITE("dem_contact_search") {
  TEST_CASE("cell lists equal brute force: walls, corners, spheres 20x larger") {
    check_equal(random_config(1, {false, false, false}, 2500, 2));
    check_equal(random_config(2, {false, false, false}, 800, 0));
  }
  TEST_CASE("cell lists equal brute force: periodic x y, and x y z") {
    check_equal(random_config(3, {true, true, false}, 2500, 2));
    check_equal(random_config(4, {true, true, true}, 2500, 2));
  }
  TEST_CASE("cell lists equal brute force: one particle size, walls and periodic") {
    check_equal(random_config(11, {false, false, false}, 3000, 2, false));
    check_equal(random_config(12, {true, false, true}, 3000, 1, false));
  }
  // a box 3 cells wide in x (where neighbouring runs of cells touch), periodic in x or not
  TEST_CASE("cell lists equal brute force: a box three cells wide") {
    for (const bool px : {false, true}) {
      CAPTURE(px);
      Config c = random_config(13, {px, false, false}, 600, 0, false);
      c.domain.box.x = 3.3 * (1.3 * kD + 0.5 * kD);  // 3 cells of 2 r_max + skin
      for (auto& x : c.p.position) x.x = std::fmod(std::abs(x.x), c.domain.box.x);
      check_equal(c);
    }
  }
  // The rebuild writes each block of cells' entries into a region of the list sized from its
  // count at the last rebuild. Here the bed changes under one search between rebuilds, twice:
  // from sparse to one with a dense layer at 8–10 d (its blocks outgrow their regions and spill,
  // the blocks above move right behind them) and no particles at 10–20 d (so that the blocks
  // higher up move left again, behind regions that moved right); then back (the emptied blocks
  // spill). Beds of several sizes and of one (the vector candidate test).
  TEST_CASE("cell lists equal brute force when the blocks of cells grow and shrink") {
    for (const bool polydisperse : {true, false}) {
      CAPTURE(polydisperse);
      const Config sparse = random_config(21, {false, false, false}, 2000, 1, polydisperse);
      Config dense;
      dense.domain = sparse.domain, dense.spheres = sparse.spheres;
      for (std::size_t i = 0; i < sparse.p.size(); ++i) {
        const V3 x = sparse.p.position[i];
        if (x.z < 10 * kD || x.z > 20 * kD) dense.p.add(x, sparse.p.radius[i], kRho);
      }
      std::mt19937_64 rng(22);
      std::uniform_real_distribution<double> u(0.0, 1.0);
      for (int m = 0; m < 300; ++m) {
        const V3 x{u(rng) * dense.domain.box.x, u(rng) * dense.domain.box.y, (8 + 2 * u(rng)) * kD};
        dense.p.add(x, polydisperse ? kR * (0.7 + 0.6 * u(rng)) : kR, kRho);
      }
      ContactSearch search;
      search.configure(sparse.domain, 0.5 * kD, 0.65 * kD);
      NeighbourList list;
      for (int round = 0; round < 4; ++round) {
        CAPTURE(round);
        Config c = round % 2 == 1 ? dense : sparse;
        search.rebuild(c.p, c.spheres, list);
        const ContactSearch::BlockMoves moves = search.last_block_moves();
        CHECK(moves.counted == (round == 0));
        if (round == 0) {
          CHECK(moves.spilled == 0);
          CHECK(moves.moved_right == 0);
        } else {
          CHECK(moves.spilled > 0);
        }
        if (round % 2 == 1) {  // dense after sparse
          CHECK(moves.moved_right > 0);
          CHECK(moves.left_behind_right > 0);
        }
        CHECK(owners_out_of_order(c.p, c.domain, search, list) == 0);
        CHECK(list.other.size() == list.offset[c.p.size()]);
        CHECK(brute_force_pairs(c.p, c.spheres, c.domain, 0.999 * 0.5 * kD) ==
              list_pairs(c.p, c.spheres, c.domain, list, 0.999 * 0.5 * kD));
      }
    }
  }
  TEST_CASE("tangential history survives a rebuild, with its sign") {
    Config c = random_config(5, {true, false, false}, 3000, 1);
    ContactSearch search;
    search.configure(c.domain, 0.5 * kD, 0.65 * kD);
    NeighbourList list;
    search.rebuild(c.p, c.spheres, list);
    // ξ antisymmetric in the pair: id_i − id_j (walls and spheres: id_i + tag offset)
    auto value = [&](std::size_t i, std::uint32_t e) {
      return is_particle(e) ? float(c.p.id[i]) - float(c.p.id[e]) : float(c.p.id[i]) + 0.5f;
    };
    std::size_t before = 0;
    for (std::size_t i = 0; i < c.p.size(); ++i)
      for (std::uint32_t k = list.offset[i]; k < list.offset[i + 1]; ++k)
        list.history[k] = F3{value(i, list.other[k]), 1.f, 0.f}, ++before;
    // move particles (so that cells, order and pair owners change) and rebuild
    std::mt19937_64 rng(9);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& x : c.p.position) x += V3{u(rng), u(rng), u(rng)} * (0.2 * kD);
    search.rebuild(c.p, c.spheres, list);
    std::size_t kept = 0, wrong = 0;
    for (std::size_t i = 0; i < c.p.size(); ++i)
      for (std::uint32_t k = list.offset[i]; k < list.offset[i + 1]; ++k) {
        const F3 h = list.history[k];
        if (h.y == 0.f && h.x == 0.f) continue;  // a new pair
        ++kept;
        const float sign = h.y;  // +1 when the owner is unchanged, −1 when swapped
        if (h.x != sign * value(i, list.other[k]) && h.x != value(i, list.other[k])) ++wrong;
        if (is_particle(list.other[k]) && h.x != value(i, list.other[k])) ++wrong;
      }
    CHECK(wrong == 0);
    CHECK(kept > before / 2);
  }
  TEST_CASE(
      "the kernel's spring bytes spare the histories marked 0 and come back for the new list") {
    Config c = random_config(6, {true, false, false}, 3000, 1);
    ContactSearch search;
    search.configure(c.domain, 0.5 * kD, 0.65 * kD);
    NeighbourList list;
    search.rebuild(c.p, c.spheres, list);
    // as the kernel leaves them: a particle entry's byte 0 guarantees ξ = 0 (here every third);
    // wall and sphere entries carry springs whatever their (stale) byte says
    std::vector<std::uint8_t> bytes(list.history.size(), 0);
    std::size_t walls_marked_0 = 0;
    for (std::size_t i = 0; i < c.p.size(); ++i)
      for (std::uint32_t k = list.offset[i]; k < list.offset[i + 1]; ++k) {
        const bool particle = is_particle(list.other[k]);
        const bool set = particle ? k % 3 != 0 : k % 2 == 0;
        bytes[k] = set;
        walls_marked_0 += !particle && !set;
        list.history[k] = particle && !set ? F3{} : F3{float(c.p.id[i]) + 0.25f, -1.f, 2.f};
      }
    REQUIRE(walls_marked_0 > 0);
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (auto& x : c.p.position) x += V3{u(rng), u(rng), u(rng)} * (0.2 * kD);
    Config c_ref = c;
    NeighbourList list_ref = list;
    ContactSearch search_ref = search;
    search_ref.rebuild(c_ref.p, c_ref.spheres, list_ref);  // every history read
    search.rebuild(c.p, c.spheres, list, nullptr, &bytes, true);
    REQUIRE(list.other == list_ref.other);
    REQUIRE(bytes.size() == list.history.size());
    std::size_t differ = 0, wrong_bytes = 0, carried = 0;
    for (std::size_t k = 0; k < list.history.size(); ++k) {
      const F3 a = list.history[k], b = list_ref.history[k];
      differ += a.x != b.x || a.y != b.y || a.z != b.z;
      const bool nonzero = a.x != 0.f || a.y != 0.f || a.z != 0.f;
      wrong_bytes += bytes[k] != std::uint8_t(nonzero);
      carried += nonzero;
    }
    CHECK(differ == 0);
    CHECK(wrong_bytes == 0);
    CHECK(carried > 0);
  }
}
