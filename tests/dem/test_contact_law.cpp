// Binary collisions against the linear spring–dash-pot solution [docs/model.md §7].
#include <doctest/doctest.h>

#include <cmath>

#include "core/dem/contact_law.hpp"
#include "helpers.hpp"
#include "tests/relative.hpp"

using namespace fictio::dem;
using fictio::test::relative;
using namespace fictio::dem::test;

TEST_SUITE("dem_contact_law") {
  TEST_CASE("damping from restitution and the contact time") {
    const ContactLaw l = ContactLaw::from(800, 200, 0.9, 0.5);
    const double m = particle_mass() / 2.0;
    // the LIGGGHTS deck's gamman per unit m_eff for pairs: 671.9 1/s
    CHECK(l.damping(m) / m == relative(671.9, 1e-3));
    const double g = l.damping(m) / (2 * m);
    CHECK(std::exp(-g * l.contact_time(m)) == relative(0.9, 1e-12));
    CHECK(ContactLaw::from(800, 200, 1.0, 0.0).damping(m) == 0.0);
    CHECK_THROWS(ContactLaw::from(800, 200, 0.0, 0.5));
    CHECK_THROWS(ContactLaw::from(-1, 200, 0.5, 0.5));
  }
  TEST_CASE("the table is symmetric") {
    ContactTable t;
    t.set(BodyKind::Particle, BodyKind::Sphere, ContactLaw::from(1000, 10, 0.5, 0.3));
    CHECK(t(BodyKind::Sphere, BodyKind::Particle).kn == 1000);
    CHECK(t(BodyKind::Particle, BodyKind::Particle).kn == 800);
  }
  TEST_CASE("history is rotated into the contact plane and capped at mu Fn") {
    const ContactLaw l = ContactLaw::from(800, 200, 1.0, 0.5);
    F3 h{1e-5f, 0.f, 1e-5f};
    const V3 n{0, 0, 1};
    ContactForce c = linear_contact(l, n, 1e-5, {0, 0, 0}, 1e-5, 1e-6, h);
    CHECK(h.z == doctest::Approx(0.0).epsilon(1e-12));
    // |ξ| kept (1.414e-5) unless capped: k_t |ξ| = 2.8e-3 N ≤ μ k_n δ = 4e-3 N
    CHECK(std::hypot(h.x, h.y) == relative(std::sqrt(2.0) * 1e-5, 1e-5));
    h = F3{1e-3f, 0.f, 0.f};
    c = linear_contact(l, n, 1e-5, {0, 0, 0}, 1e-5, 1e-6, h);
    CHECK(norm(c.ft) == relative(0.5 * 800 * 1e-5, 1e-6));
  }
}

namespace {
struct Outcome {
  double e;           // measured restitution
  double duration_s;  // steps in contact × Δt
  double expected_duration_s;
};

// Two bodies approaching head-on along x at ±v0 (or a particle onto the wall x0).
enum class Pair { ParticleParticle, ParticleWall, ParticleSphere, ParticleFixedSphere };

Outcome collide(Pair kind, double e, double dt_fraction, double dt_fixed = 0.0,
                double clear = 1e-4) {
  const ContactLaw law = ContactLaw::from(800, 200, e, 0.5);
  const double m = particle_mass(), v0 = 0.1;
  const double Rs = 20 * kR;
  const double ms = kRho * 4.0 / 3.0 * 3.14159265358979323846 * Rs * Rs * Rs;
  const double meff = kind == Pair::ParticleParticle ? m / 2
                      : kind == Pair::ParticleSphere ? m * ms / (m + ms)
                                                     : m;
  const double dt = dt_fixed > 0 ? dt_fixed : law.contact_time(meff) * dt_fraction;
  DemParameters prm = free_space(law, dt, {0.1, 0.1, 0.1});
  ParticleStore p;
  std::vector<SphereBody> spheres;
  const double y = 0.05, z = 0.05;
  switch (kind) {
    case Pair::ParticleParticle:
      p.add({0.05 - kR - clear, y, z}, kR, kRho, {v0, 0, 0});
      p.add({0.05 + kR + clear, y, z}, kR, kRho, {-v0, 0, 0});
      break;
    case Pair::ParticleWall:
      prm.domain.walls[0] = true;
      p.add({kR + clear, y, z}, kR, kRho, {-v0, 0, 0});
      break;
    case Pair::ParticleSphere:
    case Pair::ParticleFixedSphere: {
      const bool fixed = kind == Pair::ParticleFixedSphere;
      p.add({0.05 - Rs - kR - clear, y, z}, kR, kRho, {v0, 0, 0});
      spheres.push_back(SphereBody::make({0.05, y, z}, Rs, kRho, fixed));
      if (!fixed) spheres[0].velocity = {-v0 * m / ms, 0, 0};  // zero total momentum
      break;
    }
  }
  DemSolver s(prm, std::move(p), std::move(spheres));
  auto gap = [&] {
    const auto& q = s.particles();
    switch (kind) {
      case Pair::ParticleParticle:
        return norm(q.position[1] - q.position[0]) - 2 * kR;
      case Pair::ParticleWall:
        return q.position[0].x - kR;
      default:
        return norm(s.spheres()[0].position - q.position[0]) - kR - Rs;
    }
  };
  auto rel_v = [&] {
    const auto& q = s.particles();
    switch (kind) {
      case Pair::ParticleParticle:
        return q.velocity[1].x - q.velocity[0].x;
      case Pair::ParticleWall:
        return q.velocity[0].x;
      default:
        return s.spheres()[0].velocity.x - q.velocity[0].x;
    }
  };
  const double before = std::abs(rel_v());
  long in_contact = 0;
  bool touched = false;
  for (long k = 0; k < 2000000; ++k) {
    s.step();
    if (gap() < 0)
      ++in_contact, touched = true;
    else if (touched)
      break;
  }
  REQUIRE(touched);
  return {rel_v() / before, in_contact * dt, law.contact_time(meff)};
}
}  // namespace

