#include "io/checkpoint.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <type_traits>

#include "io/fnv1a.hpp"
#include "io/program.hpp"

namespace fictio::io {

static_assert(std::endian::native == std::endian::little, "checkpoints are little-endian");
static_assert(sizeof(dem::V3) == 24 && sizeof(dem::F3) == 12, "V3, F3 without padding");

namespace {
constexpr const char* kMagic = "fictio-checkpoint";
constexpr int kVersion = 2;  // 2: step records with the bed surface and bubble fraction
constexpr std::string_view kSumTag = "FCHKSUM ";

// The body: sections of tagged, sized payloads, streamed to the file through a 1 MiB buffer
// with the checksum kept as it goes (no copy of the whole file in memory). A section's size is
// counted first by running its body without writing.
class Out {
 public:
  Out(int fd, std::string path) : fd_(fd), path_(std::move(path)) { buf_.reserve(kBuffer); }
  void bytes(const char* p, std::size_t n) {
    if (n == 0) return;  // (an empty vector's data() may be null)
    if (counting_) {
      count_ += n;
      return;
    }
    hash_.add(std::string_view(p, n));
    if (buf_.size() + n > kBuffer) flush();
    if (n >= kBuffer)
      put(p, n);
    else
      buf_.append(p, n);
  }
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    bytes(reinterpret_cast<const char*>(&v), sizeof v);
  }
  void f64(double v) { pod(v); }
  void i64(long long v) { pod(std::int64_t(v)); }
  void u8(bool v) { pod(std::uint8_t(v)); }
  void v3(const dem::V3& v) { f64(v.x), f64(v.y), f64(v.z); }
  template <class T>
  void vec(const std::vector<T>& v) {
    pod(std::uint64_t(v.size()));  // (V3, F3: no padding, asserted above)
    bytes(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  void raw(std::string_view s) { bytes(s.data(), s.size()); }
  void str(std::string_view s) {
    pod(std::uint64_t(s.size()));
    bytes(s.data(), s.size());
  }
  template <class F>
  void section(const char (&tag)[5], F&& body) {
    counting_ = true, count_ = 0;
    body();
    counting_ = false;
    bytes(tag, 4);
    pod(std::uint64_t(count_));
    body();
  }
  // The trailer (its hash not hashed), then everything to the file.
  void finish() {
    bytes(kSumTag.data(), kSumTag.size());
    const std::uint64_t h = hash_.value;
    buf_.append(reinterpret_cast<const char*>(&h), 8);
    flush();
  }

 private:
  static constexpr std::size_t kBuffer = 1 << 20;
  void flush() {
    put(buf_.data(), buf_.size());
    buf_.clear();
  }
  void put(const char* p, std::size_t n) {
    while (n > 0) {
      const ssize_t w = ::write(fd_, p, n);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0)
        throw std::runtime_error("cannot write checkpoint " + path_ + ": " +
                                 std::strerror(w < 0 ? errno : ENOSPC));
      p += w, n -= std::size_t(w);
    }
  }
  int fd_;
  std::string path_, buf_;
  Fnv1a hash_;
  std::uint64_t count_ = 0;
  bool counting_ = false;
};

class In {
 public:
  In(std::string_view b, std::size_t at, std::string name)
      : b_(b), at_(at), name_(std::move(name)) {}
  [[noreturn]] void fail(const std::string& what) const {
    throw CheckpointError(name_ + ": " + what + " (section " + section_ + ", byte " +
                          std::to_string(at_) + "); not a checkpoint this build can read");
  }
  void need(std::uint64_t n) const {
    if (n > end_ - at_)
      fail("truncated: " + std::to_string(n) + " bytes expected, " + std::to_string(end_ - at_) +
           " left");
  }
  template <class T>
  T pod() {
    need(sizeof(T));
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof v);
    at_ += sizeof v;
    return v;
  }
  double f64() { return pod<double>(); }
  long long i64() { return pod<std::int64_t>(); }
  bool u8() {
    const auto v = pod<std::uint8_t>();
    if (v > 1) fail("a flag is " + std::to_string(v) + ", not 0 or 1");
    return v == 1;
  }
  dem::V3 v3() {
    const double x = f64(), y = f64(), z = f64();
    return {x, y, z};
  }
  template <class T>
  std::vector<T> vec() {
    const auto n = pod<std::uint64_t>();
    if (n > (end_ - at_) / sizeof(T))
      fail("truncated: an array of " + std::to_string(n) + " items");
    std::vector<T> v(n);
    if (n > 0) {  // (an empty vector's data() may be null: no memcpy from or to it; V3 and F3
                  // have no padding, asserted above)
      std::memcpy(static_cast<void*>(v.data()), b_.data() + at_, n * sizeof(T));
      at_ += n * sizeof(T);
    }
    return v;
  }
  std::string str() {
    const auto n = pod<std::uint64_t>();
    need(n);
    std::string s(b_.substr(at_, n));
    at_ += n;
    return s;
  }
  template <class F>
  void section(const char (&tag)[5], F&& body) {
    section_ = tag;
    end_ = b_.size();
    need(12);
    if (b_.substr(at_, 4) != std::string_view(tag, 4))
      fail("expected section " + std::string(tag) + ", found \"" + printable(b_.substr(at_, 4)) +
           "\"");
    at_ += 4;
    const auto n = pod<std::uint64_t>();
    need(n);
    end_ = at_ + n;
    body();
    if (at_ != end_) fail(std::to_string(end_ - at_) + " bytes left over in the section");
    end_ = b_.size();
  }
  std::size_t at() const { return at_; }
  static std::string printable(std::string_view s) {
    std::string o;
    for (char c : s) o += (c >= 32 && c < 127) ? c : '?';
    return o;
  }

