// The bed's particle sizes and species (io/scene.hpp): bed.size_distribution.* into a
// dem::SizeDistribution, each [[bed.species]] table's own keys bed.species.<j>.* into a
// SpeciesConfig; both checked, errors naming the key where the scene set it.
#include <algorithm>
#include <cmath>
#include <set>

#include "io/scene_detail.hpp"

namespace fictio::io {

namespace detail {

const std::vector<std::string>& species_leaves() {
  static const std::vector<std::string> leaves = {
      "name",        "density", "fraction", "stiffness_normal", "stiffness_tangential",
      "restitution", "friction"};
  return leaves;
}

std::optional<std::size_t> species_index(const std::string& key, std::string* leaf) {
  const std::string& head = kSpeciesPrefix;
  if (key.rfind(head, 0) != 0) return std::nullopt;
  const std::size_t dot = key.find('.', head.size());
  const std::string digits =
      key.substr(head.size(), dot == std::string::npos ? std::string::npos : dot - head.size());
  if (digits.empty() || digits.size() > 3 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  if (leaf) *leaf = dot == std::string::npos ? "" : key.substr(dot + 1);
  return std::size_t(std::stoul(digits));
}

}  // namespace detail

namespace {
using namespace detail;

// where a key was set, and its name (a species key left unset: the template it inherits)
[[noreturn]] void fail_at(const Scene& s, const std::string& key, const std::string& what) {
  std::string k = key;
  const std::string inherited = "inherited from ";
  for (int hop = 0; hop < 3; ++hop) {  // species key → template → contact.particle_particle
    const std::string& o = entry(s, k).origin;
    if (o.rfind(inherited, 0) != 0) break;
    k = o.substr(inherited.size());
  }
  fail(entry(s, k).origin, k, what);
}
}  // namespace

bool has_size_distribution(const Scene& s) {
  return str(s, "bed.size_distribution.kind") != "single";
}

dem::SizeDistribution scene_size_distribution(const Scene& s) {
  using K = dem::SizeDistribution::Kind;
  const std::string p = "bed.size_distribution.", kind = str(s, p + "kind");
  dem::SizeDistribution d;
  d.by_volume = str(s, p + "basis") == "volume";
  if (kind == "single") {
    d.diameters = {num(s, "bed.particle_diameter")}, d.fractions = {1.0};
    return d;
  }
  // bed.particle_diameter is not used then (a sweep member's scene.toml writes every key)
  d.kind = kind == "list" ? K::List : kind == "normal" ? K::Normal : K::LogNormal;
  std::string key = p + "kind";
  if (d.kind == K::List) {
    d.diameters = std::get<NumberList>(entry(s, p + "diameters").value);
    d.fractions = std::get<NumberList>(entry(s, p + "fractions").value);
    key = p + "fractions";
    if (d.diameters.size() != d.fractions.size()) key = p + "diameters";
  } else {
    d.mean = num(s, p + "mean"), d.sd = num(s, p + "sd");
    d.min = num(s, p + "min"), d.max = num(s, p + "max");
    key = d.max > d.min ? p + "mean" : p + "max";
  }
  try {
    d.validate();
  } catch (const std::invalid_argument& e) {
    fail(entry(s, key).origin, key, std::string(e.what()) + " (kind = \"" + kind + "\")");
  }
  return d;
}

std::vector<SpeciesConfig> scene_species(const Scene& s) {
  std::vector<SpeciesConfig> out;
  if (s.species_count > std::size_t(dem::kMaxSpecies))
    fail(entry(s, kSpeciesPrefix + std::to_string(dem::kMaxSpecies) + ".name").origin,
         kSpeciesPrefix + std::to_string(dem::kMaxSpecies),
         "at most " + std::to_string(dem::kMaxSpecies) + " species, got " +
             std::to_string(s.species_count));
  double sum = 0.0;
  std::set<std::string> names;
  for (std::size_t j = 0; j < s.species_count; ++j) {
    const std::string p = "bed.species." + std::to_string(j) + ".";
    SpeciesConfig c;
    c.name = str(s, p + "name");
    if (c.name.empty()) c.name = "species " + std::to_string(j);
    if (!names.insert(c.name).second)
      fail_at(s, p + "name", "two species named \"" + c.name + "\"; expected distinct names");
    c.density_kg_m3 = num(s, p + "density");
    c.fraction = num(s, p + "fraction");
    try {
      c.law =
          dem::ContactLaw::from(num(s, p + "stiffness_normal"), num(s, p + "stiffness_tangential"),
                                num(s, p + "restitution"), num(s, p + "friction"));
    } catch (const std::invalid_argument& e) {
      fail_at(s, p + "stiffness_normal", e.what());
    }
    sum += c.fraction;
    out.push_back(c);
  }
  if (!out.empty() && std::abs(sum - 1.0) > 1e-6)
    fail_at(s, "bed.species." + std::to_string(out.size() - 1) + ".fraction",
            "the species' volume fractions must sum to 1 (they sum to " +
                format_value(SceneValue(sum)) + ")");
  return out;
}

}  // namespace fictio::io
