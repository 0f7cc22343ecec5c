// A plan's stages turned into a tbb::flow::graph, in this one place: one continue_node per
// stage, an edge for each `after`, the stages without one fed from a start node. With
// Schedule::Serial the same stages run one after another in the plan's order (which respects
// every edge): the same data dependencies, so the same results, bit for bit.
#pragma once
#include <tbb/flow_graph.h>

#include <chrono>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/step/plan.hpp"

namespace fictio {

enum class Schedule { Serial, Graph };

// Each stage's start and end, per step, for Chrome's trace-event JSON (opens in Perfetto).
class Trace {
 public:
  Trace();
  void record(const std::string& stage, long step, std::chrono::steady_clock::time_point t0,
              std::chrono::steady_clock::time_point t1);
  std::string json() const;
  std::size_t size() const;

 private:
  struct Event {
    std::string stage;
    long step;
    int thread;
    double start_us, end_us;
  };
  mutable std::mutex mutex_;
  std::chrono::steady_clock::time_point origin_;
  std::vector<Event> events_;
};

class StepGraph {
 public:
  struct Body {
    std::string id;
    std::function<void()> run;
  };
  // Every stage needs a body and every body a stage (a mismatch is a bug: std::logic_error).
  StepGraph(const std::vector<Stage>& stages, std::vector<Body> bodies, Schedule schedule,
            Trace* trace = nullptr);
  StepGraph(const StepGraph&) = delete;
  StepGraph& operator=(const StepGraph&) = delete;

  void run(long step);  // every stage once
  // wall seconds per stage id, summed over the runs, in plan order
  const std::vector<std::pair<std::string, double>>& seconds() const { return seconds_; }

 private:
  using Node = tbb::flow::continue_node<tbb::flow::continue_msg>;
  void timed(std::size_t slot);
  std::vector<Body> bodies_;  // in plan order
  std::vector<std::pair<std::string, double>> seconds_;
  Schedule schedule_;
  Trace* trace_;
  long step_ = 0;
  tbb::flow::graph graph_;
  tbb::flow::broadcast_node<tbb::flow::continue_msg> start_{graph_};
  std::vector<std::unique_ptr<Node>> nodes_;
};

// Adds the seconds of `more` to `into`, id by id (new ids appended).
void add_seconds(std::vector<std::pair<std::string, double>>& into,
                 const std::vector<std::pair<std::string, double>>& more);

}  // namespace fictio
