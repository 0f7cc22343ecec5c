// Inside the scene reader (io/scene.cpp, io/scene_spheres.cpp): the accessors of resolved
// entries, the error every check throws, and each sphere's own keys.
#pragma once
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "io/scene.hpp"

namespace fictio::io::detail {

inline const SceneEntry& entry(const Scene& s, const std::string& key) { return s.entries.at(key); }
inline double num(const Scene& s, const std::string& key) {
  return std::get<double>(entry(s, key).value);
}
inline long long integer(const Scene& s, const std::string& key) {
  return std::get<long long>(entry(s, key).value);
}
inline bool flag(const Scene& s, const std::string& key) {
  return std::get<bool>(entry(s, key).value);
}
inline const std::string& str(const Scene& s, const std::string& key) {
  return std::get<std::string>(entry(s, key).value);
}
inline Vec3 vec(const Scene& s, const std::string& key) {
  return std::get<Vec3>(entry(s, key).value);
}

enum class Type { Number, Integer, Bool, String, Vector, List };

// Allowed numbers of a key: the test and its words, made together so that the validator's
// message ("expected a value " + words) and `fictio keys` say the same.
struct Range {
  std::function<bool(double)> ok;  // empty: any number
  std::string words;               // "> 0", "in [0, 1)", ...
};

struct KeySpec {
  std::string key;
  Type type;
  SceneValue fallback;
  std::string unit, description;
  Range range = {};  // numbers, integers, each component of a vector
  std::vector<std::string> choices = {};
  // optional key without its own default: unset, it takes this key's resolved value
  std::string inherits = {};
};

// Every key of the scene schema (io/scene_schema.cpp): its type, default, unit, meaning, range.
const std::vector<KeySpec>& schema();
std::string number_text(double x);

// throws SceneError "WHERE: key 'KEY': WHAT"
[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& what);

// The keys each sphere has of its own: sphere.<j>.<leaf>, unset taking sphere.<leaf>'s value.
const std::vector<std::string>& sphere_leaves();
// "sphere.<j>" or "sphere.<j>.<leaf>" → j and the leaf ("" for the section); nullopt otherwise.
std::optional<std::size_t> sphere_index(const std::string& key, std::string* leaf = nullptr);
// The scene's spheres from their own keys, checked; errors name the key the scene set.
std::vector<SphereConfig> resolve_spheres(const Scene& s, const Vec3& box);

inline const std::string kSpeciesPrefix = "bed.species.";  // bed.species.<j>.<leaf>
// The keys each particle species has of its own: bed.species.<j>.<leaf> (io/scene_species.cpp).
const std::vector<std::string>& species_leaves();
// "bed.species.<j>" or "bed.species.<j>.<leaf>" → j and the leaf; nullopt otherwise.
std::optional<std::size_t> species_index(const std::string& key, std::string* leaf = nullptr);

}  // namespace fictio::io::detail
