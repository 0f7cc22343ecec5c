// The files fictio ships beside its binary (plot and render scripts, cases): installed under
// <prefix>/share/fictio, found from the executable's own path; a binary still in its build
// tree uses the source tree.
#pragma once
#include <filesystem>
#include <string>

namespace fictio::app {

// The running executable (/proc/self/exe); empty when it cannot be read.
std::filesystem::path executable_path();

// DATA/relative (e.g. "tools/plot_series.py") where DATA is the installed share/fictio next to
// the binary, else the source tree for a binary in the build tree; empty when neither has it.
// `searched`, when given, receives the places looked at (for messages).
std::filesystem::path find_data_file(const std::string& relative, std::string* searched = nullptr);

}  // namespace fictio::app
