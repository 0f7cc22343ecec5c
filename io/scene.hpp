// Scene files: TOML in sections with SI units, validated in one place.
// Every key has a schema entry (type, default, range, unit); `--set key=value` overrides any.
// Errors throw SceneError naming the file and line (or the flag), the key, and what was expected.
#pragma once
#include <map>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

#include "core/dem/contact_law.hpp"
#include "core/dem/size_distribution.hpp"
#include "core/step/simulation.hpp"

namespace fictio::io {

struct SceneError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

using NumberList = std::vector<double>;  // a TOML array of numbers (any length ≥ 1)
using SceneValue = std::variant<double, long long, bool, std::string, Vec3, NumberList>;

struct SceneEntry {
  SceneValue value;
  std::string origin;  // "file.toml:12", "--set", or "default"
};

// Particle species: each `[[bed.species]]` table (or `[bed.species.<j>]`) one, counted from 0,
// with its own keys bed.species.<j>.<leaf> (name, density, fraction, the contact law), unset
// taking bed.species.<leaf>'s value. None: one species of bed.particle_density.
// Large spheres: `[sphere]` is one, each `[[sphere]]` table (or `[sphere.<j>]`) one, counted
// from 0. Each sphere j has its own keys sphere.<j>.<leaf> (diameter, density, position, fixed,
// velocity, angular_velocity, place), set in its table or by `--set sphere.<j>.<leaf>=…`;
// unset, they take the value of sphere.<leaf>, every sphere's default.
struct Scene {
  std::string path;
  std::map<std::string, SceneEntry> entries;  // every schema key and each sphere's, resolved
  std::size_t sphere_count = 0;               // spheres 0 … sphere_count − 1
  std::size_t species_count = 0;  // [[bed.species]] tables: species 0 … species_count − 1
  SimulationConfig config;
};

// Loads a scene, applies `key=value` overrides in order, validates, derives the config.
Scene load_scene(const std::string& path, const std::vector<std::string>& overrides = {});

// Every known key, in schema order, as the validator knows it (what `fictio keys` lists).
struct KeyInfo {
  std::string key, unit, description;
  std::string type;           // "number", "integer", "bool", "string", "3 numbers", "numbers"
  std::string default_value;  // as TOML: 0.005, "steady", [0.15, 0.15, 0.6]
  std::string range;          // numbers the validator accepts: "> 0", "in [0, 1)"; "" any
  std::vector<std::string> choices;  // strings the validator accepts; empty: any
  std::string checked_elsewhere;     // words for a check made by a parser or across keys
  std::string inherits;              // unset: takes this key's value
};
std::vector<KeyInfo> scene_keys();
// Every key a loaded scene resolves: the schema's, each sphere's own keys (sphere.<j>.<leaf>,
// with their template's type, unit and words) after the sphere keys. What `fictio check` shows
// and a sweep member's scene.toml holds.
std::vector<KeyInfo> resolved_keys(const Scene& scene);
// "sphere.<j>.<leaf>" → "sphere.<leaf>" (and "bed.species.<j>.<leaf>" → "bed.species.<leaf>");
// "" for any other key.
std::string sphere_template_key(const std::string& key);

// A key's allowed values in words: its range or choices, then checked_elsewhere.
std::string allowed_in_words(const KeyInfo& k);

std::string format_value(const SceneValue& v);

// The bed's sizes (io/scene_species.cpp): bed.size_distribution.kind other than "single"?
bool has_size_distribution(const Scene& scene);
// bed.size_distribution.* (kind "single": bed.particle_diameter alone), checked.
dem::SizeDistribution scene_size_distribution(const Scene& scene);
// One [[bed.species]] table: its density, volume fraction of the bed's solids, and its own
// particle–particle law (unlike species meet by dem::mixed_law).
struct SpeciesConfig {
  std::string name;
  double density_kg_m3 = 2500.0, fraction = 1.0;
  dem::ContactLaw law;
};
// Every species (empty: none given, one of bed.particle_density), checked: fractions sum to 1,
// at most dem::kMaxSpecies, distinct names.
std::vector<SpeciesConfig> scene_species(const Scene& scene);

}  // namespace fictio::io
