// A settled small bed: rained, packed; KE below the threshold, random packing, nobody lost.
#include <doctest/doctest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <string>

#include "core/dem/packing.hpp"
#include "helpers.hpp"

using namespace fictio::dem;
using namespace fictio::dem::test;

namespace {
// Particles with the same id, position and ω, to the bit, at the same index in two solvers.
std::size_t identical_particles(const DemSolver& a, const DemSolver& b) {
  std::size_t same = 0;
  for (std::size_t i = 0; i < a.particles().size(); ++i)
    same += a.particles().id[i] == b.particles().id[i] &&
            norm(a.particles().position[i] - b.particles().position[i]) == 0.0 &&
            norm(a.particles().omega[i] - b.particles().omega[i]) == 0.0;
  return same;
}
}  // namespace

TEST_SUITE("dem_bed") {
  TEST_CASE("a small bed settles into a random packing") {
    const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
    DemParameters prm = free_space(law, 7e-5, {0.035, 0.035, 0.12});
    prm.gravity = {0, 0, -9.81};
    prm.domain.walls = {true, true, true, true, true, false};
    RainSpec rs;
    rs.count = 4000;
    rs.box = prm.domain.box;
    rs.seed = 42;
    ParticleStore p = rain(rs);
    CHECK(p.size() == 4000);
    DemSolver s(prm, std::move(p));
    PackSpec ps;
    ps.ke_per_particle_J = 1e-10;
    ps.max_steps = 12000;
    ps.final_steps = 600;
    const ContactLaw settle =
        ContactLaw::from(800, 200, 0.9, 0.2);  // the pack default: e = 0.9, μ = 0.2
    for (int a = 0; a < kBodyKinds; ++a)
      for (int b = 0; b < kBodyKinds; ++b) ps.settle_laws.set(BodyKind(a), BodyKind(b), settle);
    for (auto& w : ps.settle_walls) w.particle_law = w.sphere_law = settle;
    const PackResult r = pack(s, ps);
    const BedMetrics m = measure_bed(s, kD);
    MESSAGE("steps A " << r.steps_a << " B " << r.steps_b << ", KE " << m.kinetic_energy_J
                       << " J, height " << m.bed_height_m << " m, packing " << m.packing_fraction
                       << ", rebuilds " << s.timings().rebuilds);
    CHECK(r.settled);
    CHECK(m.kinetic_energy_J / 4000 < 1e-10);
    CHECK(m.packing_fraction > 0.58);
    CHECK(m.packing_fraction < 0.64);
    CHECK(m.outside_box == 0);
    // same seed, same bed
    ParticleStore q = rain(rs);
    CHECK(q.position[1234].z == rain(rs).position[1234].z);
  }

  // The contact forces run in race-free phases of blocks (z-layer × strip of cell rows; these
  // shallow beds): a particle's force is summed in the same order whatever the thread count, so
  // 1 and 2 threads give the same bed bit for bit (a race would show as a difference). Equal
  // particles (the hoisted-constant kernel), two sizes (the general one), and a bed more than
  // twice as wide in rows as it is tall in layers, whose phases hand the threads their halves
  // across the rows on 2 threads (by layers on 1: the order within a phase moves no sum).
  TEST_CASE("contact forces: the same bed bit for bit on 1 and 2 threads") {
    struct Bed {
      std::string name;
      V3 box;
      bool two_sizes, wide;
    };
    const Bed beds[] = {{"one size", {0.035, 0.035, 0.08}, false, false},
                        {"two sizes", {0.035, 0.035, 0.08}, true, false},
                        {"wide and shallow", {0.07, 0.07, 0.025}, false, true}};
    for (const Bed& bed : beds) {
      CAPTURE(bed.name);
      auto run = [&](int threads) {
        tbb::global_control gc(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
        const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
        DemParameters prm = free_space(law, 7e-5, bed.box);
        prm.gravity = {0, 0, -9.81};
        prm.domain.walls = {true, true, true, true, true, false};
        ParticleStore p = rain_loose(prm.domain.box, 2500, 7);
        if (bed.two_sizes)  // every third particle 0.8 d, same density
          for (std::size_t i = 0; i < p.size(); i += 3) shrink(p, i);
        DemSolver s(prm, std::move(p));
        s.run(1500);
        return s;
      };
      const DemSolver a = run(1), b = run(2);
      REQUIRE(a.particles().size() == b.particles().size());
      CHECK(identical_particles(a, b) == a.particles().size());
      const Energies e = a.energies();
      MESSAGE("elastic energy " << e.elastic_J << " J, KE " << e.kinetic_J << " J, rebuilds "
                                << a.timings().rebuilds);
      CHECK(e.elastic_J > 0.0);  // the bed has formed: contacts were computed
      // the split meant (dem_solver.cpp): ≥ 4 strips and rows > 2 × the layers' span, on more
      // than one thread (the wide bed's passes by rows' halves on 2 threads, none on 1)
      const auto& ls = b.neighbours().layer_start;
      std::size_t k0 = 0, k1 = ls.size() - 1;
      while (k0 < k1 && ls[k0 + 1] == ls[0]) ++k0;
      while (k1 > k0 && ls[k1 - 1] == ls.back()) --k1;
      const int ny = b.neighbours().rows_per_layer;
      CHECK((ny >= 20 && ny > 2 * int(k1 - k0)) == bed.wide);
      CHECK(a.timings().row_split_passes == 0);
      if (tbb::this_task_arena::max_concurrency() >= 2)
        CHECK((b.timings().row_split_passes > 0) == bed.wide);
      else
        MESSAGE("one CPU: the 2-thread run cannot split by rows");
    }
  }

  // Tall beds (≥ 32 filled z-layers) run in slabs of whole layers instead: the same check on a
  // column 3 × 3 cells wide and ~50 layers tall, periodic in x and y, with a free sphere in it
  // (its particle contacts go through per-task accumulators); and a box periodic in x, y and z
  // (the last layer's pairs wrap onto layer 0, the first slab) with particles flying about.
  TEST_CASE("tall beds, slab decomposition: the same bed bit for bit on 1 and 2 threads") {
    for (const bool z_periodic : {false, true}) {
      CAPTURE(z_periodic);
      auto run = [&](int threads) {
        tbb::global_control gc(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
        const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
        DemParameters prm = free_space(law, 7e-5, {0.0105, 0.0105, z_periodic ? 0.25 : 0.5});
        prm.domain.periodic = {true, true, z_periodic};
        prm.domain.walls = {false, false, false, false, !z_periodic, false};
        prm.gravity = {0, 0, z_periodic ? 0.0 : -9.81};
        ParticleStore p =
            rain_loose(prm.domain.box, z_periodic ? 800 : 1400, 11, z_periodic ? 0.5 : 0.05);
        std::vector<SphereBody> spheres;
        if (!z_periodic) {  // a 4 d sphere near the top of the column, carved free of particles
          spheres.push_back(SphereBody::make({0.00525, 0.00525, 0.15}, 2 * kD, 1500, false));
          p = carved(p, spheres[0]);
        }
        DemSolver s(prm, std::move(p), spheres);
        s.run(1500);
        return s;
      };
      const DemSolver a = run(1), b = run(2);
      REQUIRE(a.particles().size() == b.particles().size());
      CHECK(identical_particles(a, b) == a.particles().size());
      if (!z_periodic) CHECK(norm(a.spheres()[0].position - b.spheres()[0].position) == 0.0);
      const auto& ls = a.neighbours().layer_start;
      int filled = 0;
      for (std::size_t k = 0; k + 1 < ls.size(); ++k) filled += ls[k + 1] > ls[k];
      MESSAGE("filled layers " << filled << " of " << ls.size() - 1 << ", rebuilds "
                               << a.timings().rebuilds << ", elastic energy "
                               << a.energies().elastic_J << " J");
      CHECK(filled >= 32);  // the slab path ran
      CHECK(a.energies().elastic_J > 0.0);
    }
  }

  // The force pass can run the next integration's particle part too, each cell row by the
  // block that writes it last (dem_solver.hpp, contact_forces(Then)); DemSolver::run does so.
  // Against the step's parts run one by one, with the integration a pass of its own, it must
  // give the same bits: every particle integrated once, none before its last force, on 2
  // threads. The cases: blocks in a walled box (one size, two sizes: 2 strips), in a wider one
  // with 4 strips, a sphere and fixed particles, in a column of 3 cell rows (one strip), and
  // periodic in x and y with an odd number of layers periodic in z (the last layer a phase of
  // its own); and the slabs, which keep the pass of their own, in a tall column with a sphere
  // and periodic in x, y and z.
  TEST_CASE("the integration inside the force pass: the same bits as its own pass") {
    const ContactLaw law = ContactLaw::from(800, 200, 0.9, 0.5);
    struct Bed {
      std::string name;
      V3 box;
      std::array<bool, 3> periodic;
      std::size_t count;
      bool two_sizes, sphere, slabs;
      int strips;  // the blocks' strips of cell rows (0: slabs)
    };
    // clang-format off
    const Bed beds[] = {  // name, box, periodic, particles, two sizes, sphere, slabs, strips
        {"blocks, walls", {0.035, 0.035, 0.08}, {false, false, false}, 2500, false, false,
         false, 2},
        {"blocks, walls, two sizes", {0.035, 0.035, 0.08}, {false, false, false}, 2500, true, false,
         false, 2},
        {"blocks, 4 strips, a sphere, fixed particles", {0.07, 0.07, 0.06}, {false, false, false},
         3000, false, true, false, 4},
        {"blocks, one strip", {0.0105, 0.0105, 0.1}, {false, false, false}, 300, false, false,
         false, 1},
        {"blocks, periodic x y z, odd layers", {0.0175, 0.0175, 0.0315}, {true, true, true}, 250,
         false, false, false, 2},
        {"slabs, a sphere", {0.0105, 0.0105, 0.5}, {true, true, false}, 1400, false, true, true, 0},
        {"slabs, periodic x y z", {0.0105, 0.0105, 0.25}, {true, true, true}, 800, false, false,
         true, 0},
    };
    // clang-format on
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism, 2);
    for (const Bed& bed : beds) {
      CAPTURE(bed.name);
      DemParameters prm = free_space(law, 7e-5, bed.box);
      prm.domain.periodic = bed.periodic;
      for (int d = 0; d < 3; ++d)
        prm.domain.walls[2 * d] = prm.domain.walls[2 * d + 1] = !bed.periodic[d];
      prm.domain.walls[5] = false;
      prm.gravity = {0, 0, bed.periodic[2] ? 0.0 : -9.81};
      ParticleStore p = rain_loose(prm.domain.box, bed.count, 7, bed.periodic[2] ? 0.5 : 0.05);
      if (bed.two_sizes)
        for (std::size_t i = 0; i < p.size(); i += 3) shrink(p, i);
      std::vector<SphereBody> spheres;
      if (bed.sphere) {  // 4 d, in the column's middle or in the wide box's bed, carved free
        const V3 at = bed.slabs ? V3{0.00525, 0.00525, 0.15} : V3{0.035, 0.035, 0.008};
        spheres.push_back(SphereBody::make(at, 2 * kD, 1500, false));
        p = carved(p, spheres[0]);
      }
      if (bed.strips == 4)  // every 40th particle fixed (1/m = 0: the general integration)
        for (std::size_t i = 0; i < p.size(); i += 40) p.inv_mass[i] = p.inv_inertia[i] = 0.0;
      DemSolver fused(prm, p, spheres), apart(prm, p, spheres);
      const long steps = 400;
      fused.run(steps);
      apart.kick_drift();
      apart.search();
      apart.contact_forces();
      for (long s = 1; s < steps; ++s) {
        apart.kick_kick_drift();
        apart.search();
        apart.contact_forces();
      }
      apart.kick();
      const ParticleStore &a = fused.particles(), &b = apart.particles();
      REQUIRE(a.size() == b.size());
      auto same = [](const std::vector<V3>& x, const std::vector<V3>& y) {
        return x.size() == y.size() && std::memcmp(x.data(), y.data(), x.size() * sizeof(V3)) == 0;
      };
      CHECK(a.id == b.id);
      CHECK(same(a.position, b.position));
      CHECK(same(a.velocity, b.velocity));
      CHECK(same(a.omega, b.omega));
      CHECK(same(a.force, b.force));
      CHECK(same(a.torque, b.torque));
      if (bed.sphere) {
        CHECK(norm(fused.spheres()[0].position - apart.spheres()[0].position) == 0.0);
        // particles pushed on it: it does not fall freely
        const double free_vz = prm.gravity[2] * fused.time_s();
        CHECK(std::abs(fused.spheres()[0].velocity[2] - free_vz) > 1e-3);
      }
      CHECK(fused.time_s() == apart.time_s());
      // the path meant: slabs from 32 filled layers; an odd layer count where z wraps
      const auto& ls = fused.neighbours().layer_start;
      int filled = 0;
      for (std::size_t k = 0; k + 1 < ls.size(); ++k) filled += ls[k + 1] > ls[k];
      MESSAGE(bed.name << ": " << filled << " filled layers of " << ls.size() - 1 << ", "
                       << fused.timings().rebuilds << " rebuilds");
      CHECK((filled >= 32) == bed.slabs);
      const int ny = fused.neighbours().rows_per_layer;  // the strips of dem_solver.cpp
      if (!bed.slabs) CHECK((ny >= 4 ? std::clamp(ny / 5, 2, ny / 2) : 1) == bed.strips);
      CHECK(fused.energies().elastic_J > 0.0);  // bodies touched: the forces had work to do
      if (bed.periodic[2] && !bed.slabs) CHECK((ls.size() - 1) % 2 == 1);
      CHECK(fused.timings().rebuilds >= 2);  // the rows were cut again on the way
    }
  }

  TEST_CASE("bulk density of a simple cubic lattice: ρ_p π/6") {
    // 10 × 10 × 6 touching spheres of d = 2.3 mm in a 10 d × 10 d box: bed_height is the top
    // layer's top, 6 d, and Σ m / (A H) = N ρ (π/6) d³ / (100 d² · 6 d) = ρ π/6 exactly
    const double d = 2.3e-3, rho = 2500.0;
    ParticleStore p;
    for (int k = 0; k < 6; ++k)
      for (int j = 0; j < 10; ++j)
        for (int i = 0; i < 10; ++i)
          p.add({(i + 0.5) * d, (j + 0.5) * d, (k + 0.5) * d}, d / 2, rho);
    const V3 box{10 * d, 10 * d, 40 * d};
    const double h = bed_height(p);
    CHECK(h == doctest::Approx(6 * d).epsilon(1e-12));
    CHECK(bulk_density(p, box, h) == doctest::Approx(rho * std::numbers::pi / 6).epsilon(1e-12));
    CHECK(bulk_density(p, box, 2 * h) ==
          doctest::Approx(rho * std::numbers::pi / 12).epsilon(1e-12));
    CHECK(bulk_density(p, box, 0.0) == 0.0);
  }
}
