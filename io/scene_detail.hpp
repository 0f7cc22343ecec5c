// Inside the scene reader (io/scene.cpp, io/scene_spheres.cpp): the accessors of resolved
// entries, the error every check throws, and each sphere's own keys.
#pragma once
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

// throws SceneError "WHERE: key 'KEY': WHAT"
[[noreturn]] void fail(const std::string& where, const std::string& key, const std::string& what);

// The keys each sphere has of its own: sphere.<j>.<leaf>, unset taking sphere.<leaf>'s value.
const std::vector<std::string>& sphere_leaves();
// "sphere.<j>" or "sphere.<j>.<leaf>" → j and the leaf ("" for the section); nullopt otherwise.
std::optional<std::size_t> sphere_index(const std::string& key, std::string* leaf = nullptr);
// The scene's spheres from their own keys, checked; errors name the key the scene set.
std::vector<SphereConfig> resolve_spheres(const Scene& s, const Vec3& box);

}  // namespace fictio::io::detail
