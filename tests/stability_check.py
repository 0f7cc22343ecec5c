#!/usr/bin/python3
"""Checks one hard case's run (cases/stability/, docs/stability.md) from what the run wrote:
summary.json, history.csv, trajectory_sphere<j>.csv, fields_final.vti, particles_*.vtp.

    stability_check.py RUN_DIR CASE

Every case: the run ended as its phases or run.end_time say (no trouble); fields, history,
trajectories and particles finite; ε in [guard.min_void_fraction, 1] in every step (history)
and cell (final fields), α_s ≤ 1; the solids volume conserved in the DEM (start = end, to
1e-12) and in the gas (Σ ε_p V_cell = Σ V_p less what the ε_p cap in sphere cells hid, to
1e-9, the particles above the outlet left out); particles outside the box counted (through a side wall or the floor: a failure; above
the top: left through the outlet, reported); the gas steps whose SIMPLE iterations stopped at
the cap run.outer_iterations (the predicted velocities' continuity residual still above
run.tolerance, core/step/gas_stage.cpp) counted, their share and their continuity residual
after the last pressure correction (history.csv) bounded; the solids' kinetic energy bounded. Then the case's own checks. Prints one line of numbers.
"""
import csv
import glob
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import vti_fields  # noqa: E402

# Bounds of the SIMPLE cap. On the steps that stop at the cap the continuity residual after the
# last correction (Σ|ṁ| / ṁ_in) must stay below CAP_RESIDUAL, 1 % of the inflow mass flux
# (100 × run.tolerance of these scenes): the cap then sets the step's mass error, and this
# bounds it. At most CAP_SHARE of the steps may stop there: more, and the outer iterations
# practically never reach run.tolerance (the reference case: 0.8 %, docs/stability.md).
CAP_SHARE = 0.9
CAP_RESIDUAL = 1e-2
# Overlap of a sphere with a wall, the floor or the other sphere: at most this share of its
# radius (the linear spring–dash-pot law is a small-overlap model, Cundall & Strack 1979;
# the elastic estimate v sqrt(m/k_n) of these cases is 3–6 % of r, docs/stability.md).
MAX_SPHERE_OVERLAP = 0.1

run, case = sys.argv[1], sys.argv[2]
fails = []


def check(ok, what):
    if not ok:
        fails.append(what)


def finite(values):
    return all(math.isfinite(x) for x in values)


s = json.load(open(os.path.join(run, "summary.json")))
par = s["parameters"]
check(s["status"] == "done" and s["trouble"] is None,
      "status %s, trouble %s" % (s["status"], s["trouble"]))
check(s["stopped_by"] in ("phases", "run.end_time"), "stopped by %s" % s["stopped_by"])
box = par["grid.box"]
h = par["grid.cell_size"]
u0 = par["gas.superficial_velocity"]
dp = par["bed.particle_diameter"]
rho_p = par["bed.particle_density"]
eps_floor = par["guard.min_void_fraction"]
dt_gas = par["dem.dt"] * par["time.dem_substeps"]
g = math.sqrt(sum(x * x for x in par["dem.gravity"]))

# history: one row per gas step
hist = list(csv.DictReader(open(os.path.join(run, "history.csv"))))
check(len(hist) == s["gas_steps"] and len(hist) > 0, "history rows %d, gas steps %d" % (len(hist), s["gas_steps"]))
num = ("superficial_velocity_m_per_s", "inlet_pressure_Pa", "kinetic_energy_J", "min_void_fraction",
       "continuity_residual")
check(all(finite(float(r[k]) for k in num) for r in hist), "history.csv holds a value that is not finite")
eps_min = min(float(r["min_void_fraction"]) for r in hist)
check(eps_min >= eps_floor, "min ε %g below guard.min_void_fraction %g" % (eps_min, eps_floor))

# the final fields
f = vti_fields.read(os.path.join(run, "fields_final.vti"))
for name, a in f.cell.items():
    check(finite(a), "fields_final.vti: %s not finite" % name)
eps = f.cell["void_fraction"]
check(min(eps) >= eps_floor and max(eps) <= 1.0 + 1e-12, "final ε in [%g, %g]" % (min(eps), max(eps)))
check(max(f.cell["sphere_fraction"]) <= 1.0 + 1e-12, "α_s %g above 1" % max(f.cell["sphere_fraction"]))

