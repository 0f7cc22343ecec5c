// fictio keys: the scene schema (io/scene.cpp) as a table, plain text or Markdown.
#include <algorithm>
#include <iostream>
#include <sstream>

#include "app/commands.hpp"

namespace fictio::app {

namespace {

// Width on a terminal: UTF-8 code points (ε, Δ, × take one column).
std::size_t columns(const std::string& s) {
  return std::size_t(std::count_if(s.begin(), s.end(), [](char c) { return (c & 0xC0) != 0x80; }));
}

std::string markdown_cell(const std::string& s) {
  std::string out;
  for (char c : s) out += c == '|' ? std::string("\\|") : std::string(1, c);
  return out;
}

using Row = std::vector<std::string>;

Row row_of(const io::KeyInfo& k) {
  // inherited: the general key of the same name in that section ("as contact.particle_wall")
  const std::string def =
      k.inherits.empty() ? k.default_value : "as " + k.inherits.substr(0, k.inherits.rfind('.'));
  return {k.key, k.type, def, k.unit, io::allowed_in_words(k), k.description};
}

}  // namespace

int print_keys(const std::string& prefix, bool markdown, std::ostream& out) {
  std::vector<Row> rows;
  for (const auto& k : io::scene_keys())
    if (k.key.rfind(prefix, 0) == 0) rows.push_back(row_of(k));
  if (rows.empty()) {
    std::string sections;
    for (const auto& k : io::scene_keys()) {
      const std::string s = k.key.substr(0, k.key.find('.'));
      if (sections.find(" " + s + ",") == std::string::npos) sections += " " + s + ",";
    }
    sections.pop_back();
    throw io::SceneError("fictio keys " + prefix + ": no scene key starts with '" + prefix +
                         "' (expected the start of a key, e.g. a section:" + sections + ")");
  }
  const Row head{"key", "type", "default", "unit", "allowed", "meaning"};
  if (markdown) {
    out << "| " << head[0];
    for (std::size_t c = 1; c < head.size(); ++c) out << " | " << head[c];
    out << " |\n|";
    for (std::size_t c = 0; c < head.size(); ++c) out << "---|";
    out << "\n";
    for (const Row& r : rows) {
      const bool inherited = r[2].rfind("as ", 0) == 0;  // "as contact.particle_wall"
      // appends, not "literal" + std::string&&: GCC 12 warns falsely (-Wrestrict) on the latter
      std::string def = inherited ? "as `" : "`";
      def.append(inherited ? r[2].substr(3) : markdown_cell(r[2])).append("`");
      out << "| `" << r[0] << "` | " << r[1] << " | " << def << " | " << r[3];
      for (std::size_t c = 4; c < r.size(); ++c) out << " | " << markdown_cell(r[c]);
      out << " |\n";
    }
    return 0;
  }
  std::vector<std::size_t> width(head.size());
  for (std::size_t c = 0; c < head.size(); ++c) width[c] = columns(head[c]);
  for (const Row& r : rows)
    for (std::size_t c = 0; c < r.size(); ++c)
      width[c] = std::max(width[c], columns(r[c].empty() ? "-" : r[c]));
  auto line = [&](const Row& r) {
    std::string s;
    for (std::size_t c = 0; c < r.size(); ++c) {
      const std::string cell = r[c].empty() ? "-" : r[c];
      s += cell;
      if (c + 1 < r.size()) s += std::string(width[c] - columns(cell) + 2, ' ');
    }
    out << s << "\n";
  };
  line(head);
  for (const Row& r : rows) line(r);
  return 0;
}

}  // namespace fictio::app
