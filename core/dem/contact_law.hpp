// Linear spring–dash-pot–Coulomb contact law [docs/model.md §7] (Cundall-Strack), one function
// for every pair of bodies (particle, sphere, wall). n points from body j to body i; δ > 0 is
// the overlap; v_r = v_c,i − v_c,j is the relative velocity of the contact points.
//
//   m_eff = (1/m_i + 1/m_j)⁻¹            (a wall or a fixed body: 1/m = 0)
//   γ     = 2 |ln e| sqrt(k_n m_eff) / sqrt(ln²e + π²)       damping from restitution e
//   F_n   = (k_n δ − γ (v_r·n)) n                           (no clipping: e is exact when the
//                                                            contact ends at δ = 0)
//   ξ    ← |ξ| · unit(ξ − (ξ·n) n)    rotate the history into the current contact plane
//   ξ    += v_t Δt,   v_t = v_r − (v_r·n) n                  tangential spring history
//   sliding if k_t |ξ| > μ |F_n|:  ξ ← ξ μ|F_n| / (k_t |ξ|),  F_t = −k_t ξ
//   else (sticking):                F_t = −k_t ξ − γ_t v_t,  γ_t = γ
// The sliding test on the spring force and the tangential dash-pot acting only while the
// contact sticks are those of LIGGGHTS `hooke/stiffness` + `tangential history`, the peer.
// Half-period of the undamped-corrected oscillation (contact duration):
//   t_c = π / sqrt(k_n/m_eff − (γ/(2 m_eff))²)
#pragma once
#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "core/dem/vec3.hpp"

namespace fictio::dem {

// Parameters of one pair of body kinds (MercuryDPM "Species"): plain values plus derived ones.
struct ContactLaw {
  double kn = 800.0;            // normal spring k_n [N/m]
  double kt = 200.0;            // tangential spring k_t [N/m]
  double restitution = 0.9;     // e ∈ (0, 1]
  double friction = 0.5;        // Coulomb μ ≥ 0
  double damping_factor = 0.0;  // 2|ln e| / sqrt(ln²e + π²): γ = factor · sqrt(k_n m_eff)

  static ContactLaw from(double kn, double kt, double e, double mu) {
    if (!(kn > 0.0) || !(kt >= 0.0))
      throw std::invalid_argument("contact law: k_n > 0, k_t >= 0 expected");
    if (!(e > 0.0 && e <= 1.0))
      throw std::invalid_argument("contact law: restitution in (0, 1] expected");
    if (!(mu >= 0.0)) throw std::invalid_argument("contact law: friction >= 0 expected");
    ContactLaw c{kn, kt, e, mu, 0.0};
    const double le = std::log(e);
    c.damping_factor =
        2.0 * std::abs(le) / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
    return c;
  }
  double damping(double m_eff) const { return damping_factor * std::sqrt(kn * m_eff); }
  // The γ a contact uses: 0 without damping (whatever m_eff, an infinite one included).
  double contact_damping(double m_eff) const {
    return damping_factor == 0.0 ? 0.0 : damping(m_eff);
  }
  // Contact duration of a head-on collision of effective mass m_eff.
  double contact_time(double m_eff) const {
    const double g = damping(m_eff) / (2.0 * m_eff);
    return std::numbers::pi / std::sqrt(kn / m_eff - g * g);
  }
};

// Body kinds; a flat symmetric table of laws per pair of kinds (waLBerla-style).
enum class BodyKind : int { Particle = 0, Sphere = 1, Wall = 2 };
inline constexpr int kBodyKinds = 3;
// Particle species (ParticleStore::type): at most this many, each pair with its own law.
inline constexpr int kMaxSpecies = 8;

class ContactTable {
 public:
  ContactTable() {
    for (auto& l : laws_) l = ContactLaw::from(800.0, 200.0, 0.9, 0.5);
  }
  void set(BodyKind a, BodyKind b, const ContactLaw& law) {
    laws_[index(a, b)] = law;
    laws_[index(b, a)] = law;
  }
  const ContactLaw& operator()(BodyKind a, BodyKind b) const { return laws_[index(a, b)]; }

  // Particle–particle laws per species pair (a flat symmetric kMaxSpecies² table, row =
  // species of i). With one species (the default) the kernels use (Particle, Particle) alone.
  void set_species(int a, int b, const ContactLaw& law) {
    if (a < 0 || b < 0 || a >= kMaxSpecies || b >= kMaxSpecies)
      throw std::invalid_argument("contact law: species index out of range");
    species_[a * kMaxSpecies + b] = species_[b * kMaxSpecies + a] = law;
    species_count_ = std::max({species_count_, a + 1, b + 1});
  }
  int species_count() const { return species_count_; }
  const ContactLaw& species(int a, int b) const { return species_[a * kMaxSpecies + b]; }
  const ContactLaw* species_table() const { return species_; }
  // The law a particle pair of species a, b meets (the one (Particle, Particle) law alone for a
  // single-species table).
  const ContactLaw& particle_pair(int a, int b) const {
    return species_count_ > 1 ? species(a, b) : laws_[0];
  }

