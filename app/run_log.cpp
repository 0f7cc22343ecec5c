#include "app/run_log.hpp"

#include <unistd.h>

#include <cstdio>

namespace fictio::app {

namespace {
using Clock = std::chrono::steady_clock;
double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
}  // namespace

RunLog::RunLog(bool quiet)
    : quiet_(quiet),
      tty_(isatty(fileno(stderr)) != 0),
      last_terminal_(Clock::now() - std::chrono::hours(1)),
      last_log_(last_terminal_) {}

RunLog::~RunLog() {
  if (progress_open_) std::fputc('\n', stderr);
}

void RunLog::open(const std::string& dir, bool append) { file_.open(dir + "/run.log", append); }

void RunLog::end_progress_line() {
  if (!progress_open_) return;
  std::fputc('\n', stderr);
  progress_open_ = false;
}

void RunLog::say(const std::string& line) {
  if (!quiet_) {
    end_progress_line();
    std::fprintf(stderr, "%s\n", line.c_str());
    std::fflush(stderr);
  }
  file_.add(line + "\n");
  flush();
}

void RunLog::record(const std::string& line) {
  file_.add(line + "\n");
  flush();
}

bool RunLog::progress_due() const {
  const auto now = Clock::now();
  return (!quiet_ && seconds(now - last_terminal_) >= (tty_ ? 0.5 : 10.0)) ||
         seconds(now - last_log_) >= 10.0;
}

void RunLog::progress(const std::string& line, bool force) {
  const auto now = Clock::now();
  if (!quiet_ && seconds(now - last_terminal_) >= (tty_ ? 0.5 : 10.0)) {
    last_terminal_ = now;
    if (tty_) {
      std::fprintf(stderr, "\r%-110s", line.c_str());
      progress_open_ = true;
    } else {
      std::fprintf(stderr, "%s\n", line.c_str());
    }
    std::fflush(stderr);
  }
  if (force || seconds(now - last_log_) >= 10.0) {
    last_log_ = now;
    file_.add(line + "\n");
    flush();
  }
}

void RunLog::flush() {
  if (file_.is_open()) file_.flush();
}

}  // namespace fictio::app