# the solids: the DEM keeps every particle; the gas sees them all (the deposit is conservative,
# less what the ε_p cap hides in sphere cells)
vol = s["solids_volume_m3"]
check(abs(vol["end"] - vol["start"]) <= 1e-12 * vol["start"], "solids volume %r → %r" % (vol["start"], vol["end"]))
p = vti_fields.read_points(os.path.join(run, "particles_final.vtp"))
xyz, kind, rad = p["Points"], p["kind"], p["radius"]
n_part = sum(1 for k in kind if k == 0)
check(n_part == s["particles"], "particles_final.vtp: %d particles, summary %d" % (n_part, s["particles"]))
check(finite(xyz) and finite(p["velocity"]), "particles_final.vtp: positions or velocities not finite")
out_side, out_top = 0, 0
for i, k in enumerate(kind):
    if k != 0:
        continue
    x, y, z = xyz[3 * i:3 * i + 3]
    if not (0 <= x <= box[0] and 0 <= y <= box[1] and z >= 0):
        out_side += 1
    elif z > box[2]:
        out_top += 1
check(out_side == 0, "%d particles through a side wall or the floor" % out_side)
if "z1" in par["dem.walls"] or par["dem.walls"] == "all":
    check(out_top == 0, "%d particles above the top wall" % out_top)
vp_sum = sum(4.0 / 3.0 * math.pi * r ** 3 for r, k in zip(rad, kind) if k == 0)
# (the final fields were deposited before the last step's DEM sub-steps: a particle that crossed
# the outlet plane in that step, z − v_z Δt_gas on the other side, may count either way)
vz = p["velocity"][2::3]
v_in = [4.0 / 3.0 * math.pi * rad[i] ** 3 for i, k in enumerate(kind) if k == 0 and xyz[3 * i + 2] <= box[2]]
crossed = sum(4.0 / 3.0 * math.pi * rad[i] ** 3 for i, k in enumerate(kind)
              if k == 0 and (xyz[3 * i + 2] <= box[2]) != (xyz[3 * i + 2] - vz[i] * dt_gas <= box[2]))
vp_in = sum(v_in)
gas_solids = sum(f.cell["particle_fraction"]) * h ** 3
hidden = s["particle_volume_clipped_in_sphere_cells"]["largest_share_per_step"]
check((vp_in - crossed) * (1 - hidden) * (1 - 1e-9) <= gas_solids <= (vp_in + crossed) * (1 + 1e-9),
      "the gas sees %.9g m3 of particles, the DEM has %.9g in the box (cap hid at most %.3g, %.3g crossed)" % (
          gas_solids, vp_in, hidden, crossed))

# SIMPLE iterations stopped at the cap
cap = par["run.outer_iterations"]
capped = [float(r["continuity_residual"]) for r in hist if int(r["outer_iterations"]) >= cap]
cap_share = len(capped) / len(hist)
cap_res = max(capped, default=0.0)
check(cap_share <= CAP_SHARE, "%d of %d gas steps stopped at the cap (%.0f %%)" % (len(capped), len(hist), 100 * cap_share))
check(cap_res <= CAP_RESIDUAL, "continuity residual %g at the cap" % cap_res)

# bounded energy, by the mechanical energy balance of gas and solids: the solids' kinetic
# energy (translation and rotation, history.csv) can only come from its start value, the
# potential energy the solids can release (each falling to the floor: M_p g (z̄_p0 − r_p) +
# Σ m_s g (z_s0 − r_s)), and the work the inflow does, the pressure work p_in u0 A plus the
# kinetic energy flux ½ ρ_g (u0/ε)² u0 A, summed over the steps; the gas's own kinetic energy
# is below 1e-5 J here. p_in: the bottom layer's mean pressure (history.csv) plus ρ_p g Δx/2,
# the most a bed of density ≤ ρ_p adds over the half cell below; ε: the step's smallest. The
# contacts and the drag dissipate. A kinetic energy above this bound at any step was made by
# the numerics.
trajs = sorted(glob.glob(os.path.join(run, "trajectory_sphere*.csv")))
spheres = [list(csv.DictReader(open(t))) for t in trajs]
n_sph = len(spheres)
check(n_sph == len(s["spheres"]), "%d trajectories, %d spheres" % (n_sph, len(s["spheres"])))
r_s = [b["diameter_m"] / 2 for b in s["spheres"]]
m_s = [b["mass_kg"] for b in s["spheres"]]
v0 = [par.get("sphere.%d.velocity" % j, par["sphere.velocity"]) for j in range(n_sph)]
w0 = [par.get("sphere.%d.angular_velocity" % j, par["sphere.angular_velocity"]) for j in range(n_sph)]
ke0 = sum(0.5 * m_s[j] * (sum(x * x for x in v0[j]) + 0.4 * r_s[j] ** 2 * sum(x * x for x in w0[j]))
          for j in range(n_sph))