 private:
  std::string_view b_;
  std::size_t at_ = 0, end_ = 0;
  std::string name_, section_ = "header";
};

void put_row(Out& o, const StepRecord& r) {
  o.i64(r.step), o.f64(r.time_s), o.str(r.phase), o.f64(r.superficial_velocity_m_s),
      o.f64(r.inlet_pressure_Pa), o.f64(r.continuity_residual), o.i64(r.outer_iterations),
      o.f64(r.kinetic_energy_J), o.f64(r.min_void_fraction), o.f64(r.bed_surface_m),
      o.f64(r.bubble_fraction);
  o.pod(std::uint64_t(r.spheres.size()));
  for (const SphereState& s : r.spheres)
    o.v3(s.position), o.v3(s.velocity), o.v3(s.omega), o.v3(s.fluid_force), o.v3(s.fluid_torque),
        o.v3(s.contact_force), o.f64(s.weight_N);
}

StepRecord get_row(In& in) {
  StepRecord r;
  r.step = in.i64(), r.time_s = in.f64(), r.phase = in.str();
  r.superficial_velocity_m_s = in.f64(), r.inlet_pressure_Pa = in.f64();
  r.continuity_residual = in.f64(), r.outer_iterations = int(in.i64());
  r.kinetic_energy_J = in.f64(), r.min_void_fraction = in.f64();
  r.bed_surface_m = in.f64(), r.bubble_fraction = in.f64();
  const auto n = in.pod<std::uint64_t>();
  if (n > (1u << 16)) in.fail("a step record of " + std::to_string(n) + " spheres");
  for (std::uint64_t s = 0; s < n; ++s) {
    SphereState st;
    st.position = in.v3(), st.velocity = in.v3(), st.omega = in.v3();
    st.fluid_force = in.v3(), st.fluid_torque = in.v3(), st.contact_force = in.v3();
    st.weight_N = in.f64();
    r.spheres.push_back(st);
  }
  return r;
}

void put_sphere(Out& o, const dem::SphereBody& s) {
  o.v3(s.position), o.v3(s.velocity), o.v3(s.omega), o.v3(s.force), o.v3(s.torque),
      o.v3(s.external_force), o.v3(s.external_torque), o.f64(s.radius), o.f64(s.mass),
      o.f64(s.inertia), o.u8(s.fixed);
}

dem::SphereBody get_sphere(In& in) {
  dem::SphereBody s;
  s.position = in.v3(), s.velocity = in.v3(), s.omega = in.v3(), s.force = in.v3();
  s.torque = in.v3(), s.external_force = in.v3(), s.external_torque = in.v3();
  s.radius = in.f64(), s.mass = in.f64(), s.inertia = in.f64(), s.fixed = in.u8();
  return s;
}

std::string header(const CoupledState& st) {
  std::ostringstream h;
  h.precision(17);
  h << kMagic << ' ' << kVersion << "\nstep " << st.steps << "\ntime_s " << st.time_s
    << "\nparticles " << st.dem.particles.size() << "\nspheres " << st.dem.spheres.size()
    << "\ncells " << st.void_fraction.size() << "\nprogram " << version_line() << "\ndata\n";
  return h.str();
}

// Sizes and indices the solver trusts (the DEM and the gas check theirs again on restore).
void check_consistent(const In& in, const CoupledState& s) {
  if (const std::string bad = s.dem.inconsistency(); !bad.empty()) in.fail(bad);
}
}  // namespace