TEST_SUITE("dem_collisions") {
  TEST_CASE("head-on collisions: restitution within 1 % and the linear-spring contact time") {
    for (Pair kind : {Pair::ParticleParticle, Pair::ParticleWall, Pair::ParticleSphere,
                      Pair::ParticleFixedSphere})
      for (double e : {0.9, 0.5, 1.0}) {
        CAPTURE(int(kind));
        CAPTURE(e);
        const Outcome o = collide(kind, e, 0.01);
        CHECK(o.e == relative(e, 0.01));
        // counted in whole steps of t_c/100
        CHECK(o.duration_s == relative(o.expected_duration_s, 0.015));
      }
  }
  TEST_CASE("at the benchmark step (7e-5 s, 4.5 steps per contact): as LIGGGHTS check_e.in") {
    // same geometry as ../shared/bench/liggghts/check_e.in (0.15 mm clearance, 0.1 m/s):
    // LIGGGHTS 3.8 measures e_pp = 0.902, e_pw = 0.905 for e = 0.9 at this step
    const Outcome pp = collide(Pair::ParticleParticle, 0.9, 0, 7e-5, 0.15e-3);
    const Outcome pw = collide(Pair::ParticleWall, 0.9, 0, 7e-5, 0.15e-3);
    MESSAGE("e_pp = " << pp.e << ", e_pw = " << pw.e);
    CHECK(pp.e == relative(0.9, 0.01));
    CHECK(pw.e == relative(0.9, 0.01));
  }

  // Oblique impact on the wall z0: v = (v_t, 0, −v_n). Contact-point tangential velocity
  // contact-point velocity v_c = v + ω × (−r n).
  struct Oblique {
    double vx, wy, vz;
  };
  Oblique oblique(double vt, double vn, double e, double mu) {
    const ContactLaw law = ContactLaw::from(800, 200, e, mu);
    const double m = particle_mass();
    const double dt = law.contact_time(m) / 200;
    DemParameters prm = free_space(law, dt, {0.1, 0.1, 0.1});
    prm.domain.walls[4] = true;
    ParticleStore p;
    p.add({0.05, 0.05, kR + 1e-5}, kR, kRho, {vt, 0, -vn});
    DemSolver s(prm, std::move(p));
    bool touched = false;
    for (long k = 0; k < 1000000; ++k) {
      s.step();
      const double gap = s.particles().position[0].z - kR;
      if (gap < 0)
        touched = true;
      else if (touched)
        break;
    }
    const auto& q = s.particles();
    return {q.velocity[0].x, q.omega[0].y, q.velocity[0].z};
  }

  TEST_CASE("oblique impact, sliding regime: tangential impulse = mu (1 + e) m v_n") {
    for (double e : {1.0, 0.9}) {
      CAPTURE(e);
      const double vt = 1.0, vn = 0.1, mu = 0.3;
      REQUIRE(vt > 3.5 * mu * (1 + e) * vn);  // the contact point never stops sliding
      const Oblique o = oblique(vt, vn, e, mu);
      const double en = o.vz / vn;
      CHECK(en == relative(e, 0.01));
      const double dvt = vt - o.vx;
      CHECK(dvt == relative(mu * (1 + en) * vn, 0.01));
      // angular impulse r J_t = I ω: ω r = (5/2) Δv_t
      CHECK(std::abs(o.wy) * kR == relative(2.5 * dvt, 0.01));
    }
  }
  TEST_CASE("oblique impact, sticking regime: the tangential spring oscillates (linear model)") {
    // μ large: the contact point sticks; its velocity u = v_x − r ω_y
    // (v_c = v + ω × (−r n))
    // obeys m_t du/dt = −k_t ξ with 1/m_t = 1/m + r²/I = 3.5/m, for the normal contact time,
    // so u_after = u_0 cos(ω_t t_c), ω_t = sqrt(3.5 k_t / m).
    const double vt = 0.02, vn = 0.1, m = particle_mass();
    const Oblique o = oblique(vt, vn, 1.0, 100.0);
    const double tc = ContactLaw::from(800, 200, 1.0, 0).contact_time(m);
    const double expected = vt * std::cos(std::sqrt(3.5 * 200 / m) * tc);
    const double u = o.vx - kR * o.wy;  // v_c = v + ω × (−r n)
    CHECK(u == relative(expected, 0.03));
    CHECK(o.vz == relative(vn, 1e-3));
    // and the tangential impulse stays below the Coulomb bound μ J_n
    CHECK(std::abs(vt - o.vx) < 100.0 * 2 * vn);
  }
}