p0 = vti_fields.read_points(os.path.join(run, "particles_0000.vtp"))
pe = sum(g * (4.0 / 3.0 * math.pi * r ** 3 * rho_p) * (p0["Points"][3 * i + 2] - r)
         for i, (r, k) in enumerate(zip(p0["radius"], p0["kind"])) if k == 0)
pe += sum(g * m_s[j] * (s["spheres"][j]["start_position_m"][2] - r_s[j]) for j in range(n_sph))
area = box[0] * box[1]
rho_g = par["gas.density"]
ke = [float(r["kinetic_energy_J"]) for r in hist]
ke_max = max(ke)
work, worst = 0.0, 0.0
for r, e_k in zip(hist, ke):
    u = float(r["superficial_velocity_m_per_s"])
    p_in = float(r["inlet_pressure_Pa"]) + rho_p * g * h / 2
    work += max(p_in, 0.0) * u * area * dt_gas + 0.5 * rho_g * (u / float(r["min_void_fraction"])) ** 2 * u * area * dt_gas
    worst = max(worst, e_k / (ke0 + pe + work))
e_bound = ke0 + pe + work
check(worst <= 1.0, "kinetic energy above the energy balance's bound: %.3g × it" % worst)
for j, t in enumerate(spheres):
    check(len(t) == len(hist), "trajectory_sphere%d.csv: %d rows, %d gas steps" % (j, len(t), len(hist)))
    check(all(finite(float(v) for k, v in row.items() if k != "phase") for row in t),
          "trajectory_sphere%d.csv holds a value that is not finite" % j)


def pos(j):
    return [(float(r["x_m"]), float(r["y_m"]), float(r["z_m"])) for r in spheres[j]]


def wall_overlap(j, walls):
    """Largest overlap of sphere j with the given walls ("x0", "y0", "z0", ...) over the run."""
    worst = 0.0
    for x in pos(j):
        for w in walls:
            d = "xyz".index(w[0])
            gap = x[d] if w[1] == "0" else box[d] - x[d]
            worst = max(worst, r_s[j] - gap)
    return worst


def elastic_overlap(j, v_n, k_n):
    return v_n * math.sqrt(m_s[j] / k_n)


extra = ""
k_sw = par["contact.sphere_wall.stiffness_normal"]
if case in ("sphere_wall", "sphere_corner"):
    walls = ["x0"] if case == "sphere_wall" else ["x0", "y0"]
    ov = wall_overlap(0, walls)
    check(ov <= MAX_SPHERE_OVERLAP * r_s[0], "sphere–wall overlap %.3g mm" % (1e3 * ov))
    check(min(wall_overlap(0, [w]) for w in walls) > -0.5 * dp, "the sphere left the wall by more than d_p/2")
    extra = "wall overlap %.3f mm (elastic estimate %.3f mm)" % (1e3 * ov, 1e3 * elastic_overlap(0, 0.2, k_sw))
elif case == "heavy_sphere_floor":
    # driven onto the floor's particle layer: at the closest one particle layer (≤ 1.5 d_p)
    # between it and the floor; reported: the share of the steps with its bottom in the inlet's
    # cell layer (below z = Δx: the bed lifts it while fluidized)
    zs = [x[2] - r_s[0] for x in pos(0)]
    ov = wall_overlap(0, ["z0"])
    low = sum(1 for z in zs if z < h) / len(zs)
    check(min(zs) <= 1.5 * dp, "the sphere never came within 1.5 d_p of the floor (%.4g m)" % min(zs))
    check(ov <= MAX_SPHERE_OVERLAP * r_s[0], "sphere–floor overlap %.3g mm" % (1e3 * ov))
    extra = "bottom in the inlet layer %.0f %% of the steps, %.2f mm above the floor at the closest " \
            "(%.2f d_p), %.2f mm at the end, floor overlap %.3f mm" % (
                100 * low, 1e3 * min(zs), min(zs) / dp, 1e3 * zs[-1], 1e3 * ov)
