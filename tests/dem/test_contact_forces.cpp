// The contact-force pass of a whole bed against the law applied pair by pair: the solver's
// kernel (batches of touching pairs, evaluated together, then added in order) must give every
// particle and the sphere the forces, torques and new tangential springs that linear_contact
// (contact_law.hpp) gives each contact of the neighbour list on its own.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "helpers.hpp"

using namespace fictio::dem;
using namespace fictio::dem::test;

namespace {
enum class Bed { Equal, TwoSizes, TwoSpecies, Periodic };

struct Reference {
  std::vector<V3> force, torque;
  V3 sphere_force;
  std::vector<F3> history;  // per list entry, after the pass
  std::size_t sliding = 0;  // particle pairs whose spring is capped at μ|F_n|
};

// Every entry of the neighbour list through linear_contact, as the law reads (docs/model.md §7).
Reference pair_by_pair(const DemState& st, const DemParameters& prm) {
  const ParticleStore& p = st.particles;
  const Domain& dm = prm.domain;
  const std::size_t N = p.size();
  Reference r{std::vector<V3>(N), std::vector<V3>(N), V3{}, st.list.history};
  const ContactLaw& lps = prm.laws(BodyKind::Particle, BodyKind::Sphere);
  for (std::size_t i = 0; i < N; ++i)
    for (std::uint32_t e = st.list.offset[i]; e < st.list.offset[i + 1]; ++e) {
      const std::uint32_t j = st.list.other[e];
      F3& h = r.history[e];
      const double ri = p.radius[i];
      if (is_particle(j)) {
        const V3 d = dm.separation(p.position[i], p.position[j]);
        const double R = ri + p.radius[j];
        if (norm2(d) >= R * R) {
          h = F3{};
          continue;
        }
        const double dist = norm(d), delta = R - dist;
        const V3 n = (1.0 / dist) * d;
        const double ai = ri - 0.5 * delta, aj = p.radius[j] - 0.5 * delta;
        const V3 vr = p.velocity[i] - p.velocity[j] - cross(ai * p.omega[i] + aj * p.omega[j], n);
        const ContactLaw& law = prm.laws.particle_pair(p.type[i], p.type[j]);
        const ContactForce c =
            linear_contact(law, n, delta, vr, 1.0 / (p.inv_mass[i] + p.inv_mass[j]), prm.dt_s, h);
        const V3 F = c.fn * n + c.ft;
        r.sliding += law.kt * norm(h.v()) >= (1.0 - 1e-6) * law.friction * std::abs(c.fn);
        r.force[i] += F, r.force[j] -= F;
        r.torque[i] -= ai * cross(n, c.ft), r.torque[j] -= aj * cross(n, c.ft);
      } else if (is_wall(j)) {
        const int w = int(j - kWallTag);
        const double gap = wall_gap(p.position[i], dm.box, w);
        if (gap >= ri) {
          h = F3{};
          continue;
        }
        const V3 n = wall_normal(w);
        const double delta = ri - gap, ai = ri - 0.5 * delta;
        const V3 vr = p.velocity[i] - ai * cross(p.omega[i], n);
        const ContactForce c = linear_contact(prm.walls[w].particle_law, n, delta, vr,
                                              1.0 / p.inv_mass[i], prm.dt_s, h);
        r.force[i] += c.fn * n + c.ft;
        r.torque[i] -= ai * cross(n, c.ft);
      } else {
        const SphereBody& b = st.spheres[j - kSphereTag];
        const V3 d = dm.separation(p.position[i], b.position);
        const double R = ri + b.radius;
        if (norm2(d) >= R * R) {
          h = F3{};
          continue;
        }
        const double dist = norm(d), delta = R - dist;
        const V3 n = (1.0 / dist) * d;
        const double ai = ri - 0.5 * delta, as = b.radius - 0.5 * delta;
        const V3 vr = p.velocity[i] - b.velocity - cross(ai * p.omega[i] + as * b.omega, n);
        const ContactForce c =
            linear_contact(lps, n, delta, vr, 1.0 / (p.inv_mass[i] + b.inv_mass()), prm.dt_s, h);
        const V3 F = c.fn * n + c.ft;
        r.force[i] += F, r.sphere_force -= F;
        r.torque[i] -= ai * cross(n, c.ft);
      }
    }
  return r;
}

double largest(const std::vector<V3>& a) {
  double m = 0.0;
  for (const V3& v : a) m = std::max(m, norm(v));
  return m;
}

// A solver's pass against the reference: the largest differences of force, torque and spring,
// the reference's largest of each, and its springs set (touching entries).
struct Differences {
  double df = 0.0, dt = 0.0, dh = 0.0, f_max = 0.0, t_max = 0.0, h_max = 0.0;
  std::size_t touching = 0;
};
Differences against(const DemSolver& solver, const Reference& ref) {
  const ParticleStore& got = solver.particles();
  Differences d;
  d.f_max = largest(ref.force), d.t_max = largest(ref.torque);
  for (std::size_t i = 0; i < got.size(); ++i) {
    d.df = std::max(d.df, norm(got.force[i] - ref.force[i]));
    d.dt = std::max(d.dt, norm(got.torque[i] - ref.torque[i]));
  }
  const auto& hist = solver.neighbours().history;
  REQUIRE(hist.size() == ref.history.size());
  for (std::size_t e = 0; e < hist.size(); ++e) {
    const V3 a = hist[e].v(), b = ref.history[e].v();
    d.dh = std::max(d.dh, norm(a - b));
    d.h_max = std::max(d.h_max, norm(b));
    d.touching += norm(b) > 0.0;
  }
  return d;
}
}  // namespace

