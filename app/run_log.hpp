// What a run shows on the terminal, also in DIR/run.log: progress lines (on a terminal one
// line rewritten in place twice a second; in the log, and on a pipe, a line every 10 s),
// warnings and the final lines. The log is written with --quiet too (sweep members are quiet).
// Lines said before the folder exists (a run validates everything before it writes) are held
// and written when open() creates the log.
#pragma once
#include <chrono>
#include <string>

#include "io/appended_file.hpp"

namespace fictio::app {

class RunLog {
 public:
  explicit RunLog(bool quiet);
  ~RunLog();
  // Creates DIR/run.log with the lines said so far (`append`: adds them to it, a restart).
  void open(const std::string& dir, bool append = false);
  // A line (no trailing newline) to stderr unless quiet, and to the log (flushed).
  void say(const std::string& line);
  // A line for the log only (what the terminal showed already, e.g. the idle-key warnings).
  void record(const std::string& line);
  // A progress line; `force` writes it to the log whatever the time since the last.
  void progress(const std::string& line, bool force = false);
  // Whether a progress line is due on the terminal or the log (saves formatting one).
  bool progress_due() const;
  void flush();

 private:
  void end_progress_line();
  bool quiet_, tty_;
  bool progress_open_ = false;  // a \r line on the terminal not yet ended
  std::chrono::steady_clock::time_point last_terminal_, last_log_;
  io::AppendedFile file_;
};

}  // namespace fictio::app
