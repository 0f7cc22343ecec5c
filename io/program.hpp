// The program and its invocation, as every summary.json states them: name, version (CMake
// project VERSION), git commit (build-time `git describe --always --dirty`, "unknown" outside a
// git tree), the command line, the date, and the peak resident memory.
#pragma once
#include <cstddef>
#include <string>
#include <vector>

namespace fictio::io {

struct ProgramInfo {
  std::string name, version, commit;
};
const ProgramInfo& program_info();
// "fictio 0.1.0 (commit 0d66e5a-dirty)": what `fictio --version` prints
std::string version_line();

// The command line of this process, recorded once by main() (argv joined, each word quoted for
// a POSIX shell where it needs it); "" until recorded (unit tests).
void record_command_line(int argc, const char* const* argv);
const std::string& command_line();
std::string shell_quote(const std::string& word);
std::string shell_join(const std::vector<std::string>& words);

// Now, in UTC: "2026-12-16T17:39:16Z".
std::string utc_now_iso8601();

// Peak resident memory of this process [bytes]: VmHWM of /proc/self/status, else getrusage's
// ru_maxrss; 0 when neither is known.
std::size_t peak_memory_bytes();

}  // namespace fictio::io