TEST_SUITE("dem_collisions") {
  TEST_CASE("a particle at rest on a sphere 10x and 100x larger: exact contact geometry") {
    // pressed onto a fixed sphere of radius R by a body force g along −n0 (n0 at polar angle θ):
    // equilibrium overlap δ = m g / k_n along the line of centres, which stays at θ
    for (double ratio : {10.0, 100.0})
      for (double theta_deg : {0.0, 37.0, 120.0}) {
        CAPTURE(ratio);
        CAPTURE(theta_deg);
        const double R = 0.5 * ratio * kD, th = theta_deg * 3.14159265358979323846 / 180.0;
        const ContactLaw law = ContactLaw::from(800, 200, 0.3, 0.5);
        const double m = particle_mass();
        DemParameters prm = free_space(law, law.contact_time(m) / 40,
                                       {2.5 * R + 0.01, 2.5 * R + 0.01, 2.5 * R + 0.01});
        const V3 c{1.25 * R, 1.25 * R, 1.25 * R};
        ParticleStore p;
        const V3 n0{std::sin(th) * 0.6, std::sin(th) * 0.8, std::cos(th)};
        prm.gravity = -9.81 * n0;
        p.add(c + (R + kR) * n0, kR, kRho);
        DemSolver s(prm, std::move(p), {SphereBody::make(c, R, kRho, true)});
        s.run(20000);
        const V3 d = s.particles().position[0] - c;
        const double delta = R + kR - norm(d);
        CHECK(delta == relative(m * 9.81 / 800, 0.01));
        CHECK(norm(d - (norm(d) * n0)) < 1e-9);  // still on the line through n0
        CHECK(norm(s.particles().velocity[0]) < 1e-6);
        // the sphere takes the particle's weight (force on a fixed body is still accumulated)
        CHECK(s.spheres()[0].force.z == relative(-m * 9.81 * std::cos(th), 0.01));
      }
  }
}

TEST_SUITE("dem_collisions") {
  TEST_CASE("per-wall friction: a sphere sliding on the floor z0 decelerates at mu_z0 g") {
    // Resting on z0 (overlap m g / k_n, no bounce) with v = (v0, 0, 0), ω = 0: while the contact
    // point slides, dv/dt = −μ g and dω/dt = 5 μ g / (2 r); rolling starts at
    // t* = 2 v0 / (7 μ g), v* = 5/7 v0. The other walls keep μ = 0.5 (enabled, far away).
    const double m = particle_mass(), g = 9.81, v0 = 0.1;
    for (double mu : {0.1, 0.5}) {
      CAPTURE(mu);
      const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
      DemParameters prm = free_space(law, law.contact_time(m) / 50, {0.1, 0.1, 0.1});
      prm.gravity = {0, 0, -g};
      for (int w = 0; w < 5; ++w) prm.domain.walls[w] = true;
      prm.walls[4].particle_law = ContactLaw::from(800, 200, 0.9, mu);
      ParticleStore p;
      p.add({0.02, 0.05, kR - m * g / 800}, kR, kRho, {v0, 0, 0});
      DemSolver s(prm, std::move(p));
      const double t_star = 2 * v0 / (7 * mu * g), dt = prm.dt_s;
      const long n1 = long(0.2 * t_star / dt), n2 = long(0.8 * t_star / dt);
      s.run(n1);
      const double v1 = s.particles().velocity[0].x;
      s.run(n2 - n1);
      const double v2 = s.particles().velocity[0].x;
      const double decel = (v1 - v2) / ((n2 - n1) * dt);
      s.run(long(2.0 * t_star / dt) - n2);  // rolling: mean over a further t*
      double v_roll = 0.0;
      const long n_avg = long(t_star / dt);
      for (long k = 0; k < n_avg; ++k)
        s.step(), v_roll += s.particles().velocity[0].x / double(n_avg);
      MESSAGE("mu_z0 = " << mu << ": deceleration " << decel << " m/s2 (mu g = " << mu * g
                         << ", rel. error " << decel / (mu * g) - 1 << "), rolling v " << v_roll
                         << " m/s (5/7 v0 = " << 5.0 / 7.0 * v0 << ", rel. error "
                         << v_roll / (5.0 / 7.0 * v0) - 1 << ")");
      CHECK(decel == relative(mu * g, 0.01));
      CHECK(v_roll == relative(5.0 / 7.0 * v0, 0.02));
      CHECK(std::abs(s.particles().position[0].z - (kR - m * g / 800)) <
            1e-7);  // stayed on the floor
    }
  }
}
