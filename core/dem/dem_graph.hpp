// The DEM step as nodes of a tbb::flow::graph, ready to run beside the gas solve:
//
//   [kick + drift] ──► [contact search] ──► [contact forces] ──► [kick]
//
// Each node is a continue_node calling one part of DemSolver::step(); `first` is the node to
// wire behind a predecessor (or to try_put into), `last` the node to wire ahead of successors.
#pragma once
#include <tbb/flow_graph.h>

#include <memory>

#include "core/dem/dem_solver.hpp"

namespace fictio::dem {

struct DemNodes {
  using Node = tbb::flow::continue_node<tbb::flow::continue_msg>;
  std::unique_ptr<Node> integrate_first, contact_search, contact_forces, integrate_last;
  Node& first() { return *integrate_first; }
  Node& last() { return *integrate_last; }
};
// Builds the four nodes on `graph` and the edges between them; the solver must outlive them.
DemNodes make_dem_nodes(tbb::flow::graph& graph, DemSolver& solver);

}  // namespace fictio::dem
