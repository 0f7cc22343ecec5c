#include "core/dem/dem_graph.hpp"

namespace fictio::dem {

DemNodes make_dem_nodes(tbb::flow::graph& g, DemSolver& s) {
  using tbb::flow::continue_msg;
  using Node = DemNodes::Node;
  DemNodes n;
  n.integrate_first = std::make_unique<Node>(g, [&s](const continue_msg&) { s.kick_drift(); });
  n.contact_search = std::make_unique<Node>(g, [&s](const continue_msg&) { s.search(); });
  n.contact_forces = std::make_unique<Node>(g, [&s](const continue_msg&) { s.contact_forces(); });
  n.integrate_last = std::make_unique<Node>(g, [&s](const continue_msg&) { s.kick(); });
  tbb::flow::make_edge(*n.integrate_first, *n.contact_search);
  tbb::flow::make_edge(*n.contact_search, *n.contact_forces);
  tbb::flow::make_edge(*n.contact_forces, *n.integrate_last);
  return n;
}

}  // namespace fictio::dem
