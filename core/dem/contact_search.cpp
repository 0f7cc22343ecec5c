#include "core/dem/contact_search.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#if defined(__AVX512F__) && defined(__AVX512VL__)
#include "core/dem/avx512_xyz.hpp"
#define FICTIO_SEARCH_AVX512 1
#endif

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>

namespace fictio::dem {

namespace {
struct Offset {
  int dx, dy, dz;
};
// the 13 forward neighbour cells of the half stencil
constexpr std::array<Offset, 13> kForward = {{{1, 0, 0},
                                              {-1, 1, 0},
                                              {0, 1, 0},
                                              {1, 1, 0},
                                              {-1, -1, 1},
                                              {0, -1, 1},
                                              {1, -1, 1},
                                              {-1, 0, 1},
                                              {0, 0, 1},
                                              {1, 0, 1},
                                              {-1, 1, 1},
                                              {0, 1, 1},
                                              {1, 1, 1}}};

#ifdef FICTIO_SEARCH_AVX512
static_assert(sizeof(V3) == 3 * sizeof(double), "the vector test loads V3s as packed doubles");
// Candidates [j0, j1) of a particle at xi (equal radii, no periodic direction), 8 at a time:
// eight consecutive positions are three vector loads, sorted into x, y and z by permutes;
// the indices of those closer than √cut2 are compressed into out[n...] (8 slots to spare).
// The same arithmetic as the scalar loop (r² = fma(z, z, fma(x, x, y y)), the contraction
// GCC and Clang make of norm2 there by default), so the same list (a build with
// -ffp-contract=off could differ for a pair at the cut-off to the last bit).
void test_run_avx512(const V3* x, const V3& xi, double cut2, std::size_t j0, std::size_t j1,
                     std::uint32_t* out, std::size_t& n) {
  const __m512d xix = _mm512_set1_pd(xi.x), xiy = _mm512_set1_pd(xi.y), xiz = _mm512_set1_pd(xi.z),
                c2 = _mm512_set1_pd(cut2);
  const __m256i lane = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  for (std::size_t j = j0; j < j1; j += 8) {
    // the last group of fewer than 8: masked loads (3 doubles a candidate) and a masked test
    const unsigned left = unsigned(std::min<std::size_t>(8, j1 - j));
    const std::uint32_t m = left == 8 ? 0xFFFFFFu : (1u << (3 * left)) - 1u;
    const double* const q = &x[j].x;
    const __m512d a = _mm512_maskz_loadu_pd(__mmask8(m), q),
                  b = _mm512_maskz_loadu_pd(__mmask8(m >> 8), q + 8),
                  c = _mm512_maskz_loadu_pd(__mmask8(m >> 16), q + 16);
    const detail::Xyz8 p = detail::split_xyz(a, b, c);
    const __m512d dx = _mm512_sub_pd(xix, p.x), dy = _mm512_sub_pd(xiy, p.y),
                  dz = _mm512_sub_pd(xiz, p.z);
    const __m512d r2 = _mm512_fmadd_pd(dz, dz, _mm512_fmadd_pd(dx, dx, _mm512_mul_pd(dy, dy)));
    const __mmask8 t = _mm512_mask_cmp_pd_mask(__mmask8((1u << left) - 1u), r2, c2, _CMP_LT_OQ);
    const __m256i jv = _mm256_add_epi32(_mm256_set1_epi32(int(j)), lane);
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(out + n), _mm256_maskz_compress_epi32(t, jv));
    n += std::size_t(__builtin_popcount(unsigned(t)));
  }
}
#endif

// Capacity for n elements plus 1/16: a list that grows by a few entries between rebuilds is
// not reallocated each time, nor doubled (std::vector's growth) for a small excess.
template <class T>
void reserve_with_headroom(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 16);
}

double wall_distance(const V3& x, const V3& box, int w) {
  const int d = w / 2;
  return (w % 2 == 0) ? x[d] : box[d] - x[d];
}
}  // namespace

