// The blocks of a shallow bed's contact-force pass as a graph, run in lanes (internal to the
// DEM solver; docs/dem-engine.md "Parallelism without data races").
//
// Block (k, m) is z-layer k × strip of rows m; it writes layers k, k + 1 and the rows of strips
// m − 1 … m + 1, so two blocks share a particle only when their layers and their strips are at
// most one apart (across the box where it wraps). The blocks come phase by phase (no two of a
// phase share a particle); a block runs once the blocks of earlier phases that share particles
// with it are done, so every particle's sums come in the order of the phases, whatever thread
// runs what: the same bits at any thread count.
//
// Each lane (one per thread) owns a contiguous share of every phase's list and runs its first
// ready block, so that a thread keeps to its part of the bed and its particles to its core's
// caches; a lane with none ready takes the first ready block of another lane instead of waiting
// at the end of a phase (where the phases' barrier left a thread idle for about half a block),
// and waits only when no block is ready, that is, while another thread runs one.
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <thread>
#include <vector>

namespace fictio::dem::detail {

struct BlockGraph {
  int lanes = 1;
  std::vector<int> block;              // per node: its block, k · strips + m
  std::vector<int> lane;               // per node: the lane that runs it unless another helps
  std::vector<std::uint32_t> preds;    // per node: how many nodes must run before it
  std::vector<std::uint32_t> succ_at;  // per node: its successors succ[succ_at[n], succ_at[n+1])
  std::vector<std::uint32_t> succ;

  std::size_t size() const { return block.size(); }
};

// Whether blocks (ka, ma) and (kb, mb) may write the same particle: layers and strips at most
// one apart, counted around the box along a direction that wraps.
inline bool blocks_share(int ka, int ma, int kb, int mb, int layers, int strips, bool wrap_z,
                         bool wrap_y) {
  auto near = [](int a, int b, int count, bool wrap) {
    int d = std::abs(a - b);
    if (wrap) d = std::min(d, count - d);
    return d <= 1;
  };
  return near(ka, kb, layers, wrap_z) && near(ma, mb, strips, wrap_y);
}

// The graph of `blocks` (each phase's blocks in turn, phase[i] the phase of blocks[i], never
// decreasing; layers × strips blocks in all): an edge from each block to every block of a later
// phase that shares particles with it; each phase's list cut into `lanes` contiguous shares.
inline BlockGraph make_block_graph(const std::vector<int>& blocks, const std::vector<int>& phase,
                                   int layers, int strips, bool wrap_z, bool wrap_y, int lanes) {
  BlockGraph g;
  g.lanes = std::max(lanes, 1);
  const std::size_t n = blocks.size();
  g.block = blocks;
  g.lane.resize(n);
  for (std::size_t a = 0; a < n;) {  // per phase: its shares, in order
    std::size_t b = a;
    while (b < n && phase[b] == phase[a]) ++b;
    for (std::size_t q = a; q < b; ++q) g.lane[q] = int((q - a) * std::size_t(g.lanes) / (b - a));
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

// Runs body(node) for every node of g once, each after its predecessors. body must not wait
// on TBB work (a lane waits only on blocks that run on other threads).
template <class Body>
void run_block_graph(const BlockGraph& g, Body&& body) {
  const std::size_t n = g.size();
  if (g.lanes <= 1) {  // one lane: the phases' order, a topological one
    for (std::size_t q = 0; q < n; ++q) body(q);
    return;
  }
  const std::unique_ptr<std::atomic<std::uint32_t>[]> left(new std::atomic<std::uint32_t>[n]);
  const std::unique_ptr<std::atomic<bool>[]> claimed(new std::atomic<bool>[n]);
  for (std::size_t q = 0; q < n; ++q) {
    left[q].store(g.preds[q], std::memory_order_relaxed);
    claimed[q].store(false, std::memory_order_relaxed);
  }
  std::atomic<std::size_t> unclaimed{n};
  // a node is taken only once ready (acquire: its predecessors' writes are seen)
  auto claim = [&](std::size_t q) {
    if (claimed[q].load(std::memory_order_relaxed) || left[q].load(std::memory_order_acquire) != 0)
      return false;
    bool expected = false;
    if (!claimed[q].compare_exchange_strong(expected, true, std::memory_order_acq_rel))
      return false;
    unclaimed.fetch_sub(1, std::memory_order_relaxed);
    return true;
  };
  auto run = [&](std::size_t q) {
    body(q);
    for (std::uint32_t s = g.succ_at[q]; s < g.succ_at[q + 1]; ++s)
      left[g.succ[s]].fetch_sub(1, std::memory_order_acq_rel);
  };
  std::vector<std::vector<std::uint32_t>> own(std::size_t(g.lanes));
  for (std::size_t q = 0; q < n; ++q) own[std::size_t(g.lane[q])].push_back(std::uint32_t(q));
  // (a lane that starts late, or never, leaves its blocks to the others)
  tbb::parallel_for(
      tbb::blocked_range<int>(0, g.lanes, 1),
      [&](const tbb::blocked_range<int>& r) {
        for (int ln = r.begin(); ln < r.end(); ++ln) {
          const std::vector<std::uint32_t>& mine = own[std::size_t(ln)];
          std::size_t first = 0;  // the lane's first node not taken yet
          int idle = 0;
          while (unclaimed.load(std::memory_order_relaxed) > 0) {
            while (first < mine.size() && claimed[mine[first]].load(std::memory_order_relaxed))
              ++first;
            bool ran = false;  // the lane's first ready node, else any lane's first one
            for (std::size_t k = first; k < mine.size() && !ran; ++k)
              if (claim(mine[k])) run(mine[k]), ran = true;
            for (std::size_t q = 0; q < n && !ran; ++q)
              if (claim(q)) run(q), ran = true;
            if (ran)
              idle = 0;
            else if (++idle > 64)
              std::this_thread::yield();
          }
        }
      },
      tbb::simple_partitioner());
}

}  // namespace fictio::dem::detail
