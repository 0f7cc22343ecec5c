// The large spheres of a scene (io/scene.hpp): each sphere's own keys sphere.<j>.<leaf>,
// resolved into SphereConfig and checked (inside the box, free only in a DEM bed, no two
// overlapping where the scene fixes both places, place = "random" drawn from sphere.place_seed).
#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "io/scene_detail.hpp"

namespace fictio::io::detail {

namespace {
// Where a key was set and under which name: one sphere's key left unset names its template
// (the key the scene did set, or the default).
std::pair<std::string, std::string> set_at(const Scene& s, const std::string& key) {
  const SceneEntry& e = entry(s, key);
  const std::string inherited = "inherited from ";
  if (e.origin.rfind(inherited, 0) == 0) {
    const std::string from = e.origin.substr(inherited.size());
    return {entry(s, from).origin, from};
  }
  return {e.origin, key};
}
[[noreturn]] void fail_at(const Scene& s, const std::string& key, const std::string& what) {
  const auto [where, name] = set_at(s, key);
  fail(where, name, what);
}

}  // namespace

// The keys each sphere has of its own: sphere.<j>.<leaf>, unset taking sphere.<leaf>'s value.
const std::vector<std::string>& sphere_leaves() {
  static const std::vector<std::string> leaves = {
      "diameter", "density", "position", "fixed", "velocity", "angular_velocity", "place"};
  return leaves;
}

// "sphere.<j>" or "sphere.<j>.<leaf>" → j and the leaf ("" for the section); nullopt otherwise.
std::optional<std::size_t> sphere_index(const std::string& key, std::string* leaf) {
  if (key.rfind("sphere.", 0) != 0) return std::nullopt;
  const std::size_t dot = key.find('.', 7);
  const std::string digits = key.substr(7, dot == std::string::npos ? std::string::npos : dot - 7);
  if (digits.empty() || digits.size() > 6 ||
      !std::all_of(digits.begin(), digits.end(), [](char c) { return c >= '0' && c <= '9'; }))
    return std::nullopt;
  if (leaf) *leaf = dot == std::string::npos ? "" : key.substr(dot + 1);
  return std::size_t(std::stoul(digits));
}

// place = "random": x, y uniform in [r, L − r], drawn again while the sphere would overlap one
// placed on the bed surface before it (their x, y closer than the sum of their radii).
void draw_on_surface(const Scene& s, std::size_t j, const Vec3& box,
                     const std::vector<SphereConfig>& placed, std::mt19937_64& rng,
                     SphereConfig& sc) {
  const double r = 0.5 * sc.diameter_m;
  const std::string key = "sphere." + std::to_string(j) + ".place";
  if (2 * r > box[0] || 2 * r > box[1])
    fail_at(s, key,
            "sphere " + std::to_string(j) +
                " is wider than the box; expected a diameter of at most the box's x and y");
  std::uniform_real_distribution<double> x(r, box[0] - r), y(r, box[1] - r);
  for (int attempt = 0; attempt < 10000; ++attempt) {
    sc.position_m[0] = x(rng), sc.position_m[1] = y(rng);
    bool clear = true;
    for (const SphereConfig& o : placed) {
      const double dx = sc.position_m[0] - o.position_m[0], dy = sc.position_m[1] - o.position_m[1];
      const double reach = r + 0.5 * o.diameter_m;
      clear = clear && (!o.place_on_bed || dx * dx + dy * dy >= reach * reach);
    }
    if (clear) return;
  }
  fail_at(s, key,
          "no room on the bed surface for sphere " + std::to_string(j) +
              " clear of the spheres before it (10000 draws from sphere.place_seed)");
}

// The spheres, each from its own keys sphere.<j>.*: inside the box, free only in a DEM bed, and
// no two overlapping where the scene fixes both places (at their positions, or both on the
// bed surface: their x, y).
std::vector<SphereConfig> resolve_spheres(const Scene& s, const Vec3& box) {
  std::vector<SphereConfig> out;
  const bool dem_bed = str(s, "bed.kind") == "particles";  // DEM moves free spheres
  std::mt19937_64 rng(std::uint64_t(integer(s, "sphere.place_seed")));
  for (std::size_t j = 0; j < s.sphere_count; ++j) {
    const std::string p = "sphere." + std::to_string(j) + ".", name = "sphere " + std::to_string(j);
    SphereConfig sc;
    sc.diameter_m = num(s, p + "diameter");
    sc.density_kg_m3 = num(s, p + "density");
    sc.position_m = vec(s, p + "position");
    sc.fixed = flag(s, p + "fixed");
    sc.velocity_m_s = vec(s, p + "velocity");
    sc.angular_velocity_rad_s = vec(s, p + "angular_velocity");
    const std::string place = str(s, p + "place");
    sc.place_on_bed = place == "bed-surface" || (place == "random" && dem_bed);
    const double r = 0.5 * sc.diameter_m;
    if (place == "random" && dem_bed) draw_on_surface(s, j, box, out, rng, sc);
    for (int d = 0; d < 3; ++d)
      if (sc.position_m[d] - r < 0.0 || sc.position_m[d] + r > box[d]) {
        std::ostringstream o;
        o << "sphere outside the box (" << name << "): centre "
          << "xyz"[d] << " = " << sc.position_m[d] << " m with radius " << r << " m needs " << r
          << " <= "
          << "xyz"[d] << " <= " << box[d] - r << " m";
        fail_at(s, p + "position", o.str());
      }
    if (!sc.fixed && !dem_bed)
      fail_at(s, p + "fixed",
              "a free sphere needs a DEM bed (bed.kind = \"particles\", coupling.enabled = true); "
              "expected true");
    for (std::size_t i = 0; i < out.size(); ++i) {
      const SphereConfig& o = out[i];
      if (o.place_on_bed != sc.place_on_bed) continue;  // the bed's height is known at the run only
      double d2 = 0.0;
      for (int d = 0; d < (sc.place_on_bed ? 2 : 3); ++d)
        d2 += (sc.position_m[d] - o.position_m[d]) * (sc.position_m[d] - o.position_m[d]);
      const double reach = r + 0.5 * o.diameter_m;
      if (d2 < reach * reach) {
        std::ostringstream m;
        m << name << " overlaps sphere " << i << " at the start"
          << (sc.place_on_bed ? " (both rest on the bed surface)" : "") << ": centres "
          << std::sqrt(d2) << " m apart" << (sc.place_on_bed ? " in x, y" : "")
          << ", expected at least the sum of their radii, " << reach << " m";
        fail_at(s, p + "position", m.str());
      }
    }
    out.push_back(sc);
  }
  if (!out.empty() && str(s, "bed.kind") == "none" && !dem_bed)
    fail(entry(s, "bed.kind").origin, "bed.kind",
         "a sphere needs a bed: β inside it is set from the bed's particle diameter [Eq. 30]");
  return out;
}

}  // namespace fictio::io::detail