namespace {
void write_body(Out&& o, const CoupledState& st, const RunProgress& run) {
  o.raw(header(st));
  const dem::DemState& d = st.dem;
  const dem::ParticleStore& p = d.particles;
  o.section("DEMP", [&] {
    o.vec(p.position), o.vec(p.velocity), o.vec(p.omega), o.vec(p.force), o.vec(p.torque);
    o.vec(p.radius), o.vec(p.inv_mass), o.vec(p.inv_inertia), o.vec(p.type), o.vec(p.id);
    o.vec(p.external_force);
  });
  o.section("DEMS", [&] {
    o.pod(std::uint64_t(d.spheres.size()));
    for (const auto& s : d.spheres) put_sphere(o, s);
  });
  o.section("DEML", [&] {
    o.vec(d.list.offset), o.vec(d.list.other), o.vec(d.list.history), o.vec(d.list.layer_start);
    o.vec(d.list.row_start), o.i64(d.list.rows_per_layer);
    o.vec(d.x_ref), o.vec(d.sphere_x_ref), o.vec(d.ss_history), o.vec(d.sw_history);
    o.u8(d.need_rebuild), o.f64(d.time_s);
    o.i64(d.steps), o.i64(d.rebuilds);
  });
  const GasState& g = st.gas;
  o.section("GAS ", [&] {
    o.vec(g.pressure_Pa), o.vec(g.void_fraction_old_step), o.vec(g.pressure_old_step);
    o.vec(g.pressure_prev), o.vec(g.pressure_correction), o.vec(g.mass_imbalance);
    for (int k = 0; k < 3; ++k)
      o.vec(g.velocity[k]), o.vec(g.velocity_prev[k]), o.vec(g.velocity_old_step[k]),
          o.vec(g.coef[k]), o.vec(g.void_fraction_face[k]), o.vec(g.mass_flux[k]);
    o.f64(st.gas_reference_mass_flux), o.f64(st.superficial_velocity_m_s);
  });
  o.section("STEP", [&] {
    o.vec(st.void_fraction), o.f64(st.time_s), o.f64(st.settle_start_s), o.i64(st.steps);
    o.u8(st.settled), o.f64(st.clip.last_share), o.f64(st.clip.max_share);
    o.f64(st.clip.share_sum), o.v3(st.exchange.gas_gain), o.v3(st.exchange.solids_gain);
    o.v3(st.exchange.boundary_gain), o.f64(st.initial_bed_height_m);
    o.f64(st.initial_bulk_density_kg_m3);
  });
  o.section("ROWS", [&] {
    o.pod(std::uint64_t(run.rows.size()));
    for (const StepRecord& r : run.rows) put_row(o, r);
  });
  o.section("RUN ", [&] {
    o.i64(run.next_snapshot), o.f64(run.next_output_s);
    o.pod(std::uint64_t(run.collections.size()));
    for (const auto& [name, entries] : run.collections) {
      o.str(name), o.pod(std::uint64_t(entries.size()));
      for (const auto& [t, file] : entries) o.f64(t), o.str(file);
    }
    o.str(run.bed_source), o.f64(run.pack_s), o.f64(run.solids_volume_start_m3);
    o.f64(run.wall_time_s), o.f64(run.output_s), o.f64(run.max_exchange_N);
    o.f64(run.max_exchange_imbalance_N), o.i64((long long)run.particles_carved);
    o.vec(run.sphere_start_m);
    for (const auto* list : {&run.sphere_place, &run.restarts}) {
      o.pod(std::uint64_t(list->size()));
      for (const auto& s : *list) o.str(s);
    }
    o.str(run.scene_text);
  });
  o.finish();
}
}  // namespace

void write_checkpoint(const std::string& path, const CoupledState& st, const RunProgress& run) {
  // temporary file, fsync, rename, fsync of the folder
  const std::string tmp = path + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0)
    throw std::runtime_error("cannot write checkpoint " + path + ": " + std::strerror(errno));
  try {
    write_body(Out(fd, path), st, run);
  } catch (...) {
    ::close(fd), std::remove(tmp.c_str());
    throw;
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw std::runtime_error("cannot write checkpoint " + path + ": " + why);
  }
  std::filesystem::rename(tmp, path);
  const auto parent = std::filesystem::path(path).parent_path();
  const int dfd = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dfd >= 0) ::fsync(dfd), ::close(dfd);
}

