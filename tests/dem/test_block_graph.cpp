// The blocks' graph of a shallow bed's contact-force pass (core/dem/block_graph.hpp): its edges
// against the rows and layers each block writes, counted out cell row by cell row, and its runner
// on 1, 2 and 4 threads (every block once, each after the blocks it must follow).
#include <doctest/doctest.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <set>
#include <thread>
#include <vector>

#include "core/dem/block_graph.hpp"

using namespace fictio::dem::detail;

namespace {
// A bed of layers × ny cell rows in strips, the blocks' phases as DemSolver::contact_forces
// gives them: the layer's parity (the last layer apart where z wraps an odd count), then the
// strip's.
struct Layout {
  int layers, ny, strips;
  bool wrap_z, wrap_y;

  int strip_row(int m) const { return int((long(ny) * m) / strips); }
  int phase(int blk) const {
    const int k = blk / strips, m = blk % strips;
    const bool odd = wrap_z && layers > 1 && layers % 2 == 1;
    return 2 * (odd && k == layers - 1 ? 2 : k % 2) + (strips >= 2 ? m % 2 : 0);
  }
  // the cell rows (layer · ny + row) block (k, m) writes: layers k, k + 1, rows y0 − 1 … y1
  std::set<long> writes(int blk) const {
    const int k = blk / strips, m = blk % strips;
    std::set<long> rows;
    for (int L = k; L <= k + 1; ++L)
      for (int y = strips == 1 ? 0 : strip_row(m) - 1;
           y <= (strips == 1 ? ny - 1 : strip_row(m + 1)); ++y) {
        int l = L, r = y;
        if (wrap_z) l = (l + layers) % layers;
        if (wrap_y) r = (r + ny) % ny;
        if (l >= 0 && l < layers && r >= 0 && r < ny) rows.insert(long(l) * ny + r);
      }
    return rows;
  }
  // every block, phase by phase (the solver lists the non-empty ones in this order)
  void blocks(std::vector<int>& out, std::vector<int>& phases) const {
    for (int p = 0; p < 6; ++p)
      for (int blk = 0; blk < layers * strips; ++blk)
        if (phase(blk) == p) out.push_back(blk), phases.push_back(p);
  }
};

bool share(const std::set<long>& a, const std::set<long>& b) {
  for (long r : a)
    if (b.count(r)) return true;
  return false;
}

const Layout kLayouts[] = {
    {7, 43, 8, false, false},   // the 50,000 bed
    {25, 22, 4, false, false},  // the quick scene
    {5, 10, 2, true, true},     // z wraps an odd count, y an even one
    {2, 12, 4, true, true},     // two layers and a wrap: one neighbour on both sides
    {6, 3, 1, false, false},    // fewer than 4 rows: whole layers
};
}  // namespace

TEST_SUITE("dem_block_graph") {
  TEST_CASE("the block graph orders every two blocks that write a cell row in common") {
    for (const Layout& lo : kLayouts) {
      CAPTURE(lo.layers);
      CAPTURE(lo.ny);
      CAPTURE(lo.strips);
      std::vector<int> blocks, phases;
      lo.blocks(blocks, phases);
      const BlockGraph g =
          make_block_graph(blocks, phases, lo.layers, lo.strips, lo.wrap_z, lo.wrap_y, 3);
      REQUIRE(g.size() == blocks.size());
      std::set<std::pair<std::size_t, std::size_t>> edges;
      for (std::size_t a = 0; a < g.size(); ++a)
        for (std::uint32_t s = g.succ_at[a]; s < g.succ_at[a + 1]; ++s) {
          CHECK(phases[g.succ[s]] > phases[a]);        // forward only: no cycle
          CHECK(edges.insert({a, g.succ[s]}).second);  // no edge twice
        }
      std::vector<std::uint32_t> preds(g.size(), 0);
      for (const auto& e : edges) ++preds[e.second];
      CHECK(preds == g.preds);
      for (std::size_t a = 0; a < g.size(); ++a)
        for (std::size_t b = a + 1; b < g.size(); ++b) {
          if (!share(lo.writes(blocks[a]), lo.writes(blocks[b]))) continue;
          CAPTURE(blocks[a]);
          CAPTURE(blocks[b]);
          CHECK(phases[a] != phases[b]);  // the phases' colouring
          CHECK(edges.count({a, b}) == 1);
        }
      // each phase's list in contiguous shares, one per lane, of sizes within one of another
      for (std::size_t a = 0; a < g.size();) {
        std::size_t b = a;
        std::vector<int> count(3, 0);
        while (b < g.size() && phases[b] == phases[a]) {
          if (b > a) CHECK(g.lane[b] >= g.lane[b - 1]);
          ++count[std::size_t(g.lane[b++])];
        }
        const auto [lo_c, hi_c] = std::minmax_element(count.begin(), count.end());
        CHECK(*hi_c - *lo_c <= 1);
        a = b;
      }
    }
  }

  TEST_CASE("the block graph's runner: every block once, after the blocks it follows") {
    const Layout lo = kLayouts[0];
    std::vector<int> blocks, phases;
    lo.blocks(blocks, phases);
    for (int lanes : {2, 4})
      for (int threads : {1, 2, 4}) {
        CAPTURE(lanes);
        CAPTURE(threads);
        const BlockGraph g =
            make_block_graph(blocks, phases, lo.layers, lo.strips, lo.wrap_z, lo.wrap_y, lanes);
        std::vector<std::vector<std::uint32_t>> before(g.size());
        for (std::size_t a = 0; a < g.size(); ++a)
          for (std::uint32_t s = g.succ_at[a]; s < g.succ_at[a + 1]; ++s)
            before[g.succ[s]].push_back(std::uint32_t(a));
        std::vector<std::atomic<int>> runs(g.size());
        std::atomic<int> early{0};
        tbb::task_arena arena(threads);
        for (int pass = 0; pass < 20; ++pass) {
          for (auto& r : runs) r.store(0);
          arena.execute([&] {
            run_block_graph(g, [&](std::size_t q) {
              for (std::uint32_t p : before[q])
                if (runs[p].load() == 0) early.fetch_add(1);
              if (q % 7 == 0) std::this_thread::sleep_for(std::chrono::microseconds(50));
              runs[q].fetch_add(1);
            });
          });
          for (std::size_t q = 0; q < g.size(); ++q) CHECK(runs[q].load() == 1);
        }
        CHECK(early.load() == 0);
      }
  }
}
