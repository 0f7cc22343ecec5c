// The blocks' graph of a shallow bed's contact-force pass (core/dem/block_graph.hpp): its edges
// against the rows and layers each block writes, counted out cell row by cell row, and its runner
// on 1, 2 and 4 threads (every block once, each after the blocks it must follow).
#include <doctest/doctest.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <chrono>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/dem/block_lanes.hpp"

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
  // the blocks phase by phase, as the solver lists the non-empty ones: in each phase by layers,
  // or (halves) the lower half of the strips first; `dropped` ones left out (empty blocks)
  void blocks(std::vector<int>& out, std::vector<int>& phases, bool halves = false,
              bool (*dropped)(int) = nullptr) const {
    for (int p = 0; p < 6; ++p)
      for (int h = 0; h < 2; ++h)
        for (int blk = 0; blk < layers * strips; ++blk)
          if (phase(blk) == p && (halves ? 2 * (blk % strips) / strips : 0) == h &&
              !(dropped && dropped(blk)))
            out.push_back(blk), phases.push_back(p);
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
    {2, 20, 4, true, true},     // two layers and a wrap: one neighbour on both sides
    {4, 20, 4, true, false},    // z wraps an even count
    {6, 3, 1, false, false},    // fewer than 4 rows: whole layers
};

// The graph of `blocks`: edges forward in phase only, each once, the predecessors counted, an
// edge for every two blocks that write a cell row in common (of different phases: the
// colouring), each phase's list in contiguous shares, one per lane, within one of each other.
void check_graph(const Layout& lo, const std::vector<int>& blocks, const std::vector<int>& phases) {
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
  std::vector<int> lane_of(g.size(), -1);
  for (std::size_t ln = 0; ln < g.lane_nodes.size(); ++ln)
    for (std::uint32_t q : g.lane_nodes[ln]) {
      CHECK(lane_of[q] == -1);  // one lane each
      lane_of[q] = int(ln);
    }
  for (std::size_t a = 0; a < g.size();) {
    std::size_t b = a;
    std::vector<int> count(3, 0);
    while (b < g.size() && phases[b] == phases[a]) {
      REQUIRE(lane_of[b] >= 0);
      if (b > a) CHECK(lane_of[b] >= lane_of[b - 1]);
      ++count[std::size_t(lane_of[b++])];
    }
    const auto [lo_c, hi_c] = std::minmax_element(count.begin(), count.end());
    CHECK(*hi_c - *lo_c <= 1);
    a = b;
  }
}
}  // namespace

TEST_SUITE("dem_block_graph") {
  TEST_CASE("the block graph orders every two blocks that write a cell row in common") {
    for (const Layout& lo : kLayouts) {
      CAPTURE(lo.layers);
      CAPTURE(lo.ny);
      CAPTURE(lo.strips);
      std::vector<int> blocks, phases;
      lo.blocks(blocks, phases);
      check_graph(lo, blocks, phases);
    }
  }

  TEST_CASE("the block graph of a bed with empty blocks, listed by the rows' halves") {
    // the lowest layer and every third block empty (no node), each phase's lower strips first
    const Layout lo = kLayouts[0];
    std::vector<int> blocks, phases;
    lo.blocks(blocks, phases, true, [](int blk) { return blk < 8 || blk % 3 == 0; });
    REQUIRE(blocks.size() < std::size_t(lo.layers * lo.strips) * 2 / 3);
    check_graph(lo, blocks, phases);
  }

  TEST_CASE("the block graph's runner: every block once, after the blocks it follows") {
    for (const Layout& lo : {kLayouts[0], kLayouts[2]}) {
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

  TEST_CASE(
      "the block graph's runner: a block that throws stops the pass, and its error comes out") {
    const Layout lo = kLayouts[0];
    std::vector<int> blocks, phases;
    lo.blocks(blocks, phases);
    const BlockGraph g =
        make_block_graph(blocks, phases, lo.layers, lo.strips, lo.wrap_z, lo.wrap_y, 2);
    tbb::task_arena arena(2);
    std::atomic<int> ran{0};
    arena.execute([&] {
      CHECK_THROWS_AS(run_block_graph(g,
                                      [&](std::size_t q) {
                                        ran.fetch_add(1);
                                        if (q == g.size() / 2) throw std::runtime_error("block");
                                      }),
                      std::runtime_error);
    });
    CHECK(ran.load() < int(g.size()));  // its successors never ran
  }
}
