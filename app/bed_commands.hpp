// fictio import (a bed from LIGGGHTS or CSV into a .fbed) and fictio export (a .fbed as CSV):
// io/dem/bed_import.hpp reads and writes; this file parses the flags and reports.
#pragma once
#include <string>

namespace CLI {
class App;
}

namespace fictio::app {

struct BedCommands {
  CLI::App* import = nullptr;
  CLI::App* export_ = nullptr;
  std::string source, out, format = "guess", box, units = "si";
  double density = 0.0;  // 0: from the file
  bool overwrite = false, quiet = false;
};

// Adds the two subcommands to `cli`; `c` receives their flags and must outlive the parse.
void add_bed_commands(CLI::App& cli, BedCommands& c);
bool bed_command_given(const BedCommands& c);
// Runs the given one: exit status 0, or 2 on bad input (message on stderr, nothing written).
int run_bed_command(const BedCommands& c);

}  // namespace fictio::app