void ContactSearch::configure(const Domain& domain, double skin_m, double r_max_m) {
  if (!(skin_m > 0.0) || !(r_max_m > 0.0))
    throw std::invalid_argument("contact search: skin and radius must be > 0");
  domain_ = domain;
  for (int d = 0; d < 3; ++d)
    if (domain_.periodic[d]) domain_.walls[2 * d] = domain_.walls[2 * d + 1] = false;
  skin_ = skin_m;
  r_max_ = r_max_m;
  block_used_.clear();  // the next rebuild counts its blocks' entries afresh
  const double h_min = 2.0 * r_max_m + skin_m;
  for (int d = 0; d < 3; ++d) {
    n_[d] = std::max(1, int(std::floor(domain_.box[d] / h_min)));
    h_[d] = domain_.box[d] / n_[d];
    if (domain_.periodic[d] && n_[d] < 3)
      throw std::invalid_argument(std::string("periodic direction ") + "xyz"[d] +
                                  " needs a box of at least 3 cells of " + std::to_string(h_min) +
                                  " m");
  }
}

int ContactSearch::cell_coord(double x, int d) const {
  const int c = int(std::floor(x / h_[d]));
  return std::clamp(c, 0, n_[d] - 1);
}

void ContactSearch::rebuild(ParticleStore& p, const std::vector<SphereBody>& spheres,
                            NeighbourList& list, std::vector<V3>* v3_scratch,
                            std::vector<std::uint8_t>* spring_set, bool spring_set_valid) {
  const std::size_t N = p.size();
  const std::size_t nxy = std::size_t(n_[0]) * n_[1], ncell = nxy * n_[2];
  const V3 box = domain_.box;

  // 1. wrap periodic positions, cell of each particle
  cell_of_.resize(N);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, N, 4096), [&](const auto& r) {
    for (std::size_t i = r.begin(); i < r.end(); ++i) {
      V3& x = p.position[i];
      for (int d = 0; d < 3; ++d)
        if (domain_.periodic[d]) x[d] -= box[d] * std::floor(x[d] / box[d]);
      cell_of_[i] =
          std::uint32_t(cell_coord(x.x, 0) +
                        n_[0] * (cell_coord(x.y, 1) + std::size_t(n_[1]) * cell_coord(x.z, 2)));
    }
  });

  // 2. the tangential springs of the old list as compact records (owner, entry, ξ), old numbering:
  //    only the entries with a history (the touching pairs, a third of the entries in a dense
  //    bed), so that the list itself can be rebuilt in place. One pass: each block of owners
  //    appends to its own buffer (kept between rebuilds).
  const bool old_list = list.offset.size() == N + 1 && N > 0;
  saved_.resize(old_list ? (N + kOwnersPerBlock - 1) / kOwnersPerBlock : 0);
  if (old_list) {
    // a particle entry whose byte is 0 has no spring: its history is not read (two thirds of
    // them). (The kernel keeps the bytes of particle entries only; walls and spheres are read.)
    const std::uint8_t* const known =
        spring_set && spring_set_valid && spring_set->size() == list.history.size()
            ? spring_set->data()
            : nullptr;
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, saved_.size(), 1), [&](const auto& r) {
      std::uint32_t set[64];  // a run of particle entries whose byte is 1
      for (std::size_t blk = r.begin(); blk < r.end(); ++blk) {
        std::vector<SavedSpring>& out = saved_[blk];
        out.clear();
        auto keep = [&](std::uint32_t i, std::uint32_t m) {
          const F3 h = list.history[m];
          if (h.x != 0.f || h.y != 0.f || h.z != 0.f)
            out.push_back(SavedSpring{i, list.other[m], h});
        };
        for (std::size_t i = blk * kOwnersPerBlock; i < std::min(N, (blk + 1) * kOwnersPerBlock);
             ++i) {
          const std::uint32_t o0 = list.offset[i], o1 = list.offset[i + 1];
          std::uint32_t pe = o1;  // the particle entries come first, then walls and spheres
          while (pe > o0 && !is_particle(list.other[pe - 1])) --pe;
          if (!known)
            for (std::uint32_t m = o0; m < pe; ++m) keep(std::uint32_t(i), m);
          else  // the set bytes' entries gathered without a branch, then their histories
            for (std::uint32_t m0 = o0; m0 < pe; m0 += 64) {
              const std::uint32_t m1 = std::min(pe, m0 + 64);
              int ns = 0;
              for (std::uint32_t m = m0; m < m1; ++m) set[ns] = m, ns += known[m] != 0;
              for (int q = 0; q < ns; ++q) keep(std::uint32_t(i), set[q]);
            }
          for (std::uint32_t m = pe; m < o1; ++m) keep(std::uint32_t(i), m);
        }
      }
    });
  }

  // 3. counting sort by cell; perm: new i ← old perm[i]
  cell_start_.assign(ncell + 1, 0);
  for (std::size_t i = 0; i < N; ++i) ++cell_start_[cell_of_[i] + 1];
  std::partial_sum(cell_start_.begin(), cell_start_.end(), cell_start_.begin());
  std::vector<std::uint32_t>& perm = perm_;
  perm.resize(N);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (std::size_t i = 0; i < N; ++i) perm[fill[cell_of_[i]]++] = std::uint32_t(i);
  }
  if (v3_scratch) permute_scratch_.v3.swap(*v3_scratch);
  p.permute(perm, permute_scratch_);
  if (v3_scratch) permute_scratch_.v3.swap(*v3_scratch);  // back to the caller, contents spent

  // 4. spheres register in the cells their bounding box covers
  sphere_start_.assign(ncell + 1, 0);
  sphere_ids_.clear();
  {
    std::vector<std::pair<std::uint32_t, std::uint32_t>> marks;  // (cell, sphere)
    for (std::size_t s = 0; s < spheres.size(); ++s) {
      const double reach = spheres[s].radius + r_max_ + skin_;
      std::array<int, 3> lo{}, hi{};
      for (int d = 0; d < 3; ++d) {
        const double a = spheres[s].position[d] - reach, b = spheres[s].position[d] + reach;
        if (domain_.periodic[d]) {
          lo[d] = int(std::floor(a / h_[d]));
          hi[d] = int(std::floor(b / h_[d]));
          if (hi[d] - lo[d] + 1 >= n_[d]) lo[d] = 0, hi[d] = n_[d] - 1;
        } else {
          lo[d] = cell_coord(a, d);
          hi[d] = cell_coord(b, d);
        }
      }
      for (int k = lo[2]; k <= hi[2]; ++k)
        for (int j = lo[1]; j <= hi[1]; ++j)
          for (int i = lo[0]; i <= hi[0]; ++i) {
            const int ii = (i % n_[0] + n_[0]) % n_[0], jj = (j % n_[1] + n_[1]) % n_[1],
                      kk = (k % n_[2] + n_[2]) % n_[2];
            marks.emplace_back(std::uint32_t(ii + n_[0] * (jj + std::size_t(n_[1]) * kk)),
                               std::uint32_t(s));
          }
    }
    for (const auto& m : marks) ++sphere_start_[m.first + 1];
    std::partial_sum(sphere_start_.begin(), sphere_start_.end(), sphere_start_.begin());
    sphere_ids_.resize(marks.size());
    std::vector<std::uint32_t> fill;
    if (!marks.empty()) {
      fill.assign(sphere_start_.begin(), sphere_start_.end() - 1);
      for (const auto& m : marks) sphere_ids_[fill[m.first]++] = m.second;
    }
  }

  // 5. the forward cells of cell c (the half stencil, wrapped where periodic), once per cell;
  //    then the candidates of particle i in cell c (i's own pairs only), calling f(entry)
  auto forward_cells = [&](std::size_t c, std::array<std::uint32_t, 13>& out) {
    const int ci = int(c % n_[0]), cj = int((c / n_[0]) % n_[1]), ck = int(c / nxy);
    int nf = 0;
    for (const Offset& o : kForward) {
      const int q[3] = {ci + o.dx, cj + o.dy, ck + o.dz};
      bool skip = false;
      int w[3];
      for (int d = 0; d < 3; ++d) {
        w[d] = q[d];
        if (q[d] < 0 || q[d] >= n_[d]) {
          if (!domain_.periodic[d]) {
            skip = true;
            break;
          }
          w[d] = (q[d] + n_[d]) % n_[d];
        }
      }
      if (!skip)
        out[nf++] = std::uint32_t(std::size_t(w[0]) +
                                  n_[0] * (std::size_t(w[1]) + std::size_t(n_[1]) * w[2]));
    }
    return nf;
  };
  // The particles of cell c and its forward cells as runs of consecutive indices, in the
  // stencil's order: cells next to each other in the sort (x-neighbours in a row, unless
  // wrapped) form one run, so a particle visits 5 runs instead of 14 cells in the interior of
  // a non-periodic box (a loop ended per run, not per cell: the same candidates in the same
  // order). Run 0 begins with cell c (its particle i starts after itself).
  struct Run {
    std::uint32_t lo, hi;
  };
  auto forward_runs = [&](std::size_t c, const std::array<std::uint32_t, 13>& fc, int nf,
                          std::array<Run, 14>& runs) {
    int nr = 0;
    std::size_t first = c, last = c;
    for (int k = 0; k <= nf; ++k) {
      if (k < nf && fc[k] == last + 1) {
        last = fc[k];
        continue;
      }
      runs[nr++] = Run{cell_start_[first], cell_start_[last + 1]};
      if (k < nf) first = last = fc[k];
    }
    return nr;
  };
  // A cell with all 13 forward cells inside the grid: its 5 runs from fixed offsets (what
  // forward_runs makes of them: the cell and x + 1, then the rows (y + 1, z), (y − 1, z + 1),
  // (y, z + 1), (y + 1, z + 1) from x − 1 to x + 1; where a grid 3 cells wide would merge two,
  // they stay two runs, the same candidates in the same order), without the bounds tests.
  auto interior_runs = [&](std::size_t c, std::array<Run, 14>& runs) {
    const int ci = int(c % n_[0]), cj = int((c / n_[0]) % n_[1]), ck = int(c / nxy);
    if (ci < 1 || ci + 1 >= n_[0] || cj < 1 || cj + 1 >= n_[1] || ck + 1 >= n_[2]) return false;
    const std::size_t nx = std::size_t(n_[0]);
    const std::size_t row[4] = {c + nx, c - nx + nxy, c + nxy, c + nx + nxy};
    runs[0] = Run{cell_start_[c], cell_start_[c + 2]};
    for (int q = 0; q < 4; ++q) runs[q + 1] = Run{cell_start_[row[q] - 1], cell_start_[row[q] + 2]};
    return true;
  };
  // candidates of particle i written to out[n...] without a branch per candidate (out holds
  // room for every candidate of the cells visited); returns the new n. Particle pairs test
  // |x_i − x_j| < r_i + r_j + skin, plain differences unless a direction is periodic, one
  // cut-off when every radius is the same.
  auto visit = [&]<bool Periodic, bool Uniform>(std::size_t i, std::size_t c,
                                                const std::array<Run, 14>& runs, int nr,
                                                std::uint32_t* out, std::size_t n) {
    const V3 xi = p.position[i];
    const double ri = p.radius[i], cut_u = 2.0 * ri + skin_, cut2_u = cut_u * cut_u;
    const V3* const x = p.position.data();
    const double* const rad = p.radius.data();
    auto test_run = [&](std::size_t j0, std::size_t j1) {
#ifdef FICTIO_SEARCH_AVX512
      if constexpr (!Periodic && Uniform) return test_run_avx512(x, xi, cut2_u, j0, j1, out, n);
#endif
      for (std::size_t j = j0; j < j1; ++j) {
        const V3 d = Periodic ? domain_.separation(xi, x[j]) : xi - x[j];
        double cut2 = cut2_u;
        if constexpr (!Uniform) {
          const double cut = ri + rad[j] + skin_;
          cut2 = cut * cut;
        }
        out[n] = std::uint32_t(j);
        n += norm2(d) < cut2;
      }
    };
    test_run(i + 1, runs[0].hi);
    for (int k = 1; k < nr; ++k) test_run(runs[k].lo, runs[k].hi);
    for (std::uint32_t k = sphere_start_[c]; k < sphere_start_[c + 1]; ++k) {
      const SphereBody& s = spheres[sphere_ids_[k]];
      const double cut = ri + s.radius + skin_;
      if (norm2(domain_.separation(xi, s.position)) < cut * cut)
        out[n++] = kSphereTag + sphere_ids_[k];
    }
    for (int wl = 0; wl < kWalls; ++wl)
      if (domain_.walls[wl] && wall_distance(xi, box, wl) < ri + skin_)
        out[n++] = kWallTag + std::uint32_t(wl);
    return n;
  };
  bool uniform = true;
  for (std::size_t i = 1; i < N && uniform; ++i) uniform = p.radius[i] == p.radius[0];
  const bool periodic = domain_.any_periodic();

  // 6. one pass over the candidates, straight into the list: each block of cells writes its
  //    particles' entries into its own region of `other`, sized from the block's count at the
  //    last rebuild, 1/16 and 16 more (at the first, or after configure(), a pass that only
  //    counts); a block that outgrows its region writes the rest of its entries into its own
  //    spill buffer (kept empty otherwise). A scan; then each region's entries move to their
  //    place. The list's storage is reused, as fresh allocations of the ~35 MB of a
  //    333,775-particle list cost more in page faults (~100 ms in a VM) than building it.
  //    (Counting first and filling after tested every candidate twice; buffers per block that
  //    were copied into the list held ~12 MB more.)
  NeighbourList& fresh = list;
  fresh.offset.assign(N + 1, 0);
  const std::size_t blocks = (ncell + kCellsPerBlock - 1) / kCellsPerBlock;
  auto candidates = [&](std::size_t i, std::size_t c, const std::array<Run, 14>& runs, int nr,
                        std::uint32_t* out, std::size_t n) {
    if (periodic)
      return uniform ? visit.template operator()<true, true>(i, c, runs, nr, out, n)
                     : visit.template operator()<true, false>(i, c, runs, nr, out, n);
    return uniform ? visit.template operator()<false, true>(i, c, runs, nr, out, n)
                   : visit.template operator()<false, false>(i, c, runs, nr, out, n);
  };
  // calls f(i, c, runs, nr, most) for each particle i of block b, in order (most: room for
  // every candidate of a particle of cell c, and 8 to spare for the vector test's stores)
  auto each_particle = [&](std::size_t b, auto&& f) {
    std::array<std::uint32_t, 13> fc;
    std::array<Run, 14> runs;
    for (std::size_t c = b * kCellsPerBlock; c < std::min(ncell, (b + 1) * kCellsPerBlock); ++c) {
      if (cell_start_[c] == cell_start_[c + 1]) continue;
      const int nr = interior_runs(c, runs) ? 5 : forward_runs(c, fc, forward_cells(c, fc), runs);
      std::size_t most = kWalls + (sphere_start_[c + 1] - sphere_start_[c]) + 8;
      for (int k = 0; k < nr; ++k) most += runs[k].hi - runs[k].lo;
      for (std::size_t i = cell_start_[c]; i < cell_start_[c + 1]; ++i) f(i, c, runs, nr, most);
    }
  };
  block_moves_ = BlockMoves{};
  if (block_used_.size() != blocks) {  // no counts to size the regions from: count
    block_moves_.counted = true;
    block_used_.assign(blocks, 0);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
      std::vector<std::uint32_t> scratch;
      for (std::size_t b = r.begin(); b < r.end(); ++b)
        each_particle(
            b, [&](std::size_t i, std::size_t c, const auto& runs, int nr, std::size_t most) {
              if (scratch.size() < most) scratch.resize(most);
              block_used_[b] += candidates(i, c, runs, nr, scratch.data(), 0);
            });
    });
  }
  std::vector<std::size_t>& region = block_region_;  // block b's region: [region[b], region[b+1])
  region.resize(blocks + 1);
  region[0] = 0;
  for (std::size_t b = 0; b < blocks; ++b)
    region[b + 1] = region[b] + block_used_[b] + block_used_[b] / 16 + 16;
  reserve_with_headroom(fresh.other, region[blocks]);
  fresh.other.resize(region[blocks]);
  block_spill_.resize(blocks);
  block_in_region_.resize(blocks);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, blocks, 1), [&](const auto& r) {
    std::vector<std::uint32_t> scratch;  // a particle's entries near its region's end
    for (std::size_t b = r.begin(); b < r.end(); ++b) {
      std::uint32_t* const out = fresh.other.data() + region[b];
      const std::size_t room = region[b + 1] - region[b];
      std::vector<std::uint32_t>& spill = block_spill_[b];
      std::size_t n = 0;  // entries in the region
      bool spilling = false;
      each_particle(
          b, [&](std::size_t i, std::size_t c, const auto& runs, int nr, std::size_t most) {
            if (!spilling && n + most <= room) {  // room for every candidate: written in place
              const std::size_t n0 = n;
              n = candidates(i, c, runs, nr, out, n);
              fresh.offset[i + 1] = std::uint32_t(n - n0);
              return;
            }
            if (scratch.size() < most) scratch.resize(most);
            const std::size_t k = candidates(i, c, runs, nr, scratch.data(), 0);
            spilling = spilling || n + k > room;  // from here on, this block's entries spill
            if (spilling)
              spill.insert(spill.end(), scratch.begin(), scratch.begin() + std::ptrdiff_t(k));
            else
              std::copy(scratch.begin(), scratch.begin() + std::ptrdiff_t(k), out + n), n += k;
            fresh.offset[i + 1] = std::uint32_t(k);
          });
      block_in_region_[b] = n;
      block_used_[b] = n + spill.size();
    }
  });
  std::partial_sum(fresh.offset.begin(), fresh.offset.end(), fresh.offset.begin());
  // each region's entries to their place: those moving left in ascending order, then those
  // moving right in descending order (no move overwrites a region not yet moved: the regions
  // and the places keep the blocks' order, and each region's entries fit both its region and
  // its place); then the spills behind them
  if (fresh.offset[N] > fresh.other.size()) {  // (spills beyond the regions: not doubled)
    reserve_with_headroom(fresh.other, fresh.offset[N]);
    fresh.other.resize(fresh.offset[N]);
  }
  std::uint32_t* const entries = fresh.other.data();
  auto place = [&](std::size_t b) {
    return std::size_t(fresh.offset[cell_start_[std::min(ncell, b * kCellsPerBlock)]]);
  };
  auto move = [&](std::size_t b) {
    std::memmove(entries + place(b), entries + region[b],
                 block_in_region_[b] * sizeof(std::uint32_t));
  };
  bool right_before = false;  // a region before this one moves right
  for (std::size_t b = 0; b < blocks; ++b) {
    if (place(b) > region[b]) {
      right_before = true;
      continue;
    }
    move(b);
    block_moves_.left_behind_right +=
        right_before && place(b) < region[b] && block_in_region_[b] > 0;
  }
  for (std::size_t b = blocks; b-- > 0;)
    if (place(b) > region[b]) move(b), block_moves_.moved_right += block_in_region_[b] > 0;
  for (std::size_t b = 0; b < blocks; ++b) {
    std::vector<std::uint32_t>& spill = block_spill_[b];
    if (spill.empty()) continue;
    ++block_moves_.spilled;
    std::copy(spill.begin(), spill.end(), entries + place(b) + block_in_region_[b]);
    std::vector<std::uint32_t>().swap(spill);  // (rare: the next regions are sized for it)
  }
  fresh.other.resize(fresh.offset[N]);
  reserve_with_headroom(fresh.history, fresh.offset[N]);
  fresh.history.assign(fresh.offset[N], F3{});
  fresh.layer_start.resize(n_[2] + 1);
  for (int k = 0; k <= n_[2]; ++k) fresh.layer_start[k] = cell_start_[std::size_t(k) * nxy];
  fresh.rows_per_layer = n_[1];
  fresh.row_start.resize(std::size_t(n_[1]) * n_[2] + 1);
  for (std::size_t r = 0; r < fresh.row_start.size(); ++r)
    fresh.row_start[r] = cell_start_[r * n_[0]];

  // 7. the saved springs back into the new list, each to its pair under either owner
  //    (ξ_ji = −ξ_ij); a pair sits in a list once, so no two records write the same entry.
  //    Each one written marks its entry's byte (a saved ξ has a component ≠ ±0); the rest 0.
  std::uint8_t* marks = nullptr;
  if (spring_set) {
    spring_set->assign(fresh.history.size(), 0);
    marks = spring_set->data();
  }
  std::size_t saved = 0;
  for (const auto& blk : saved_) saved += blk.size();
  if (saved > 0) {
    std::vector<std::uint32_t>& new_of = new_of_;  // old index → new index
    new_of.resize(N);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, N, 4096), [&](const auto& r) {
      for (std::size_t i = r.begin(); i < r.end(); ++i) new_of[perm[i]] = std::uint32_t(i);
    });
    auto find = [&](std::uint32_t owner, std::uint32_t entry) -> F3* {
      for (std::uint32_t k = list.offset[owner]; k < list.offset[owner + 1]; ++k)
        if (list.other[k] == entry) return &list.history[k];
      return nullptr;
    };
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, saved_.size(), 1), [&](const auto& r) {
      for (std::size_t blk = r.begin(); blk < r.end(); ++blk)
        for (const SavedSpring& sp : saved_[blk]) {
          const std::uint32_t ni = new_of[sp.owner];
          const std::uint32_t key = is_particle(sp.entry) ? new_of[sp.entry] : sp.entry;
          F3* at = find(ni, key);
          if (at)
            *at = sp.xi;
          else if (is_particle(sp.entry))
            if ((at = find(key, ni))) *at = F3{-sp.xi.x, -sp.xi.y, -sp.xi.z};
          if (at && marks) marks[at - list.history.data()] = 1;
        }
    });
  }
}

