#!/usr/bin/python3
"""Bed pressure drop against superficial velocity of a ramped run (cases/min_fluidization.toml):
the rising branch (phases.fluidize) and, with phases.ramp_down > 0, the falling one; the bed
weight per area, each branch's fixed-bed fit, plateau and u_mf from summary.json
("min_fluidization", core/step/min_fluidization.hpp), the top-quarter u_mf of the rising branch
("u_mf_m_per_s"), and Wen & Yu's u_mf for the scene's particles and gas.
Usage: plot_min_fluidization.py RUN_DIR [PNG]"""
import csv
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def wen_yu_umf(par):
    """Wen & Yu (1966): Re_mf = sqrt(33.7² + 0.0408 Ar) − 33.7 (docs/model.md, reference list)."""
    rho_g, mu = par["gas.density"], par["gas.viscosity"]
    rho_p, d = par["bed.particle_density"], par["bed.particle_diameter"]
    g = math.sqrt(sum(x * x for x in par.get("dem.gravity", [0, 0, -9.81])))
    ar = rho_g * (rho_p - rho_g) * g * d**3 / mu**2
    return (math.sqrt(33.7**2 + 0.0408 * ar) - 33.7) * mu / (rho_g * d)


def main(run, png):
    rows = list(csv.DictReader(open(os.path.join(run, "history.csv"))))
    summ = json.load(open(os.path.join(run, "summary.json")))
    par = summ["parameters"]
    t_up = par["phases.fluidize"]
    t_off = t_up + par.get("phases.ramp_down", 0.0)
    # a row's t_s is the end of its gas step, u0 the inflow over it (app/coupled_run.cpp)
    branches = {"rising": ([], []), "falling": ([], [])}
    for r in rows:
        t = float(r["t_s"])
        name = "rising" if t <= t_up + 1e-9 else "falling" if t <= t_off + 1e-9 else None
        if name:
            branches[name][0].append(float(r["superficial_velocity_m_per_s"]))
            branches[name][1].append(float(r["inlet_pressure_Pa"]))
    mf = summ.get("min_fluidization")
    box = par["grid.box"]
    weight = (mf["bed_weight_per_area_Pa"] if mf else par["bed.particle_density"] *
              summ["solids_volume_m3"]["start"] * 9.81 / (box[0] * box[1]))
    fig, ax = plt.subplots(figsize=(7, 4.8))
    colours = {"rising": "tab:blue", "falling": "tab:orange"}
    for name, (u, dp) in branches.items():
        if not u:
            continue
        c = colours[name]
        ax.plot(u, dp, lw=0.8, color=c, label=f"{name} u0: bed pressure drop (bottom cell layer)")
        b = mf.get(name) if mf else None
        if not b:
            continue
        if b["u_mf_m_per_s"] is not None:
            a2, b2 = b["fixed_bed_a_Pa_s_per_m"], b["fixed_bed_b_Pa_s2_per_m2"]
            umf = b["u_mf_m_per_s"]
            xs = [umf * i / 100 for i in range(101)]
            ax.plot(xs, [a2 * x + b2 * x * x for x in xs], color=c, ls="--", lw=0.8)
            ax.plot([umf, max(u)], [b["plateau_Pa"]] * 2, color=c, ls=":", lw=1)
            ax.axvline(umf, color=c, lw=1.2, label=f"u_mf {name} = {umf:.3f} m/s "
                       f"(fixed-bed fit meets plateau {b['plateau_Pa']:.0f} Pa)")
        else:
            ax.plot([], [], " ", label=f"u_mf {name}: not found ({b['not_found']})")
    ax.axhline(weight, color="k", ls="--", lw=1,
               label=f"bed weight / area W = {weight:.0f} Pa (window ±5 %)")
    ax.axhspan(0.95 * weight, 1.05 * weight, color="k", alpha=0.06)
    old = summ.get("u_mf_m_per_s")
    if old and old > 0:
        ax.axvline(old, color="tab:red", lw=0.8, ls="-.",
                   label=f"u_mf rising, top-quarter rule = {old:.3f} m/s")
    else:
        ax.plot([], [], " ", label="u_mf rising, top-quarter rule: not found")
    wy = wen_yu_umf(par)
    ax.axvline(wy, color="grey", lw=0.8, ls="--", label=f"Wen & Yu = {wy:.3f} m/s")
    ax.set_xlabel("superficial velocity u0 [m/s]")
    ax.set_ylabel("Δp [Pa]")
    down = par.get("phases.ramp_down", 0.0)
    ramp = f"up over {t_up:g} s" + (f", down over {down:g} s" if down > 0 else "")
    arrow = "↔" if down > 0 else "→"
    ax.set_title(f"{summ['particles']} particles, u0 {par['gas.superficial_velocity']:g} {arrow} "
                 f"{par['phases.ramp_to']:g} m/s {ramp}", fontsize=10)
    ax.set_ylim(0, 1.35 * weight)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    print(png)


if __name__ == "__main__":
    run = sys.argv[1]
    main(run, sys.argv[2] if len(sys.argv) > 2 else os.path.join(run, "min_fluidization.png"))
