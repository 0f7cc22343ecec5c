// fictio import / fictio export (app/bed_commands.hpp).
#include "app/bed_commands.hpp"

#include <CLI/CLI.hpp>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "io/dem/bed_import.hpp"

namespace fictio::app {

namespace {

// "Lx,Ly,Lz", each > 0 [m]
dem::V3 parse_box(const std::string& text) {
  dem::V3 b;
  std::size_t at = 0;
  for (int d = 0; d < 3; ++d) {
    const std::size_t end = d < 2 ? text.find(',', at) : text.size();
    const char* first = text.data() + at;
    const char* last = text.data() + std::min(end, text.size());
    const auto [ptr, ec] = std::from_chars(first, last, b[d]);
    if (end == std::string::npos || ec != std::errc() || ptr != last || !(b[d] > 0) ||
        !std::isfinite(b[d]))
      throw io::BedImportError("--box " + text + ": expected Lx,Ly,Lz, three lengths > 0 [m]");
    at = end + 1;
  }
  return b;
}

void refuse_existing(const std::string& out, bool overwrite) {
  if (!overwrite && std::filesystem::exists(out))
    throw io::BedImportError(out + " exists: --overwrite to replace it");
}

std::string box_text(const dem::V3& b) {
  char t[96];
  std::snprintf(t, sizeof t, "%.9g x %.9g x %.9g m", b.x, b.y, b.z);
  return t;
}

int run_import(const BedCommands& c) {
  io::ImportOptions o;
  if (c.format != "guess") o.format = io::import_format(c.format);
  if (!c.box.empty()) o.box = parse_box(c.box);
  if (c.density > 0) o.density = c.density;
  o.cgs = c.units == "cgs";
  refuse_existing(c.out, c.overwrite);
  io::ImportResult r = io::import_bed(c.source, o);
  try {
    io::write_bed_records(c.out, r.bed);
  } catch (const std::exception& e) {
    throw io::BedImportError(e.what());
  }
  for (const std::string& n : r.notes)
    (n.starts_with("warning:") ? std::cerr : std::cout)
        << (n.starts_with("warning:") ? "" : "note: ") << n << "\n";
  if (!c.quiet)
    std::cout << "imported " << c.source << " (" << io::format_name(r.format)
              << "): " << io::describe_bed(r.bed) << "; box " << box_text(r.bed.box) << "\nwrote "
              << c.out << "\n";
  return 0;
}

int run_export(const BedCommands& c) {
  refuse_existing(c.out, c.overwrite);
  io::BedRecords b;
  try {
    b = io::read_bed_records(c.source);
    io::export_bed_csv(b, c.out);
  } catch (const std::exception& e) {
    throw io::BedImportError(e.what());
  }
  if (!c.quiet)
    std::cout << "exported " << c.source << ": " << io::describe_bed(b) << "; box "
              << box_text(b.box) << "\nwrote " << c.out << "\n";
  return 0;
}

}  // namespace

void add_bed_commands(CLI::App& cli, BedCommands& c) {
  c.import = cli.add_subcommand(
      "import", "a bed from LIGGGHTS (data file, custom dump) or CSV into a packed-bed file");
  c.import->add_option("source", c.source, "the bed: LIGGGHTS write_data file, dump or CSV")
      ->required();
  c.import->add_option("-o,--out", c.out, "packed-bed file to write (.fbed)")->required();
  c.import
      ->add_option("--format", c.format,
                   "liggghts-data | liggghts-dump | csv (default: from the first line and name)")
      ->check(CLI::IsMember({"guess", "liggghts-data", "liggghts-dump", "csv"}));
  c.import->add_option("--box", c.box,
                       "Lx,Ly,Lz [m]: the box from 0 (CSV: required; else replaces the file's)");
  c.import
      ->add_option("--density", c.density,
                   "every particle's density [kg/m3] (replaces the file's density or mass)")
      ->check(CLI::PositiveNumber);
  c.import->add_option("--units", c.units, "si (m, kg/m3, kg) or cgs (cm, g/cm3, g)")
      ->check(CLI::IsMember({"si", "cgs"}));
  c.import->add_flag("--overwrite", c.overwrite, "replace the output file if it exists");
  c.import->add_flag("--quiet", c.quiet, "no summary");

  c.export_ = cli.add_subcommand(
      "export", "a packed-bed file as CSV: x,y,z,diameter,density,species (%.17g, bit exact)");
  c.export_->add_option("bed", c.source, "packed-bed file (.fbed)")->required();
  c.export_->add_option("-o,--out", c.out, "CSV file to write")->required();
  c.export_->add_flag("--overwrite", c.overwrite, "replace the output file if it exists");
  c.export_->add_flag("--quiet", c.quiet, "no summary");
}

bool bed_command_given(const BedCommands& c) { return *c.import || *c.export_; }

int run_bed_command(const BedCommands& c) {
  try {
    return *c.import ? run_import(c) : run_export(c);
  } catch (const io::BedImportError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
}

}  // namespace fictio::app
