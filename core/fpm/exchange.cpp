#include "core/fpm/exchange.hpp"

#include <tbb/parallel_for.h>

namespace fictio {

void cell_exchange(const GasSolver& gas_solver, const Field& void_fraction, const Field& beta,
                   CellExchange& out, const Field* particle_share) {
  const Grid& g = gas_solver.grid();
  const std::size_t nc = g.cell_count();
  const double h = g.cell_size_m;
  const auto& vel = gas_solver.state().velocity;
  const Field& p = gas_solver.state().pressure_Pa;
  out.cells.resize(nc);
  for (int d = 0; d < 3; ++d) out.active[d] = g.n[d] >= 2 || d == 2;
  // strides of cells and of each direction's faces along that direction
  const std::size_t cs[3] = {1, std::size_t(g.n[0]), std::size_t(g.n[0]) * g.n[1]};
  std::size_t fs[3];
  for (int d = 0; d < 3; ++d) {
    const auto fd = g.face_dims(d);
    fs[d] = d == 0 ? 1 : (d == 1 ? std::size_t(fd[0]) : std::size_t(fd[0]) * fd[1]);
  }
  tbb::parallel_for(0, g.n[2], [&](int k) {
    for (int j = 0; j < g.n[1]; ++j) {
      const std::size_t c0 = g.cell(0, j, k);
      const std::size_t f0[3] = {g.face(0, 0, j, k), g.face(1, 0, j, k), g.face(2, 0, j, k)};
      for (int i = 0; i < g.n[0]; ++i) {
        const std::size_t c = c0 + i;
        ExchangeCell& cell = out.cells[c];
        const double solids = 1.0 - void_fraction[c];
        cell.kappa = solids > 0.0 ? beta[c] / solids : 0.0;
        cell.particle_share = particle_share ? (*particle_share)[c] : 0.0;
        const int ijk[3] = {i, j, k};
        for (int d = 0; d < 3; ++d) {
          // solved faces along d: the low one (i ≥ 1), the high one (inside, or the outlet)
          const bool lo = ijk[d] >= 1, hi = ijk[d] + 1 <= g.n[d] - 1 || d == 2;
          double gradient = 0.0;
          if (lo) gradient += (p[c] - p[c - cs[d]]) / h;
          if (hi)
            gradient +=
                d == 2 && k == g.n[2] - 1 ? (0.0 - p[c]) / (0.5 * h) : (p[c + cs[d]] - p[c]) / h;
          const int count = int(lo) + int(hi);
          cell.minus_pressure_gradient[d] = -(count > 0 ? gradient / count : 0.0);
          const std::size_t f = f0[d] + i;  // face (i, j, k) of direction d, and f + fs[d]
          cell.gas_velocity[d] = count > 0 ? 0.5 * (vel[d][f] + vel[d][f + fs[d]]) : 0.0;
        }
      }
    }
  });
}

FluidLoad sphere_load(const Grid& g, const CellExchange& ex, const SphereCells& cells,
                      const SphereMotion& motion, double eps_fic, Vec3* drag_N) {
  const double V = g.cell_volume();
  const Vec3& w = motion.angular_velocity_rad_s;
  FluidLoad load;
  Vec3 drag_total{0, 0, 0};
  for (std::size_t m = 0; m < cells.size(); ++m) {
    const std::size_t c = cells.cell[m];
    const int i = int(c % g.n[0]), j = int((c / g.n[0]) % g.n[1]),
              k = int(c / (std::size_t(g.n[0]) * g.n[1]));
    const Vec3 x = g.cell_centre(i, j, k);
    const Vec3 r{x[0] - motion.centre_m[0], x[1] - motion.centre_m[1], x[2] - motion.centre_m[2]};
    // U_sj at the cell centre [Eq. 17]: V_j + ω_j × r
    const Vec3 us{motion.velocity_m_s[0] + w[1] * r[2] - w[2] * r[1],
                  motion.velocity_m_s[1] + w[2] * r[0] - w[0] * r[2],
                  motion.velocity_m_s[2] + w[0] * r[1] - w[1] * r[0]};
    const double volume = cells.fraction[m] * eps_fic * V;  // ε_sj ε_fic V
    Vec3 f;
    for (int d = 0; d < 3; ++d) {
      const double drag =
          ex.active[d] ? volume * ex.kappa(c) * (ex.gas_velocity(d, c) - us[d]) : 0.0;
      drag_total[d] += drag;
      f[d] = drag - volume * ex.pressure_gradient(d, c);
      load.force_N[d] += f[d];
    }
    load.torque_Nm[0] += r[1] * f[2] - r[2] * f[1];
    load.torque_Nm[1] += r[2] * f[0] - r[0] * f[2];
    load.torque_Nm[2] += r[0] * f[1] - r[1] * f[0];
  }
  if (drag_N) *drag_N = drag_total;
  return load;
}

}  // namespace fictio
