// Runs a BlockGraph (block_graph.hpp) in lanes, one per thread: each lane runs its first ready
// node (its share of the bed, so that its particles stay in one core's caches); a lane with none
// ready takes the first ready node of the list instead of waiting at the end of a phase, and
// waits only while no node is ready, that is, while other threads run theirs.
#pragma once
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <atomic>
#include <cstdint>
#include <exception>
#include <memory>
#include <thread>

#include "core/dem/block_graph.hpp"

namespace fictio::dem::detail {

// Runs body(node) for every node of g once, each after its predecessors. body must not wait on
// TBB work: a thread waiting there could take another lane, which might wait on this very block
// (tbb::this_task_arena::isolate per block would allow it, but cost 2-4 % at 50,000 particles).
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
  // a body that throws stops every lane (its successors would never be ready); rethrown below
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  auto run = [&](std::size_t q) {
    try {
      body(q);
    } catch (...) {
      if (!failed.exchange(true)) error = std::current_exception();
    }
    for (std::uint32_t s = g.succ_at[q]; s < g.succ_at[q + 1]; ++s)
      left[g.succ[s]].fetch_sub(1, std::memory_order_acq_rel);
  };
  // (a lane that starts late, or never, leaves its blocks to the others)
  tbb::parallel_for(
      tbb::blocked_range<int>(0, g.lanes, 1),
      [&](const tbb::blocked_range<int>& r) {
        for (int ln = r.begin(); ln < r.end(); ++ln) {
          const std::vector<std::uint32_t>& mine = g.lane_nodes[std::size_t(ln)];
          std::size_t first = 0;  // the lane's first node not taken yet
          int idle = 0;
          while (unclaimed.load(std::memory_order_relaxed) > 0 && !failed.load()) {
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
  if (error) std::rethrow_exception(error);
}

}  // namespace fictio::dem::detail