Checkpoint parse_checkpoint(std::string_view b, const std::string& name, bool verify_checksum) {
  // the header: magic and version first, so that a wrong file says what it is not
  const std::string magic_line = std::string(kMagic) + " ";
  if (b.substr(0, magic_line.size()) != magic_line)
    throw CheckpointError(name + ": not a fictio checkpoint (it does not begin with \"" +
                          magic_line + "N\")");
  const std::size_t eol = b.find('\n');
  if (eol == std::string_view::npos || eol > 64) throw CheckpointError(name + ": header truncated");
  const std::string version(b.substr(magic_line.size(), eol - magic_line.size()));
  if (version != std::to_string(kVersion))
    throw CheckpointError(name + ": checkpoint format version \"" + In::printable(version) +
                          "\"; this build reads version " + std::to_string(kVersion));
  const std::size_t data = b.find("\ndata\n");
  if (data == std::string_view::npos || data > 4096)
    throw CheckpointError(name + ": header truncated (no \"data\" line)");
  if (b.size() < data + 6 + kSumTag.size() + 8)
    throw CheckpointError(name + ": truncated (" + std::to_string(b.size()) + " bytes)");
  const std::size_t sum_at = b.size() - 8 - kSumTag.size();
  std::uint64_t sum;
  std::memcpy(&sum, b.data() + b.size() - 8, 8);
  if (b.substr(sum_at, kSumTag.size()) != kSumTag ||
      (verify_checksum && fnv1a(b.substr(0, b.size() - 8)) != sum))
    throw CheckpointError(name + ": checksum mismatch (" + std::to_string(b.size()) +
                          " bytes): the file is truncated or damaged");

  In in(b.substr(0, sum_at), data + 6, name);
  Checkpoint c;
  CoupledState& st = c.state;
  dem::DemState& d = st.dem;
  dem::ParticleStore& p = d.particles;
  in.section("DEMP", [&] {
    p.position = in.vec<dem::V3>(), p.velocity = in.vec<dem::V3>(), p.omega = in.vec<dem::V3>();
    p.force = in.vec<dem::V3>(), p.torque = in.vec<dem::V3>(), p.radius = in.vec<double>();
    p.inv_mass = in.vec<double>(), p.inv_inertia = in.vec<double>();
    p.type = in.vec<std::uint8_t>(), p.id = in.vec<std::uint32_t>();
    p.external_force = in.vec<dem::V3>();
  });
  in.section("DEMS", [&] {
    const auto n = in.pod<std::uint64_t>();
    in.need(std::min<std::uint64_t>(n, 1 << 20) * 193);
    for (std::uint64_t s = 0; s < n; ++s) d.spheres.push_back(get_sphere(in));
  });
  in.section("DEML", [&] {
    d.list.offset = in.vec<std::uint32_t>(), d.list.other = in.vec<std::uint32_t>();
    d.list.history = in.vec<dem::F3>(), d.list.layer_start = in.vec<std::uint32_t>();
    d.list.row_start = in.vec<std::uint32_t>(), d.list.rows_per_layer = int(in.i64());
    d.x_ref = in.vec<dem::V3>(), d.sphere_x_ref = in.vec<dem::V3>();
    d.ss_history = in.vec<dem::F3>(), d.sw_history = in.vec<dem::F3>();
    d.need_rebuild = in.u8();
    d.time_s = in.f64(), d.steps = in.i64(), d.rebuilds = in.i64();
  });
  GasState& g = st.gas;
  in.section("GAS ", [&] {
    g.pressure_Pa = in.vec<double>(), g.void_fraction_old_step = in.vec<double>();
    g.pressure_old_step = in.vec<double>(), g.pressure_prev = in.vec<double>();
    g.pressure_correction = in.vec<double>(), g.mass_imbalance = in.vec<double>();
    for (int k = 0; k < 3; ++k) {
      g.velocity[k] = in.vec<double>(), g.velocity_prev[k] = in.vec<double>();
      g.velocity_old_step[k] = in.vec<double>(), g.coef[k] = in.vec<double>();
      g.void_fraction_face[k] = in.vec<double>(), g.mass_flux[k] = in.vec<double>();
    }
    st.gas_reference_mass_flux = in.f64(), st.superficial_velocity_m_s = in.f64();
  });
  in.section("STEP", [&] {
    st.void_fraction = in.vec<double>(), st.time_s = in.f64(), st.settle_start_s = in.f64();
    st.steps = in.i64(), st.settled = in.u8();
    st.clip.last_share = in.f64(), st.clip.max_share = in.f64(), st.clip.share_sum = in.f64();
    st.exchange.gas_gain = in.v3(), st.exchange.solids_gain = in.v3();
    st.exchange.boundary_gain = in.v3();
    st.initial_bed_height_m = in.f64(), st.initial_bulk_density_kg_m3 = in.f64();
  });
  RunProgress& run = c.run;
  in.section("ROWS", [&] {
    const auto n = in.pod<std::uint64_t>();
    in.need(std::min<std::uint64_t>(n, 1 << 24) * 80);
    run.rows.reserve(n);
    for (std::uint64_t r = 0; r < n; ++r) run.rows.push_back(get_row(in));
  });
  in.section("RUN ", [&] {
    run.next_snapshot = int(in.i64()), run.next_output_s = in.f64();
    const auto n = in.pod<std::uint64_t>();
    in.need(std::min<std::uint64_t>(n, 1 << 10) * 16);
    for (std::uint64_t k = 0; k < n; ++k) {
      std::string cname = in.str();
      PvdEntries e;
      const auto m = in.pod<std::uint64_t>();
      in.need(std::min<std::uint64_t>(m, 1 << 24) * 16);
      for (std::uint64_t j = 0; j < m; ++j) {
        const double t = in.f64();
        e.emplace_back(t, in.str());
      }
      run.collections.emplace_back(std::move(cname), std::move(e));
    }
    run.bed_source = in.str(), run.pack_s = in.f64(), run.solids_volume_start_m3 = in.f64();
    run.wall_time_s = in.f64(), run.output_s = in.f64(), run.max_exchange_N = in.f64();
    run.max_exchange_imbalance_N = in.f64(), run.particles_carved = std::size_t(in.i64());
    run.sphere_start_m = in.vec<dem::V3>();
    for (auto* list : {&run.sphere_place, &run.restarts}) {
      const auto m = in.pod<std::uint64_t>();
      in.need(std::min<std::uint64_t>(m, 1 << 20) * 8);
      for (std::uint64_t j = 0; j < m; ++j) list->push_back(in.str());
    }
    run.scene_text = in.str();
  });
  if (in.at() != sum_at) in.fail("bytes after the last section");
  check_consistent(in, st);
  return c;
}

