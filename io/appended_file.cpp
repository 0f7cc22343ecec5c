#include "io/appended_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace fictio::io {

AppendedFile::~AppendedFile() {
  try {
    close();
  } catch (...) {  // a destructor does not throw; an explicit close() or flush() reports it
  }
}

void AppendedFile::open(const std::string& path, bool append) {
  close();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | (append ? O_APPEND : O_TRUNC) | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  path_ = path;
  flush();  // what was held before
}

void AppendedFile::flush() {
  if (fd_ < 0 || buffer_.empty()) return;
  const char* p = buffer_.data();
  std::size_t left = buffer_.size();
  while (left > 0) {  // one write(2) for a regular file, unless the disk fills
    const ssize_t n = ::write(fd_, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      buffer_.erase(0, buffer_.size() - left);
      throw std::runtime_error("cannot write " + path_ + ": " + why);
    }
    p += n, left -= std::size_t(n);
  }
  buffer_.clear();
}

void AppendedFile::close() {
  if (fd_ < 0) return;
  flush();
  ::close(fd_);
  fd_ = -1;
}

}  // namespace fictio::io