namespace {
using Pairs = std::vector<std::pair<std::uint64_t, std::uint64_t>>;
bool close(const Domain& dm, const V3& a, double ra, const V3& b, double rb, double gap) {
  const double cut = ra + rb + gap;
  return norm2(dm.separation(a, b)) < cut * cut;
}
bool wall_close(const Domain& dm, const V3& x, double r, int w, double gap) {
  return dm.walls[w] && !dm.periodic[w / 2] && wall_distance(x, dm.box, w) < r + gap;
}
}  // namespace

Pairs brute_force_pairs(const ParticleStore& p, const std::vector<SphereBody>& spheres,
                        const Domain& dm, double gap) {
  Pairs out;
  for (std::size_t i = 0; i < p.size(); ++i) {
    for (std::size_t j = i + 1; j < p.size(); ++j)
      if (close(dm, p.position[i], p.radius[i], p.position[j], p.radius[j], gap))
        out.emplace_back(std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j]));
    for (std::size_t s = 0; s < spheres.size(); ++s)
      if (close(dm, p.position[i], p.radius[i], spheres[s].position, spheres[s].radius, gap))
        out.emplace_back(p.id[i], kSphereTag + s);
    for (int w = 0; w < kWalls; ++w)
      if (wall_close(dm, p.position[i], p.radius[i], w, gap))
        out.emplace_back(p.id[i], kWallTag + w);
  }
  std::sort(out.begin(), out.end());
  return out;
}

Pairs list_pairs(const ParticleStore& p, const std::vector<SphereBody>& spheres, const Domain& dm,
                 const NeighbourList& list, double gap) {
  Pairs out;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      const std::uint32_t e = list.other[k];
      if (is_particle(e)) {
        if (close(dm, p.position[i], p.radius[i], p.position[e], p.radius[e], gap))
          out.emplace_back(std::min(p.id[i], p.id[e]), std::max(p.id[i], p.id[e]));
      } else if (is_wall(e)) {
        if (wall_close(dm, p.position[i], p.radius[i], int(e - kWallTag), gap))
          out.emplace_back(p.id[i], e);
      } else {
        const SphereBody& s = spheres[e - kSphereTag];
        if (close(dm, p.position[i], p.radius[i], s.position, s.radius, gap))
          out.emplace_back(p.id[i], e);
      }
    }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace fictio::dem