Checkpoint read_checkpoint(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw CheckpointError(path + ": cannot be read");
  std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  if (f.bad()) throw CheckpointError(path + ": read failed");
  return parse_checkpoint(bytes, path);
}

std::string restart_scene_text(const Scene& scene) {
  auto may_change = [](const std::string& k) {
    for (const char* p : {"output.", "checkpoint.", "guard."})
      if (k.starts_with(p)) return true;
    for (const char* p : {"run.end_time", "phases.fluidize", "phases.settle",
                          "phases.settle_kinetic_energy", "bed.pack_cache"})
      if (k == p) return true;
    return false;
  };
  std::string text;
  for (const auto& [key, entry] : scene.entries)  // a std::map: sorted
    if (!may_change(key)) text += key + " = " + format_value(entry.value) + "\n";
  return text;
}

std::vector<std::string> changed_keys(const std::string& saved, const std::string& now) {
  auto lines = [](const std::string& t) {
    std::map<std::string, std::string> m;
    std::istringstream in(t);
    for (std::string l; std::getline(in, l);) {
      const auto eq = l.find(" = ");
      if (eq != std::string::npos) m[l.substr(0, eq)] = l.substr(eq + 3);
    }
    return m;
  };
  const auto a = lines(saved), b = lines(now);
  std::vector<std::string> out;
  for (const auto& [k, v] : a) {
    const auto it = b.find(k);
    if (it == b.end())
      out.push_back(k + ": " + v + " → (not in the scene)");
    else if (it->second != v)
      out.push_back(k + ": " + v + " → " + it->second);
  }
  for (const auto& [k, v] : b)
    if (!a.count(k)) out.push_back(k + ": (not in the checkpoint's scene) → " + v);
  return out;
}

std::string checkpoint_path(const std::string& run_dir, long step) {
  char name[48];
  std::snprintf(name, sizeof name, "/checkpoints/checkpoint_%09ld.fchk", step);
  return run_dir + name;
}

std::vector<std::string> list_checkpoints(const std::string& run_dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(run_dir + "/checkpoints", ec)) {
    const std::string n = e.path().filename().string();
    if (n.starts_with("checkpoint_") && n.ends_with(".fchk") && e.is_regular_file())
      found.push_back(e.path().string());
  }
  std::sort(found.rbegin(), found.rend());  // fixed-width step numbers: newest first
  return found;
}

void prune_checkpoints(const std::string& run_dir, int keep) {
  const auto all = list_checkpoints(run_dir);
  for (std::size_t k = std::size_t(std::max(keep, 1)); k < all.size(); ++k)
    std::filesystem::remove(all[k]);
}

}  // namespace fictio::io
