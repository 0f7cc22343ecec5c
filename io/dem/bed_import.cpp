// Readers of LIGGGHTS data files, LIGGGHTS custom dumps and CSV beds (io/dem/bed_import.hpp):
//   each reader turns its rows into Row (id, type, position, size, density or mass, line);
//   finish() applies the units, the density, the box (shifted to 0), checks every particle
//   against the box, orders by id, refuses duplicate ids and writes the records.
#include "io/dem/bed_import.hpp"

#include <unistd.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string_view>

namespace fictio::io {

namespace {

using dem::V3;
using std::string_view;

struct Source {
  std::string path, text;
  std::vector<string_view> lines;  // without their '\n'; line k is number k + 1
};

[[noreturn]] void fail(const Source& s, std::size_t line, const std::string& what) {
  throw BedImportError(s.path + (line ? ":" + std::to_string(line) : "") + ": " + what);
}

string_view trim(string_view t) {
  const auto b = t.find_first_not_of(" \t\r");
  if (b == string_view::npos) return {};
  return t.substr(b, t.find_last_not_of(" \t\r") - b + 1);
}

std::vector<string_view> split_ws(string_view t) {
  std::vector<string_view> out;
  std::size_t i = 0;
  while (true) {
    i = t.find_first_not_of(" \t\r", i);
    if (i == string_view::npos) return out;
    const std::size_t j = std::min(t.find_first_of(" \t\r", i), t.size());
    out.push_back(t.substr(i, j - i));
    i = j;
  }
}

std::vector<string_view> split_csv(string_view t) {
  std::vector<string_view> out;
  std::size_t i = 0;
  while (true) {
    const std::size_t j = std::min(t.find(',', i), t.size());
    out.push_back(trim(t.substr(i, j - i)));
    if (j == t.size()) return out;
    i = j + 1;
  }
}

std::string lower(string_view t) {
  std::string s(t);
  for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// a column of a row, for messages: "column 5 ('x')"
std::string column(int c, const std::string& name) {
  return "column " + std::to_string(c + 1) + " ('" + name + "')";
}

double number(const Source& s, std::size_t line, int c, const std::string& name, string_view t) {
  double x = 0.0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (ec != std::errc() || end != t.data() + t.size())
    fail(s, line, column(c, name) + ": expected a number, got '" + std::string(t) + "'");
  if (!std::isfinite(x))
    fail(s, line, column(c, name) + ": expected a finite number, got '" + std::string(t) + "'");
  return x;
}

long long integer(const Source& s, std::size_t line, int c, const std::string& name,
                  string_view t) {
  long long x = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), x);
  if (ec != std::errc() || end != t.data() + t.size())
    fail(s, line, column(c, name) + ": expected an integer, got '" + std::string(t) + "'");
  return x;
}

// Where each quantity is in a row (-1: absent), and every column's name.
struct Layout {
  int id = -1, type = -1, species = -1, x = -1, y = -1, z = -1;
  int radius = -1, diameter = -1, density = -1, mass = -1;
  std::vector<std::string> names;
  std::string list() const {
    std::string t;
    for (const auto& n : names) t += (t.empty() ? "" : " ") + n;
    return t;
  }
};

// A layout from a header's column names; `use_type`: LIGGGHTS type (dump) or species (CSV).
Layout layout_of(const Source& s, std::size_t line, const std::vector<string_view>& names,
                 bool use_type, std::vector<std::string>* ignored) {
  Layout l;
  const std::map<std::string, int Layout::*> known = {{"id", &Layout::id},
                                                      {"x", &Layout::x},
                                                      {"y", &Layout::y},
                                                      {"z", &Layout::z},
                                                      {"radius", &Layout::radius},
                                                      {"diameter", &Layout::diameter},
                                                      {"density", &Layout::density},
                                                      {"mass", &Layout::mass}};
  for (std::size_t c = 0; c < names.size(); ++c) {
    const std::string n = lower(names[c]);
    l.names.push_back(std::string(names[c]));
    int Layout::*field = nullptr;
    if (auto it = known.find(n); it != known.end()) field = it->second;
    if (n == (use_type ? "type" : "species")) field = use_type ? &Layout::type : &Layout::species;
    if (!field) {
      if (ignored) ignored->push_back(std::string(names[c]));
      continue;
    }
    if (l.*field >= 0) fail(s, line, column(int(c), n) + ": a second '" + n + "' column");
    l.*field = int(c);
  }
  std::string missing;
  for (auto [f, n] : {std::pair{&Layout::x, "x"}, {&Layout::y, "y"}, {&Layout::z, "z"}})
    if (l.*f < 0) missing += std::string(missing.empty() ? "" : ", ") + n;
  if (l.radius < 0 && l.diameter < 0)
    missing += std::string(missing.empty() ? "" : ", ") + "radius or diameter";
  if (!missing.empty())
    fail(s, line, "missing column " + missing + " (the columns are: " + l.list() + ")");
  if (l.radius >= 0 && l.diameter >= 0)
    fail(s, line, "both radius and diameter columns: expected one");
  if (l.density >= 0 && l.mass >= 0) fail(s, line, "both density and mass columns: expected one");
  return l;
}

struct Row {
  long long id = 0;
  V3 x;
  double radius = 0.0, density = 0.0, mass = 0.0;  // density, mass: 0 when not given
  int species = 0;
  std::size_t line = 0;
};

Row parse_row(const Source& s, std::size_t line, const std::vector<string_view>& t,
              const Layout& l) {
  if (t.size() != l.names.size())
    fail(s, line,
         "expected " + std::to_string(l.names.size()) + " columns (" + l.list() + "), got " +
             std::to_string(t.size()) + (t.size() < l.names.size() ? " (truncated?)" : ""));
  auto num = [&](int c) { return number(s, line, c, l.names[c], t[c]); };
  auto positive = [&](int c) {
    const double v = num(c);
    if (!(v > 0.0))
      fail(s, line, column(c, l.names[c]) + ": expected a value > 0, got " + std::string(t[c]));
    return v;
  };
  Row r;
  r.line = line;
  if (l.id >= 0) r.id = integer(s, line, l.id, l.names[l.id], t[l.id]);
  if (l.type >= 0) {
    const long long ty = integer(s, line, l.type, l.names[l.type], t[l.type]);
    if (ty < 1 || ty > 256)
      fail(s, line,
           column(l.type, "type") + ": expected an atom type 1-256, got " + std::string(t[l.type]));
    r.species = int(ty - 1);
  }
  if (l.species >= 0) {
    const long long sp = integer(s, line, l.species, l.names[l.species], t[l.species]);
    if (sp < 0 || sp > 255)
      fail(s, line,
           column(l.species, "species") + ": expected 0-255, got " + std::string(t[l.species]));
    r.species = int(sp);
  }
  r.x = {num(l.x), num(l.y), num(l.z)};
  r.radius = l.radius >= 0 ? positive(l.radius) : positive(l.diameter) / 2.0;
  if (l.density >= 0) r.density = positive(l.density);
  if (l.mass >= 0) r.mass = positive(l.mass);
  return r;
}

struct Parsed {
  std::vector<Row> rows;
  bool has_id = false, has_density = false, has_mass = false;
  std::optional<std::pair<V3, V3>> box;  // lo, hi
  std::size_t header_line = 0;           // for file-level messages
  std::string columns;
  std::vector<std::string> notes;
};

// "xlo xhi"-style bounds: lo < hi
void bounds(const Source& s, std::size_t line, const std::vector<string_view>& t, int d,
            std::pair<V3, V3>& box) {
  const char* names[3] = {"xlo xhi", "ylo yhi", "zlo zhi"};
  box.first[d] = number(s, line, 0, std::string(names[d]).substr(0, 3), t[0]);
  box.second[d] = number(s, line, 1, std::string(names[d]).substr(4), t[1]);
  if (!(box.second[d] > box.first[d])) fail(s, line, std::string(names[d]) + ": expected lo < hi");
}

bool starts_alpha(string_view t) {
  return !t.empty() && std::isalpha(static_cast<unsigned char>(t[0]));
}

// LIGGGHTS / LAMMPS data file, atom style granular
Parsed read_data(const Source& s) {
  Parsed p;
  p.has_id = p.has_density = true;
  const std::size_t n = s.lines.size();
  long long atoms = -1;
  std::pair<V3, V3> box;
  int have_bounds = 0;
  std::size_t i = 1;  // line 1 is the title
  for (; i < n; ++i) {
    const string_view t = trim(s.lines[i].substr(0, s.lines[i].find('#')));
    if (t.empty()) continue;
    if (starts_alpha(t)) break;  // the first section
    const auto w = split_ws(t);
    if (w.size() == 2 && w[1] == "atoms") {
      atoms = integer(s, i + 1, 0, "atoms", w[0]);
      if (atoms < 0) fail(s, i + 1, "expected a number of atoms >= 0");
    } else if (w.size() == 4 && w[3].size() == 3 && w[3].substr(1) == "hi" &&
               w[2].substr(1) == "lo" && w[2][0] == w[3][0] && w[2][0] >= 'x' && w[2][0] <= 'z') {
      bounds(s, i + 1, w, w[2][0] - 'x', box);
      have_bounds |= 1 << (w[2][0] - 'x');
    } else if (w.size() == 6 && w[3] == "xy") {
      fail(s, i + 1, "a triclinic box (xy xz yz): expected an orthogonal box");
    }
  }
  if (atoms < 0)
    fail(s, 0,
         "no 'N atoms' line in the header: not a LIGGGHTS data file (write_data)? (--format)");
  if (have_bounds != 7) fail(s, 0, "the header lacks the xlo xhi, ylo yhi and zlo zhi lines");
  p.box = box;
  bool found = false;
  for (; i < n; ++i) {
    const string_view raw = s.lines[i], t = trim(raw.substr(0, raw.find('#')));
    if (t.empty()) continue;
    if (!starts_alpha(t)) fail(s, i + 1, "a row outside any section (more rows than atoms?)");
    if (t != "Atoms") {  // another section: skip its rows
      while (i + 1 < n && !starts_alpha(trim(s.lines[i + 1]))) ++i;
      continue;
    }
    if (found) fail(s, i + 1, "a second Atoms section");
    found = true;
    p.header_line = i + 1;
    const std::size_t hash = raw.find('#');
    const std::string style =
        hash == string_view::npos ? "" : std::string(trim(raw.substr(hash + 1)));
    if (!style.empty() && style != "granular" && style != "sphere")
      fail(s, i + 1,
           "Atoms of atom style '" + style +
               "'; expected granular (id type diameter density x y z): write_data of "
               "atom_style granular");
    Layout l;
    l.id = 0, l.type = 1, l.diameter = 2, l.density = 3, l.x = 4, l.y = 5, l.z = 6;
    l.names = {"id", "type", "diameter", "density", "x", "y", "z"};
    p.columns = "id type diameter density x y z";
    std::size_t k = i + 1;
    while (k < n && trim(s.lines[k]).empty()) ++k;
    for (long long a = 0; a < atoms; ++a, ++k) {
      const string_view row = k < n ? trim(s.lines[k].substr(0, s.lines[k].find('#'))) : "";
      if (row.empty() || starts_alpha(row))
        fail(s, std::min(k + 1, n),
             std::string(k < n ? "truncated: the Atoms section ends" : "truncated: the file ends") +
                 " after " + std::to_string(a) + " of the " + std::to_string(atoms) +
                 " atoms the header announces");
      const auto w = split_ws(row);
      if (a == 0 && w.size() != 7 && w.size() != 10)
        fail(s, k + 1,
             std::to_string(w.size()) +
                 " columns; atom style granular has 7 (id type diameter density x y z), or 10 "
                 "with the image flags ix iy iz: another atom style?");
      if (a == 0 && w.size() == 10)
        for (const char* f : {"ix", "iy", "iz"}) l.names.push_back(f);
      p.rows.push_back(parse_row(s, k + 1, w, l));
    }
    i = k - 1;
  }
  if (!found) fail(s, 0, "no Atoms section" + std::string(atoms ? "" : " (0 atoms)"));
  return p;
}

// LIGGGHTS custom dump: the last snapshot
Parsed read_dump(const Source& s) {
  Parsed p;
  const std::size_t n = s.lines.size();
  long long atoms = -1, snapshots = 0;
  std::string timestep = "?";
  std::pair<V3, V3> box;
  bool has_box = false;
  std::size_t i = 0;
  auto value_line = [&](std::size_t k) {
    if (k >= n || trim(s.lines[k]).rfind("ITEM:", 0) == 0)
      fail(s, std::min(k + 1, n),
           "truncated: expected a value after " + std::string(trim(s.lines[k - 1])));
    return trim(s.lines[k]);
  };
  while (i < n) {
    const string_view t = trim(s.lines[i]);
    if (t.empty()) {
      ++i;
      continue;
    }
    if (t.rfind("ITEM:", 0) != 0)
      fail(s, i + 1,
           "expected an 'ITEM:' line (a LIGGGHTS custom dump), got '" +
               std::string(t.substr(0, 40)) + "'");
    const string_view item = trim(t.substr(5));
    if (item == "TIMESTEP") {
      timestep = std::string(value_line(i + 1));
      i += 2;
    } else if (item == "NUMBER OF ATOMS") {
      atoms = integer(s, i + 2, 0, "NUMBER OF ATOMS", value_line(i + 1));
      if (atoms < 0) fail(s, i + 2, "expected a number of atoms >= 0");
      i += 2;
    } else if (item.rfind("BOX BOUNDS", 0) == 0) {
      if (item.find("xy") != string_view::npos)
        fail(s, i + 1, "a triclinic box (xy xz yz): expected an orthogonal box");
      for (int d = 0; d < 3; ++d) {
        const auto w = split_ws(value_line(i + 1 + d));
        if (w.size() != 2) fail(s, i + 2 + d, "expected 'lo hi'");
        bounds(s, i + 2 + d, w, d, box);
      }
      has_box = true;
      i += 4;
    } else if (item.rfind("ATOMS", 0) == 0) {
      if (atoms < 0) fail(s, i + 1, "ITEM: ATOMS before ITEM: NUMBER OF ATOMS");
      if (!has_box) fail(s, i + 1, "ITEM: ATOMS before ITEM: BOX BOUNDS");
      const Layout l = layout_of(s, i + 1, split_ws(item.substr(5)), true, nullptr);
      p = Parsed{};
      p.header_line = i + 1;
      p.columns = l.list();
      p.has_id = l.id >= 0, p.has_density = l.density >= 0, p.has_mass = l.mass >= 0;
      p.box = box;
      for (long long a = 0; a < atoms; ++a) {
        const std::size_t k = i + 1 + std::size_t(a);
        const string_view row = k < n ? trim(s.lines[k]) : "";
        if (row.empty() || row.rfind("ITEM:", 0) == 0)
          fail(s, std::min(k + 1, n),
               std::string(k < n ? "truncated: the snapshot"
                                 : "truncated: the file ends in the "
                                   "snapshot") +
                   " of timestep " + timestep + " after " + std::to_string(a) + " of its " +
                   std::to_string(atoms) + " atoms");
        p.rows.push_back(parse_row(s, k + 1, split_ws(row), l));
      }
      i += 1 + std::size_t(atoms);
      ++snapshots;
    } else {  // ITEM: UNITS, TIME, ...: skip its lines
      ++i;
      while (i < n && trim(s.lines[i]).rfind("ITEM:", 0) != 0) ++i;
    }
  }
  if (snapshots == 0) fail(s, 0, "no 'ITEM: ATOMS' section: not a LIGGGHTS custom dump?");
  if (snapshots > 1)
    p.notes.push_back("read the last of " + std::to_string(snapshots) + " snapshots (timestep " +
                      timestep + ")");
  return p;
}

// CSV with a header line
Parsed read_csv(const Source& s) {
  Parsed p;
  const std::size_t n = s.lines.size();
  std::size_t i = 0;
  while (i < n && (trim(s.lines[i]).empty() || trim(s.lines[i])[0] == '#')) ++i;
  if (i == n) fail(s, 0, "empty: expected a header line (x,y,z,diameter[,density,species])");
  const auto head = split_csv(trim(s.lines[i]));
  if (!starts_alpha(head[0]))
    fail(s, i + 1,
         "expected a header line naming the columns (x,y,z,diameter,...), got '" +
             std::string(trim(s.lines[i]).substr(0, 40)) + "'");
  std::vector<std::string> ignored;
  const Layout l = layout_of(s, i + 1, head, false, &ignored);
  if (!ignored.empty()) {
    std::string t;
    for (const auto& c : ignored) t += (t.empty() ? "" : ", ") + c;
    p.notes.push_back("columns not used: " + t);
  }
  p.header_line = i + 1;
  p.columns = l.list();
  p.has_id = l.id >= 0, p.has_density = l.density >= 0, p.has_mass = l.mass >= 0;
  for (++i; i < n; ++i) {
    const string_view t = trim(s.lines[i]);
    if (t.empty() || t[0] == '#') continue;
    p.rows.push_back(parse_row(s, i + 1, split_csv(t), l));
  }
  return p;
}

std::string g(double v) {
  char t[32];
  std::snprintf(t, sizeof t, "%.9g", v);
  return t;
}

std::string xyz(const V3& v) {
  char t[96];
  std::snprintf(t, sizeof t, "(%.9g, %.9g, %.9g)", v.x, v.y, v.z);
  return t;
}

ImportResult finish(const Source& s, Parsed&& p, const ImportOptions& o, ImportFormat f) {
  ImportResult out;
  out.format = f;
  out.notes = std::move(p.notes);
  if (p.rows.empty()) fail(s, 0, "no particles");
  if (o.cgs) {  // cm, g/cm³, g → m, kg/m³, kg
    for (Row& r : p.rows) {
      r.x = {r.x.x * 0.01, r.x.y * 0.01, r.x.z * 0.01};
      r.radius *= 0.01, r.density *= 1000.0, r.mass *= 0.001;
    }
    if (p.box) {
      for (int d = 0; d < 3; ++d) p.box->first[d] *= 0.01, p.box->second[d] *= 0.01;
    }
    out.notes.push_back("units cgs: lengths x 0.01, densities x 1000, masses x 0.001");
  }
  if (o.density) {
    if (p.has_density || p.has_mass)
      out.notes.push_back("--density replaces the file's " +
                          std::string(p.has_density ? "densities" : "masses"));
    for (Row& r : p.rows) r.density = *o.density;
  } else if (p.has_mass) {
    for (Row& r : p.rows) r.density = r.mass / (4.0 / 3.0 * M_PI * r.radius * r.radius * r.radius);
    out.notes.push_back("densities from the mass column (as many digits as the file has)");
  } else if (!p.has_density) {
    fail(s, p.header_line,
         "no density or mass column (the columns are: " + p.columns + "): give --density RHO");
  }
  V3 lo{0, 0, 0}, size;
  if (p.box) lo = p.box->first, size = p.box->second - p.box->first;
  if (o.box)
    size = *o.box;
  else if (!p.box)
    fail(s, 0, "a " + std::string(format_name(f)) + " file has no box: give --box Lx,Ly,Lz");
  const bool shift = lo.x != 0.0 || lo.y != 0.0 || lo.z != 0.0;
  if (shift) {
    for (Row& r : p.rows) r.x = r.x - lo;
    out.notes.push_back("the box starts at " + xyz(lo) + " m: particles shifted by " +
                        xyz(V3{} - lo) + " m to a box from 0");
  }
  const double smallest = std::min({size.x, size.y, size.z});
  double rho_lo = INFINITY, rho_hi = 0;
  for (const Row& r : p.rows) {
    const std::string who = p.has_id ? "particle (id " + std::to_string(r.id) + ")" : "particle";
    for (int d = 0; d < 3; ++d)
      if (!(r.x[d] >= 0.0 && r.x[d] <= size[d]))
        fail(s, r.line,
             who + " at " + xyz(r.x) + " m is outside the box [0, " + g(size.x) + "] x [0, " +
                 g(size.y) + "] x [0, " + g(size.z) + "] m" + (shift ? " (after the shift)" : ""));
    if (2 * r.radius > smallest)
      fail(s, r.line,
           who + ": diameter " + g(2 * r.radius) +
               " m larger than the box: another unit (--units)?");
    rho_lo = std::min(rho_lo, r.density), rho_hi = std::max(rho_hi, r.density);
  }
  if (rho_lo < 100.0 || rho_hi > 30000.0)
    out.notes.push_back("warning: densities of " + g(rho_lo) + " to " + g(rho_hi) +
                        " kg/m3: another unit? (--units cgs for g/cm3)");
  if (p.has_id) {
    std::stable_sort(p.rows.begin(), p.rows.end(),
                     [](const Row& a, const Row& b) { return a.id < b.id; });
    for (std::size_t k = 1; k < p.rows.size(); ++k)
      if (p.rows[k].id == p.rows[k - 1].id)
        fail(s, std::max(p.rows[k].line, p.rows[k - 1].line),
             "id " + std::to_string(p.rows[k].id) + " again (also at line " +
                 std::to_string(std::min(p.rows[k].line, p.rows[k - 1].line)) + ")");
  }
  BedRecords& b = out.bed;
  b.box = size;
  b.particles.reserve(p.rows.size());
  for (const Row& r : p.rows)
    b.particles.push_back({r.x, r.radius, r.density, std::uint8_t(r.species)});
  b.info = {{"imported_from", s.path}, {"import_format", format_name(f)}};
  if (shift) b.info.emplace_back("shifted_by", xyz(V3{} - lo));
  return out;
}

}  // namespace

