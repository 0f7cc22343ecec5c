// The output stage's writer: snapshots (their data already copied out of the live state,
// io/vtk_file.hpp) are written on a thread of their own while the next steps compute. A job's
// failure is kept and thrown from the next wait(); wait() comes before anything that must see
// every file on disk: the next snapshot's .pvd entries, a checkpoint, summary.json, the exit.
// One job at a time, in the order given (the .pvd collections list the files in time order).
#pragma once
#include <condition_variable>
#include <deque>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <utility>

namespace fictio::io {

class OutputThread {
 public:
  OutputThread();
  ~OutputThread();  // waits for the jobs given; a failure left unseen is dropped
  OutputThread(const OutputThread&) = delete;
  OutputThread& operator=(const OutputThread&) = delete;

  void submit(std::function<void()> job);
  // Blocks until every job given has run; rethrows the first failure since the last wait().
  void wait();

 private:
  void work();
  std::mutex mutex_;
  std::condition_variable wake_, idle_;
  std::deque<std::function<void()>> jobs_;
  bool busy_ = false, stopping_ = false;
  std::exception_ptr failure_;
  std::thread thread_;  // last: started once the members above exist
};

}  // namespace fictio::io
