// Contact search with cell-linked lists and a Verlet neighbour list (skin s).
//
//   cells: the box [0, L] split into cells of edge h ≥ 2 r_max + s (about 1.5 d for s = d/2)
//   sort:  particles are re-ordered by cell, c = i + n_x (j + n_y k): a z-layer of cells is one
//          contiguous index range (what the race-free force phases use)
//   list:  particle i owns pair (i, j) when j lies in i's cell with j > i or in one of the 13
//          "forward" neighbour cells (half stencil), and |x_i − x_j| < r_i + r_j + s
//          (minimum image across periodic directions); so i's pairs reach only layers k, k+1
//   spheres: each large sphere visits only the cells its bounding box (R + r_max + s) covers,
//          and registers itself there; a particle checks the spheres of its own cell
//   walls: an entry per enabled wall plane closer than r_i + s
//   rebuild when max |x − x_rebuild| > s/2 over all bodies (as LIGGGHTS `neighbor` with
//          delay 0); tangential histories are carried from the old list to the new one
//          (saved as compact records, then placed under either owner; ξ_ji = −ξ_ij); the list
//          is rebuilt in its own storage
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "core/dem/bodies.hpp"

namespace fictio::dem {

// Entry tags in a neighbour list: a particle index, or a sphere, or a wall.
inline constexpr std::uint32_t kSphereTag = 0xF0000000u;
inline constexpr std::uint32_t kWallTag = 0xFFFFFF00u;
inline bool is_particle(std::uint32_t e) { return e < kSphereTag; }
inline bool is_wall(std::uint32_t e) { return e >= kWallTag; }

struct NeighbourList {
  std::vector<std::uint32_t> offset;       // N + 1
  std::vector<std::uint32_t> other;        // particle index, kSphereTag + s or kWallTag + w
  std::vector<F3> history;                 // tangential spring ξ per entry [m]
  std::vector<std::uint32_t> layer_start;  // particle range of each z-layer of cells, n_z + 1
  std::vector<std::uint32_t> row_start;  // particle range of each row (y, z) of cells, n_y n_z + 1
  int rows_per_layer = 1;                // n_y
  std::size_t bytes() const {
    return offset.capacity() * 4 + other.capacity() * 4 + history.capacity() * sizeof(F3) +
           layer_start.capacity() * 4 + row_start.capacity() * 4;
  }
};

struct Domain {
  V3 box{0.15, 0.15, 0.6};         // [0, L]
  std::array<bool, 3> periodic{};  // minimum image along these
  std::array<bool, kWalls> walls{};
  // minimum-image separation a − b
  V3 separation(const V3& a, const V3& b) const {
    V3 d = a - b;
    for (int k = 0; k < 3; ++k)
      if (periodic[k]) d[k] -= box[k] * std::nearbyint(d[k] / box[k]);
    return d;
  }
  bool any_periodic() const { return periodic[0] || periodic[1] || periodic[2]; }
};

class ContactSearch {
 public:
  // h: cell edge (≥ 2 r_max + skin); throws when a periodic direction has < 3 cells.
  void configure(const Domain& domain, double skin_m, double r_max_m);
  // Wraps periodic positions, sorts `particles` by cell (perm: new i ← old perm[i]), builds the
  // list with histories carried over from `list`, which it replaces. Each owner's entries: its
  // particles (own cell, then the forward cells in the stencil's order, by index within a
  // cell), then spheres, then walls; the order the kernel sums in, which the saved-springs pass
  // relies on too (particles before the rest).
  // v3_scratch: an array of N vectors the caller overwrites after the rebuild anyway (the
  // solver's rebuild reference positions), used for the permutation instead of a kept one.
  // spring_set (the contact kernel's bytes, one per entry: for particle entries 0 guarantees
  // ξ = 0; wall and sphere entries are always read): when given,
  // it is rewritten for the new list (1 where a spring was carried over, else 0); when
  // `spring_set_valid`, its bytes for the old list also spare reading the histories of the
  // entries marked 0.
  void rebuild(ParticleStore& particles, const std::vector<SphereBody>& spheres,
               NeighbourList& list, std::vector<V3>* v3_scratch = nullptr,
               std::vector<std::uint8_t>* spring_set = nullptr, bool spring_set_valid = false);
  // the last rebuild's blocks of cells: whether their entries were counted first (no counts
  // of an earlier rebuild to size their regions in the list from), how many outgrew their
  // region, how many regions moved right (behind blocks that outgrew theirs), how many moved
  // left behind a region that moved right
  struct BlockMoves {
    bool counted = false;
    std::size_t spilled = 0, moved_right = 0, left_behind_right = 0;
  };
  BlockMoves last_block_moves() const { return block_moves_; }
  std::array<int, 3> cells() const { return n_; }
  double cell_size(int d) const { return h_[d]; }
  double skin() const { return skin_; }
  std::size_t block_bytes() const {
    std::size_t b = block_spill_.capacity() * sizeof(std::vector<std::uint32_t>);
    for (const auto& v : block_spill_) b += v.capacity() * 4;
    b += (block_used_.capacity() + block_in_region_.capacity() + block_region_.capacity()) *
         sizeof(std::size_t);
    return b;
  }
  std::size_t saved_bytes() const {
    std::size_t b = saved_.capacity() * sizeof(std::vector<SavedSpring>);
    for (const auto& v : saved_) b += v.capacity() * sizeof(SavedSpring);
    return b;
  }
  std::size_t bytes() const {
    return (cell_start_.capacity() + sphere_start_.capacity() + sphere_ids_.capacity() +
            cell_of_.capacity()) *
               4 +
           saved_bytes() + (perm_.capacity() + new_of_.capacity()) * 4 +
           permute_scratch_.v3.capacity() * sizeof(V3) + block_bytes();
  }