ImportFormat import_format(const std::string& name) {
  for (ImportFormat f : {ImportFormat::LiggghtsData, ImportFormat::LiggghtsDump, ImportFormat::Csv})
    if (name == format_name(f)) return f;
  throw BedImportError("unknown format '" + name +
                       "': expected liggghts-data, liggghts-dump or csv");
}

const char* format_name(ImportFormat f) {
  switch (f) {
    case ImportFormat::LiggghtsData:
      return "liggghts-data";
    case ImportFormat::LiggghtsDump:
      return "liggghts-dump";
    case ImportFormat::Csv:
      return "csv";
    default:
      return "guess";
  }
}

ImportResult import_bed(const std::string& path, const ImportOptions& o) {
  Source s;
  s.path = path;
  {
    std::ifstream f(path, std::ios::binary);
    if (!f || std::filesystem::is_directory(path)) throw BedImportError("cannot open " + path);
    std::ostringstream all;
    all << f.rdbuf();
    s.text = all.str();
  }
  if (s.text.find('\0') != std::string::npos)
    fail(s, 0, "a binary file: expected text (a LIGGGHTS data file, dump or CSV)");
  for (std::size_t i = 0; i < s.text.size();) {
    const std::size_t j = std::min(s.text.find('\n', i), s.text.size());
    s.lines.push_back(string_view(s.text).substr(i, j - i));
    i = j + 1;
  }
  ImportFormat f = o.format;
  if (f == ImportFormat::Guess) {
    const string_view first = s.lines.empty() ? "" : trim(s.lines[0]);
    if (path.ends_with(".csv"))
      f = ImportFormat::Csv;
    else if (first.rfind("ITEM:", 0) == 0)
      f = ImportFormat::LiggghtsDump;
    else if (first.find("LAMMPS data file") != string_view::npos || path.ends_with(".data"))
      f = ImportFormat::LiggghtsData;
    else
      fail(s, 0,
           "cannot tell the format (a LIGGGHTS data file, a dump starting 'ITEM:', a .csv): "
           "give --format liggghts-data|liggghts-dump|csv");
  }
  Parsed p = f == ImportFormat::LiggghtsData   ? read_data(s)
             : f == ImportFormat::LiggghtsDump ? read_dump(s)
                                               : read_csv(s);
  return finish(s, std::move(p), o, f);
}

void export_bed_csv(const BedRecords& bed, const std::string& path) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::FILE* f = std::fopen(tmp.c_str(), "w");
    if (!f) throw std::runtime_error("cannot write " + path);
    bool ok = std::fputs("x,y,z,diameter,density,species\n", f) >= 0;
    for (const BedRecord& p : bed.particles)
      ok = ok && std::fprintf(f, "%.17g,%.17g,%.17g,%.17g,%.17g,%d\n", p.position.x, p.position.y,
                              p.position.z, 2.0 * p.radius, p.density, int(p.species)) > 0;
    ok = (std::fclose(f) == 0) && ok;
    if (!ok) {
      std::filesystem::remove(tmp);
      throw std::runtime_error("cannot write " + path);
    }
  }
  std::filesystem::rename(tmp, path);
}

}  // namespace fictio::io
