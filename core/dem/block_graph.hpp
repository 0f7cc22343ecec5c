// The blocks of a shallow bed's contact-force pass as a graph, run in lanes by block_lanes.hpp
// (internal to the DEM solver; docs/dem-engine.md "Parallelism without data races").
//
// Block (k, m) is z-layer k × strip of rows m; it writes layers k, k + 1 and the rows of strips
// m − 1 … m + 1, so two blocks share a particle only when their layers and their strips are at
// most one apart (across the box where it wraps). The blocks come phase by phase (no two of a
// phase share a particle); a block runs once the blocks of earlier phases that share particles
// with it are done, so every particle's sums come in the order of the phases, whatever thread
// runs what: the same bits at any thread count.
//
// Each lane (one per thread) owns a contiguous share of every phase's list (block_lanes.hpp).
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

namespace fictio::dem::detail {

struct BlockGraph {
  int lanes = 1;
  std::vector<int> block;              // per node: its block, k · strips + m
  std::vector<std::uint32_t> preds;    // per node: how many nodes must run before it
  std::vector<std::uint32_t> succ_at;  // per node: its successors succ[succ_at[n], succ_at[n+1])
  std::vector<std::uint32_t> succ;
  // per lane: the nodes it runs unless another lane helps, in order
  std::vector<std::vector<std::uint32_t>> lane_nodes;

  std::size_t size() const { return block.size(); }
};

// The graph of `blocks` (each phase's blocks in turn, phase[i] the phase of blocks[i], never
// decreasing; layers × strips blocks in all): an edge from each block to every block of a later
// phase that shares particles with it; each phase's list cut into `lanes` contiguous shares.
inline BlockGraph make_block_graph(const std::vector<int>& blocks, const std::vector<int>& phase,
                                   int layers, int strips, bool wrap_z, bool wrap_y, int lanes) {
  BlockGraph g;
  g.lanes = std::max(lanes, 1);
  const std::size_t n = blocks.size();
  g.block = blocks;
  g.lane_nodes.assign(std::size_t(g.lanes), {});
  for (std::size_t a = 0; a < n;) {  // per phase: its shares, in order
    std::size_t b = a;
    while (b < n && phase[b] == phase[a]) ++b;
    for (std::size_t q = a; q < b; ++q)
      g.lane_nodes[(q - a) * std::size_t(g.lanes) / (b - a)].push_back(std::uint32_t(q));
    a = b;
  }
  std::vector<int> node_of(std::size_t(layers) * std::size_t(strips), -1);
  for (std::size_t q = 0; q < n; ++q) node_of[std::size_t(blocks[q])] = int(q);
  g.preds.assign(n, 0);
  g.succ_at.assign(n + 1, 0);
  std::vector<std::uint32_t> next;
  for (std::size_t a = 0; a < n; ++a) {
    g.succ_at[a] = std::uint32_t(g.succ.size());
    const int k = blocks[a] / strips, m = blocks[a] % strips;
    next.clear();
    for (int dk = -1; dk <= 1; ++dk)
      for (int dm = -1; dm <= 1; ++dm) {
        int kb = k + dk, mb = m + dm;
        if (wrap_z) kb = (kb + layers) % layers;
        if (wrap_y) mb = (mb + strips) % strips;
        if (kb < 0 || kb >= layers || mb < 0 || mb >= strips) continue;
        const int b = node_of[std::size_t(kb) * std::size_t(strips) + std::size_t(mb)];
        if (b >= 0 && phase[std::size_t(b)] > phase[a]) next.push_back(std::uint32_t(b));
      }
    std::sort(next.begin(), next.end());  // (a 2-layer or 2-strip wrap meets one block twice)
    next.erase(std::unique(next.begin(), next.end()), next.end());
    for (std::uint32_t b : next) g.succ.push_back(b), ++g.preds[b];
  }
  g.succ_at[n] = std::uint32_t(g.succ.size());
  return g;
}

}  // namespace fictio::dem::detail