 private:
  static int index(BodyKind a, BodyKind b) { return int(a) * kBodyKinds + int(b); }
  ContactLaw laws_[kBodyKinds * kBodyKinds];
  ContactLaw species_[kMaxSpecies * kMaxSpecies]{};
  int species_count_ = 1;
};

// The law of a pair of unlike species from each one's own: the two springs in series, each
// body contributing 2k (k_ab = 2 k_a k_b / (k_a + k_b), k for equal ones); e and μ the mean of
// the two.
inline ContactLaw mixed_law(const ContactLaw& a, const ContactLaw& b) {
  auto series = [](double x, double y) { return x + y > 0.0 ? 2.0 * x * y / (x + y) : 0.0; };
  return ContactLaw::from(series(a.kn, b.kn), series(a.kt, b.kt),
                          0.5 * (a.restitution + b.restitution), 0.5 * (a.friction + b.friction));
}

struct ContactForce {
  double fn;  // normal force along n (positive: repulsive)
  V3 ft;      // tangential force on body i
};

// The history rotated into the plane normal to a (any length, |a|² = a2 > 0), magnitude kept:
// ξ ← |ξ| unit(ξ − (ξ·a) a / |a|²). Given the separation d (not n = d/|d|), it needs no
// square root of |d|², so it runs beside the normal's sqrt and divide instead of after them.
// Without branches (the ratio is computed, then selected), so that a loop of contacts vectorizes.
inline V3 rotate_history(const V3& xi, const V3& a, double a2) {
  const double xi2 = norm2(xi);
  const V3 r = xi - (dot(xi, a) / a2) * a;
  const double r2 = norm2(r), ratio = xi2 / r2;
  return std::sqrt(r2 > 0.0 ? ratio : 1.0) * r;
}

// The law above on the rotated history xi (replaced by the new one), with the normal damping γ
// given (the kernels hoist it when every particle has the same mass); returns F_n and writes
// F_t. Valid for δ > 0, |n| = 1. The sliding test k_t|ξ| > μ|F_n| is done on squares (the same
// test up to rounding). Sliding or sticking is a select, not a branch, and the results are
// stored component by component (a returned struct of vectors stops GCC's vectorizer), so that
// the contact kernel's loop over a batch of contacts vectorizes (core/dem/contact_kernel.hpp);
// the values are those of the two branches.
inline double contact_update(double kn, double kt, double friction, double gamma, const V3& n,
                             double overlap, const V3& vr, double dt, V3& xi, V3& ft) {
  const double vn = dot(vr, n);
  const V3 vt = vr - vn * n;
  const double fn = kn * overlap - gamma * vn;
  const V3 q = xi + dt * vt;
  const double fmax = friction * std::abs(fn), q2 = norm2(q);
  const bool slide = kt * kt * q2 > fmax * fmax;  // sliding: spring capped at μ|F_n|
  const double cap = fmax / (kt * std::sqrt(q2));
  const double scale = slide ? cap : 1.0, g = slide ? 0.0 : gamma;  // dash-pot while sticking
  xi.x = q.x * scale, xi.y = q.y * scale, xi.z = q.z * scale;
  ft.x = -kt * xi.x - g * vt.x, ft.y = -kt * xi.y - g * vt.y, ft.z = -kt * xi.z - g * vt.z;
  return fn;
}

// The same for one contact, writing its history.
inline ContactForce linear_contact_rotated(const ContactLaw& p, double gamma, const V3& n,
                                           double overlap, const V3& vr, double dt, V3 xi,
                                           F3& history) {
  V3 ft;
  const double fn = contact_update(p.kn, p.kt, p.friction, gamma, n, overlap, vr, dt, xi, ft);
  history = F3::of(xi);
  return {fn, ft};
}

// The same with the history rotated here (by n).
inline ContactForce linear_contact_g(const ContactLaw& p, double gamma, const V3& n, double overlap,
                                     const V3& vr, double dt, F3& history) {
  return linear_contact_rotated(p, gamma, n, overlap, vr, dt, rotate_history(history.v(), n, 1.0),
                                history);
}

// The law above; updates the history ξ in place. Valid for δ > 0, |n| = 1, m_eff > 0.
inline ContactForce linear_contact(const ContactLaw& p, const V3& n, double overlap, const V3& vr,
                                   double m_eff, double dt, F3& history) {
  const double gamma = p.contact_damping(m_eff);
  return linear_contact_g(p, gamma, n, overlap, vr, dt, history);
}

}  // namespace fictio::dem