TEST_SUITE("dem_contact_law") {
  // A bed rained into a box with a free sphere in it, stepped until it is dense and its
  // springs are loaded; then one more step's contact pass, by the solver and pair by pair.
  // The beds take each kernel: equal particles (the hoisted constants), two sizes, two species
  // (the law per pair), periodic in x and y (minimum image). A difference at rounding level
  // (the compiler fuses multiply-adds differently in the vector loop) is allowed: 1e-10 of the
  // largest force; a pair's force booked on the wrong particle would be of the force's size.
  TEST_CASE("a bed's contact forces, torques and springs equal the law applied pair by pair") {
    for (const Bed bed : {Bed::Equal, Bed::TwoSizes, Bed::TwoSpecies, Bed::Periodic}) {
      CAPTURE(int(bed));
      const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
      DemParameters prm = free_space(law, 7e-5, {0.035, 0.035, 0.08});
      prm.gravity = {0, 0, -9.81};
      prm.domain.walls = {true, true, true, true, true, false};
      if (bed == Bed::Periodic) {
        prm.domain.periodic = {true, true, false};
        prm.domain.walls = {false, false, false, false, true, false};
      }
      if (bed == Bed::TwoSpecies) {
        const ContactLaw soft = ContactLaw::from(400, 100, 0.5, 0.3);
        prm.laws.set_species(0, 0, law), prm.laws.set_species(1, 1, soft);
        prm.laws.set_species(0, 1, mixed_law(law, soft));
      }
      ParticleStore p = rain_loose(prm.domain.box, 2500, 5);
      for (std::size_t i = 0; i < p.size(); i += 3) {  // every third: 0.8 d, or species 1
        if (bed == Bed::TwoSizes) shrink(p, i);
        if (bed == Bed::TwoSpecies) p.type[i] = 1;
      }
      std::vector<SphereBody> spheres{
          SphereBody::make({0.0175, 0.0175, 0.012}, 2 * kD, 2500, false)};
      DemSolver s(prm, carved(p, spheres[0]), spheres);
      s.run(1200);
      s.kick_drift();
      s.search();
      const DemState before = s.state();
      const Reference ref = pair_by_pair(before, s.parameters());
      s.contact_forces();
      // The same pass in a second solver that continues from the state (a restart): it must
      // clear the springs of the contacts that separate, as the first does.
      DemSolver restarted(prm, carved(p, spheres[0]), spheres);
      restarted.restore(before);
      restarted.contact_forces();
      // contacts that open in this pass: the springs the kernel must clear
      std::size_t opened = 0;
      for (std::size_t e = 0; e < ref.history.size(); ++e) {
        const V3 a = before.list.history[e].v(), b = ref.history[e].v();
        opened += is_particle(before.list.other[e]) && norm(a) > 0.0 && norm(b) == 0.0;
      }
      MESSAGE(opened << " particle contacts open in the checked pass");
      CHECK(opened > 0);

      auto check = [&](const DemSolver* solver, const std::string& which) {
        CAPTURE(which);
        const ParticleStore& got = solver->particles();
        const auto [df, dt, dh, f_max, t_max, h_max, touching] = against(*solver, ref);
        const V3 fs = solver->spheres()[0].force;
        MESSAGE("largest force " << f_max << " N, difference " << df << " N; torque " << t_max
                                 << " N m, difference " << dt << "; springs " << touching << " ("
                                 << ref.sliding << " sliding pairs), difference " << dh << " m of "
                                 << h_max);
        CHECK(touching > got.size());  // a dense bed: most particles touch several others
        CHECK(ref.sliding > 0);        // both branches of the law ran
        CHECK(df <= 1e-10 * f_max);
        CHECK(dt <= 1e-10 * t_max);
        CHECK(dh <= 1e-6 * h_max);  // the springs are stored in single precision
        CHECK(norm(ref.sphere_force) > 0.0);
        CHECK(norm(fs - ref.sphere_force) <= 1e-10 * f_max);
      };
      check(&s, "the solver");
      check(&restarted, "a new solver restored from the state");
      // the same solver set back to the state (the same list, its spring bytes from the pass
      // since): they must be derived from the state's springs again
      s.restore(before);
      s.contact_forces();
      check(&s, "the solver restored from the state");
      // the kernel's prefetches (of the touching partners, of the bed ahead of their front) are
      // hints: every setting gives the first restored solver's pass to the bit
      for (const bool partners : {false, true})
        for (const bool stream : {false, true}) {
          CAPTURE(partners);
          CAPTURE(stream);
          DemSolver t(prm, carved(p, spheres[0]), spheres);
          t.restore(before);
          t.set_kernel_prefetch(partners, stream);
          t.contact_forces();
          CHECK(t.kernel_prefetch() == partners);
          CHECK(t.kernel_stream_prefetch() == stream);
          const ParticleStore &a = t.particles(), &b = restarted.particles();
          CHECK(std::equal(
              a.force.begin(), a.force.end(), b.force.begin(), b.force.end(),
              [](const V3& x, const V3& y) { return x.x == y.x && x.y == y.y && x.z == y.z; }));
          CHECK(std::equal(
              a.torque.begin(), a.torque.end(), b.torque.begin(), b.torque.end(),
              [](const V3& x, const V3& y) { return x.x == y.x && x.y == y.y && x.z == y.z; }));
          const auto &ha = t.neighbours().history, &hb = restarted.neighbours().history;
          REQUIRE(ha.size() == hb.size());
          CHECK(std::memcmp(ha.data(), hb.data(), ha.size() * sizeof(ha[0])) == 0);
          const SphereBody &sa = t.spheres()[0], &sb = restarted.spheres()[0];
          CHECK(std::memcmp(&sa.force, &sb.force, sizeof sa.force) == 0);
          CHECK(std::memcmp(&sa.torque, &sb.torque, sizeof sa.torque) == 0);
        }
    }
  }

  // A particle with more touching pairs than a whole batch holds (a large one among small ones):
  // a flush with no owner complete, the owner's sums carried over twice, and more than 16 of its
  // pairs appended in one go of pass 1 (their owner written in several runs). 300 small
  // particles on a shell around one of 10 radii, each overlapping it by 3 % of a small radius,
  // the small ones moving and the large one spinning (so that every pair has a tangential
  // part): the forces, torques and springs as the law gives each pair, as in the beds above.
  TEST_CASE("an owner with more touching pairs than a batch holds: the law applied pair by pair") {
    const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
    DemParameters prm = free_space(law, 7e-5, {0.06, 0.06, 0.06});
    // (in the middle of one of the 2 × 2 × 2 cells, which holds the whole shell: the large
    // particle, first in it, owns every pair)
    const V3 c{0.015, 0.015, 0.015};
    const double R = 10 * kR;
    ParticleStore p;
    p.add(c, R, kRho);
    p.omega[0] = {3.0, -2.0, 1.0};
    const int n = 300;
    for (int k = 0; k < n; ++k) {  // a Fibonacci lattice on the sphere of radius R + 0.97 r
      const double z = 1.0 - (2.0 * k + 1.0) / n, rho = std::sqrt(1.0 - z * z);
      const double phi = k * 2.399963229728653;  // the golden angle
      const V3 u{rho * std::cos(phi), rho * std::sin(phi), z};
      const std::size_t i = p.add(c + (R + 0.97 * kR) * u, kR, kRho);
      p.velocity[i] = {0.01 * std::cos(3.0 * k), 0.01 * std::sin(5.0 * k), -0.02 * u.z};
    }
    DemSolver s(prm, std::move(p));
    s.kick_drift();
    s.search();
    const DemState before = s.state();
    // the large particle's entries and its touching pairs: more than a batch (128) holds
    std::size_t most_entries = 0, most_touching = 0;
    for (std::size_t i = 0; i < before.particles.size(); ++i) {
      std::size_t touching = 0;
      for (std::uint32_t e = before.list.offset[i]; e < before.list.offset[i + 1]; ++e) {
        const std::uint32_t j = before.list.other[e];
        touching +=
            is_particle(j) && norm(before.particles.position[i] - before.particles.position[j]) <
                                  before.particles.radius[i] + before.particles.radius[j];
      }
      most_entries =
          std::max<std::size_t>(most_entries, before.list.offset[i + 1] - before.list.offset[i]);
      most_touching = std::max(most_touching, touching);
    }
    MESSAGE("an owner's most entries " << most_entries << ", most touching " << most_touching);
    REQUIRE(most_touching > 128);
    const Reference ref = pair_by_pair(before, s.parameters());
    std::vector<V3> first_force;  // the first setting's (the prefetches are hints: the same bits)
    for (const bool partners : {false, true})
      for (const bool stream : {false, true}) {
        CAPTURE(partners);
        CAPTURE(stream);
        DemSolver t(prm, before.particles);
        t.restore(before);
        t.set_kernel_prefetch(partners, stream);
        t.contact_forces();
        const ParticleStore& got = t.particles();
        if (first_force.empty()) first_force = got.force;
        CHECK(std::memcmp(first_force.data(), got.force.data(), got.size() * sizeof(V3)) == 0);
        const Differences d = against(t, ref);
        CHECK(d.f_max > 0.0);
        CHECK(d.t_max > 0.0);
        CHECK(d.df <= 1e-10 * d.f_max);
        CHECK(d.dt <= 1e-10 * d.t_max);
        CHECK(d.dh <= 1e-6 * d.h_max);  // the springs are stored in single precision
      }
  }

  // A spring placed on a listed pair that does not touch (a bed file may hold one) is cleared by
  // the next force pass, as on any pair that separates; the kernel's per-entry "spring set"
  // bytes must know of it (they are derived again after springs are placed).
  TEST_CASE("a placed spring on a pair apart is cleared by the next pass") {
    const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
    DemParameters prm = free_space(law, 7e-5, {0.02, 0.02, 0.02});
    ParticleStore p;
    p.add({0.008, 0.01, 0.01}, kR, kRho);
    p.add({0.008 + 2 * kR + 0.2 * kR, 0.01, 0.01}, kR, kRho);  // apart by 0.1 d: in the list
    DemSolver s(prm, std::move(p));
    REQUIRE(s.neighbours().other.size() >= 1);
    const std::vector<ContactHistory> record = {{0, 1, {1e-5f, 0.f, 0.f}}};
    REQUIRE(s.set_contact_histories(record) == 1);
    CHECK(s.contact_histories().size() == 1);  // placed as recorded
    s.step();
    CHECK(s.contact_histories().empty());
    for (const F3& h : s.neighbours().history) CHECK((h.x == 0.f && h.y == 0.f && h.z == 0.f));
  }

  // A wall's normal never turns: its spring, once written, lies in the wall's plane, and the
  // kernel skips the rotation, which would return it unchanged. A spring placed with a normal
  // part (a bed file may hold one) is still rotated as the law says: the new spring, force and
  // torque equal linear_contact's on the floor to rounding, the spring's normal part is 0 (the
  // hoisted-constant kernel and, with a second size far off, the general one).
  TEST_CASE("a placed wall spring with a normal part is rotated into the wall's plane") {
    for (const bool two_sizes : {false, true}) {
      CAPTURE(two_sizes);
      const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
      DemParameters prm = free_space(law, 7e-5, {0.02, 0.02, 0.02});
      prm.domain.walls = {false, false, false, false, true, false};
      ParticleStore p;
      p.add({0.01, 0.01, 0.97 * kR}, kR, kRho);  // on the floor z0, overlapping by 0.03 r
      p.velocity[0] = {0.02, -0.01, -0.003};
      p.omega[0] = {1.0, 2.0, -0.5};
      if (two_sizes) p.add({0.004, 0.004, 0.015}, 0.8 * kR, kRho);
      DemSolver s(prm, std::move(p));
      const F3 placed{3e-6f, -1e-6f, 2e-6f};  // 2e-6 m along the wall's normal
      REQUIRE(s.set_contact_histories({{0, kWallTag + 4, placed}}) == 1);
      s.kick_drift();
      s.search();
      const DemState before = s.state();
      std::size_t i = 0;
      while (before.particles.id[i] != 0) ++i;
      std::size_t e = before.list.offset[i];
      while (e < before.list.offset[i + 1] && before.list.other[e] != kWallTag + 4) ++e;
      REQUIRE(e < before.list.offset[i + 1]);
      CHECK(before.list.history[e].z == placed.z);  // still as placed before the pass
      s.contact_forces();
      // the law on the floor: n = e_z, overlap r − z, the contact point's relative velocity
      const ParticleStore& q = before.particles;
      const V3 n{0, 0, 1};
      const double delta = q.radius[i] - q.position[i].z, ai = q.radius[i] - 0.5 * delta;
      const V3 vr = q.velocity[i] - ai * cross(q.omega[i], n);
      F3 spring = before.list.history[e];
      const ContactForce c = linear_contact(law, n, delta, vr, 1.0 / q.inv_mass[i], 7e-5, spring);
      // rotated into the wall's plane (exactly: r_z = ξ_z − ξ_z), the rest as the law's to a
      // float's rounding (the compiler may fuse the products differently in the two places)
      const F3 got = s.neighbours().history[e];
      CHECK(spring.z == 0.f);
      CHECK(got.z == 0.f);
      CHECK(std::abs(got.x - spring.x) <= 1e-6f * std::abs(spring.x));
      CHECK(std::abs(got.y - spring.y) <= 1e-6f * std::abs(spring.y));
      // (the force and torque to rounding: the compiler may fuse their products differently)
      const V3 F = c.fn * n + c.ft, T = -(ai * cross(n, c.ft));
      CHECK(norm(s.particles().force[i] - F) <= 1e-12 * norm(F));
      CHECK(norm(s.particles().torque[i] - T) <= 1e-12 * norm(T));
      CHECK(std::abs(c.ft.z) < 1e-12 * norm(c.ft));  // the spring's force in the wall's plane
    }
  }
}