elif case == "two_spheres_contact":
    a, b = pos(0), pos(1)
    dist = [math.dist(x, y) for x, y in zip(a, b)]
    ov = r_s[0] + r_s[1] - min(dist)
    check(ov <= MAX_SPHERE_OVERLAP * r_s[0], "sphere–sphere overlap %.3g mm" % (1e3 * ov))
    k_ss = par["contact.sphere_sphere.stiffness_normal"]
    m_eff = m_s[0] * m_s[1] / (m_s[0] + m_s[1])
    extra = "sphere-sphere overlap %.3f mm (elastic estimate %.3f mm)" % (1e3 * ov, 1e3 * 0.2 * math.sqrt(m_eff / k_ss))
elif case == "sphere_through_bubble":
    vz = [abs(float(r["vz_m_per_s"])) for r in spheres[0]]
    cells_per_step = max(vz) * dt_gas / h
    check(cells_per_step >= 0.2, "the sphere crossed at most %.3f cells per gas step" % cells_per_step)
    ov = wall_overlap(0, ["z0"])
    check(ov <= MAX_SPHERE_OVERLAP * r_s[0], "sphere–floor overlap %.3g mm" % (1e3 * ov))
    extra = "%.3f cells per gas step at most (%.2f m/s), final z %.4f m" % (cells_per_step, max(vz), pos(0)[-1][2])
elif case == "dense_cell":
    floor_in = 1 - par["fpm.eps_fic"]
    check(eps_min <= floor_in + 0.01, "min ε %g: the dense cells (1 - ε_fic = %g) missing" % (eps_min, floor_in))
    extra = "min ε %.4f (floor %.2f)" % (eps_min, eps_floor)
elif case.startswith("high_inflow"):
    top = 0.0
    for fp in glob.glob(os.path.join(run, "particles_*.vtp")):
        q = vti_fields.read_points(fp)
        top = max([top] + [q["Points"][3 * i + 2] + q["radius"][i] for i, k in enumerate(q["kind"]) if k == 0])
    extra = "highest particle top %.4f m of %.4f m in the snapshots, %d above the box at the end" % (top, box[2], out_top)
    if case == "high_inflow":
        check(top >= box[2] - h, "no particle reached the top cell layer (highest top %.4g m)" % top)
elif case == "dt_contact_limit":
    m = rho_p * math.pi / 6 * dp ** 3
    m_eff, k_n, e = m / 2, par["contact.particle_particle.stiffness_normal"], par["contact.particle_particle.restitution"]
    le = math.log(e)
    gam = 2 * abs(le) / math.sqrt(le * le + math.pi ** 2) * math.sqrt(k_n * m_eff) / (2 * m_eff)
    tc = math.pi / math.sqrt(k_n / m_eff - gam * gam)
    ratio = tc / par["dem.dt"]
    check(3.0 <= ratio <= 3.01, "t_c / dem.dt = %.4f, not at the limit 3" % ratio)
    check(s["final_phase"] == "done", "final phase %s" % s["final_phase"])
    check(ke[-1] <= 1e-2 * ke_max, "KE at the end %g J, not settling (max %g J)" % (ke[-1], ke_max))
    extra = "t_c/dt %.4f, KE at the end %.3g of its max" % (ratio, ke[-1] / ke_max)

print("%s %s: %d gas steps, min eps %.4f, capped %d (%.1f %%, residual there <= %.3g), KE max %.3g J, "
      "at most %.2g of the energy bound (%.3g J at the end), particles %d, above the top %d; %s" % (
          "FAIL" if fails else "ok", case, len(hist), eps_min, len(capped), 100 * cap_share, cap_res,
          ke_max, worst, e_bound, n_part, out_top, extra))
if fails:
    sys.exit("FAIL: " + case + ": " + "; ".join(fails))
