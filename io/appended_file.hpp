// A text file that grows by whole lines (history.csv, trajectory_sphere<j>.csv, run.log):
// created (truncated) once, lines buffered in memory and appended with one write(2) per flush,
// so that a run killed at any moment, even by SIGKILL, leaves whole lines up to its last flush.
#pragma once
#include <string>
#include <string_view>

namespace fictio::io {

class AppendedFile {
 public:
  AppendedFile() = default;
  explicit AppendedFile(const std::string& path) { open(path); }
  ~AppendedFile();  // flushes (a failure is ignored there) and closes
  AppendedFile(const AppendedFile&) = delete;
  AppendedFile& operator=(const AppendedFile&) = delete;

  // Creates or truncates path (with `append`: opens it at its end, a restarted run's log);
  // throws std::runtime_error naming it.
  void open(const std::string& path, bool append = false);
  bool is_open() const { return fd_ >= 0; }
  const std::string& path() const { return path_; }
  // Buffers text (whole lines, each ending in '\n'); before open() the text is held and
  // written by open().
  void add(std::string_view text) { buffer_ += text; }
  // Appends the buffered lines with one write(2) (throws on a failed write: a full disk).
  void flush();
  void close();

 private:
  int fd_ = -1;
  std::string path_, buffer_;
};

}  // namespace fictio::io