 private:
  int cell_coord(double x, int d) const;
  Domain domain_;
  double skin_ = 0.0, r_max_ = 0.0;
  std::array<int, 3> n_{1, 1, 1};
  std::array<double, 3> h_{1, 1, 1};
  std::vector<std::uint32_t> cell_start_, sphere_start_, sphere_ids_, cell_of_;
  struct SavedSpring {  // a tangential spring across a rebuild, in the old numbering
    std::uint32_t owner, entry;
    F3 xi;
  };
  // per block of kOwnersPerBlock owners, its saved springs (kept between rebuilds)
  static constexpr std::size_t kOwnersPerBlock = 4096;
  std::vector<std::vector<SavedSpring>> saved_;
  std::vector<std::uint32_t> perm_, new_of_;  // rebuild work arrays, kept
  static constexpr std::size_t kCellsPerBlock = 64;
  // per block of cells: its entries at the last rebuild (what its region in the list is sized
  // from), how many of them are in its region, where its region starts, what spilled over
  std::vector<std::size_t> block_used_, block_in_region_, block_region_;
  std::vector<std::vector<std::uint32_t>> block_spill_;
  BlockMoves block_moves_;
  ParticleStore::PermuteScratch permute_scratch_;  // (fresh buffers cost page faults)
};

// Brute force (tests): every pair of bodies closer than r_a + r_b + gap, as (id_a, entry) with
// particles named by ParticleStore::id, spheres and walls by their tags; sorted, a < b for pairs.
std::vector<std::pair<std::uint64_t, std::uint64_t>> brute_force_pairs(
    const ParticleStore& p, const std::vector<SphereBody>& spheres, const Domain& domain,
    double gap);
// The same set read from a neighbour list, keeping entries closer than r_a + r_b + gap.
std::vector<std::pair<std::uint64_t, std::uint64_t>> list_pairs(
    const ParticleStore& p, const std::vector<SphereBody>& spheres, const Domain& domain,
    const NeighbourList& list, double gap);

// Wall w (0…5: x0 x1 y0 y1 z0 z1) of the box: the distance of x from it, and its normal into
// the box.
inline double wall_gap(const V3& x, const V3& box, int w) {
  const int d = w / 2;
  return (w % 2 == 0) ? x[d] : box[d] - x[d];
}
inline V3 wall_normal(int w) {
  V3 n;
  n[w / 2] = (w % 2 == 0) ? 1.0 : -1.0;
  return n;
}

}  // namespace fictio::dem
