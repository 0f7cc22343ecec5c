#include "core/step/step_graph.hpp"

#include <tbb/task_arena.h>

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace fictio {

Trace::Trace() : origin_(std::chrono::steady_clock::now()) {}

void Trace::record(const std::string& stage, long step, std::chrono::steady_clock::time_point t0,
                   std::chrono::steady_clock::time_point t1) {
  const auto us = [&](std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::micro>(t - origin_).count();
  };
  const int thread = tbb::this_task_arena::current_thread_index();
  std::lock_guard lock(mutex_);
  events_.push_back({stage, step, thread, us(t0), us(t1)});
}

std::size_t Trace::size() const {
  std::lock_guard lock(mutex_);
  return events_.size();
}

std::string Trace::json() const {
  std::lock_guard lock(mutex_);
  std::ostringstream o;
  o << "{\"displayTimeUnit\": \"ms\", \"traceEvents\": [\n";
  char line[512];
  for (std::size_t e = 0; e < events_.size(); ++e) {
    const Event& v = events_[e];
    std::snprintf(line, sizeof line,
                  "{\"name\": \"%s\", \"cat\": \"stage\", \"ph\": \"X\", \"pid\": 1, \"tid\": %d, "
                  "\"ts\": %.3f, \"dur\": %.3f, \"args\": {\"step\": %ld}}%s\n",
                  v.stage.c_str(), v.thread, v.start_us, v.end_us - v.start_us, v.step,
                  e + 1 < events_.size() ? "," : "");
    o << line;
  }
  o << "]}\n";
  return o.str();
}

StepGraph::StepGraph(const std::vector<Stage>& stages, std::vector<Body> bodies, Schedule schedule,
                     Trace* trace)
    : schedule_(schedule), trace_(trace) {
  // bodies in plan order; each stage has exactly one
  for (const Stage& s : stages) {
    const auto it =
        std::find_if(bodies.begin(), bodies.end(), [&](const Body& b) { return b.id == s.id; });
    if (it == bodies.end()) throw std::logic_error("plan stage '" + s.id + "' has no body");
    bodies_.push_back(std::move(*it));
    bodies.erase(it);
    seconds_.emplace_back(s.id, 0.0);
  }
  if (!bodies.empty())
    throw std::logic_error("body '" + bodies.front().id + "' has no stage in the plan");
  if (schedule_ == Schedule::Serial) return;
  for (std::size_t n = 0; n < stages.size(); ++n)
    nodes_.push_back(
        std::make_unique<Node>(graph_, [this, n](const tbb::flow::continue_msg&) { timed(n); }));
  for (std::size_t n = 0; n < stages.size(); ++n) {
    if (stages[n].after.empty()) tbb::flow::make_edge(start_, *nodes_[n]);
    for (const std::string& a : stages[n].after) {
      const auto it = std::find_if(stages.begin(), stages.begin() + long(n),
                                   [&](const Stage& s) { return s.id == a; });
      if (it == stages.begin() + long(n))
        throw std::logic_error("stage '" + stages[n].id + "' waits for '" + a +
                               "', which is not listed before it");
      tbb::flow::make_edge(*nodes_[std::size_t(it - stages.begin())], *nodes_[n]);
    }
  }
}

void StepGraph::timed(std::size_t slot) {
  const auto t0 = std::chrono::steady_clock::now();
  bodies_[slot].run();
  const auto t1 = std::chrono::steady_clock::now();
  seconds_[slot].second += std::chrono::duration<double>(t1 - t0).count();  // own slot only
  if (trace_) trace_->record(bodies_[slot].id, step_, t0, t1);
}

void StepGraph::run(long step) {
  step_ = step;
  if (schedule_ == Schedule::Serial) {
    for (std::size_t n = 0; n < bodies_.size(); ++n) timed(n);
    return;
  }
  start_.try_put(tbb::flow::continue_msg());
  graph_.wait_for_all();
}

void add_seconds(std::vector<std::pair<std::string, double>>& into,
                 const std::vector<std::pair<std::string, double>>& more) {
  for (const auto& entry : more) {  // (no structured binding: clang 14 cannot capture one)
    const std::string& id = entry.first;
    const double s = entry.second;
    auto it = std::find_if(into.begin(), into.end(), [&](const auto& p) { return p.first == id; });
    if (it == into.end())
      into.emplace_back(id, s);
    else
      it->second += s;
  }
}

}  // namespace fictio
