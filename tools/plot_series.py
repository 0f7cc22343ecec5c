#!/usr/bin/python3
"""Plots of a coupled density sweep (fictio sweep ... --vary sphere.density=...):
  series_settled_height.png   settled height / H_i against rho_s/rho_b, mean ± standard deviation
  series_height_vs_time.png   sphere height / H_i against time, every run (one colour per density)
  series_forces_rho1.png      fluid, contact and gravity forces (z) on the sphere / |m_s g| for the
                              density nearest rho_s/rho_b = 1 (its first repeat)
rho_s/rho_b is the measured one (each run's rho_b from its loaded bed: series.csv
rho_s_over_rho_b_measured_mean, sweep.csv rho_s_over_rho_b_measured); the nominal one
(rho_s_over_rho_b, rho_b = the scene's bed.nominal_bulk_density) is the top axis and the legend.
Sweeps written before the measured columns existed: the nominal ratio alone.
Usage: plot_series.py SWEEP_DIR"""
import csv
import json
import math
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt



def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def number(row, column):
    """float of row[column]; None when the column is absent, empty or not finite"""
    try:
        x = float(row[column])
    except (KeyError, TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


def main(sweep):
    members = read_csv(os.path.join(sweep, "sweep.csv"))
    series = read_csv(os.path.join(sweep, "series.csv"))
    key = "sphere.density"
    if key not in members[0]:
        print("plot_series.py: the sweep does not vary sphere.density; nothing to plot")
        return 0
    densities = sorted({float(m[key]) for m in members})
    cmap = plt.get_cmap("viridis")
    colour = {d: cmap(i / max(1, len(densities) - 1)) for i, d in enumerate(densities)}
    # rho_s/rho_b per density: nominal (rho_b = the scene's bed.nominal_bulk_density) and measured
    # (each run's rho_b; mean over the series rows of the density). Older sweeps lack columns.
    def per_density(column):
        rows = {}
        for s in series:
            rows.setdefault(float(s[key]), []).append(number(s, column))
        return {d: (None if None in v else sum(v) / len(v)) for d, v in rows.items()}

    nominal, measured = per_density("rho_s_over_rho_b"), per_density("rho_s_over_rho_b_measured_mean")
    have_nominal, have_measured = None not in nominal.values(), None not in measured.values()
    rho_b_nominal = number(series[0], "nominal_bulk_density_kg_m3")
    if rho_b_nominal is None and have_nominal:  # older series.csv: rho_s / ratio
        rho_b_nominal = float(series[0][key]) / nominal[float(series[0][key])]
    if have_measured:
        row_x, member_x, ratio = "rho_s_over_rho_b_measured_mean", "rho_s_over_rho_b_measured", measured
    elif have_nominal:
        row_x, member_x, ratio = "rho_s_over_rho_b", None, nominal
    else:  # no rho_b at all: against rho_s
        row_x, member_x, ratio = key, key, {d: d for d in densities}

    def label(d):
        if not have_nominal:
            return f"{d:g}"
        return f"{nominal[d]:.2f}" + (f" ({measured[d]:.2f})" if have_measured else "")

    # settled height against density ratio
    fig, ax = plt.subplots(figsize=(5.5, 4))
    x = [number(s, row_x) for s in series]
    y = [float(s["settled_height_over_Hi_mean"]) for s in series]
    e = [float(s["settled_height_over_Hi_std"]) for s in series]
    xe = [number(s, "rho_s_over_rho_b_measured_std") or 0.0 for s in series] if have_measured else None
    ax.errorbar(x, y, yerr=e, xerr=xe, fmt="o-", capsize=4, color="k", label="mean ± s.d.")
    for m in members:
        h = number(m, "settled_height_over_Hi")
        mx = number(m, member_x) if member_x else nominal[float(m[key])]
        if h is not None and mx is not None:
            ax.plot(mx, h, ".", color="tab:red", alpha=0.5)
    ax.plot([], [], ".", color="tab:red", alpha=0.5, label="single runs")
    ax.axhline(1.0, color="0.6", lw=0.8, ls="--")
    if have_measured:
        rho_b = [number(s, "bulk_density_kg_m3_mean") for s in series]
        ax.set_xlabel(r"$\rho_s / \rho_b$, $\rho_b$ measured per run (mean %.0f kg/m$^3$)" % (sum(rho_b) / len(rho_b)))
        if have_nominal:  # nominal on top: a linear map, exact when every bed has the same rho_b
            scale = sum(nominal[d] / measured[d] for d in densities) / len(densities)
            top = ax.secondary_xaxis("top", functions=(lambda v: v * scale, lambda v: v / scale))
            top.set_xlabel(r"nominal $\rho_s / \rho_b$ ($\rho_b$ = %g kg/m$^3$)" % rho_b_nominal, fontsize=8)
    elif have_nominal:
        ax.set_xlabel(r"$\rho_s / \rho_b$  ($\rho_b$ = %g kg/m$^3$, nominal)" % rho_b_nominal)
    else:
        ax.set_xlabel(r"$\rho_s$ [kg/m$^3$] (series.csv has no $\rho_b$)")
    ax.set_ylabel("settled sphere centre height / $H_i$")
    counts = sorted({int(s["runs"]) for s in series})
    runs = str(counts[0]) if len(counts) == 1 else f"{counts[0]}–{counts[-1]}"  # (a merged series)
    ax.set_title(f"density series ({runs} run(s) per density)", fontsize=10)
    ax.legend()
    fig.tight_layout()
    fig.savefig(os.path.join(sweep, "series_settled_height.png"), dpi=130)
    plt.close(fig)

    # height against time
    fig, ax = plt.subplots(figsize=(7, 4.2))
    labelled = set()
    t_stop = None
    for m in members:
        d = os.path.join(sweep, m["member"])
        try:
            summ = json.load(open(os.path.join(d, "summary.json")))
            traj = read_csv(os.path.join(d, "trajectory_sphere0.csv"))
        except (OSError, ValueError):
            continue
        hi = summ["initial_bed_height_m"]
        t_stop = summ["parameters"]["phases.fluidize"]
        rho = float(m[key])
        ax.plot([float(r["t_s"]) for r in traj], [float(r["z_m"]) / hi for r in traj], color=colour[rho], lw=1,
                label=None if rho in labelled else label(rho))
        labelled.add(rho)
    if t_stop is not None:
        ax.axvline(t_stop, color="0.5", ls=":", lw=1)
        ax.text(t_stop, ax.get_ylim()[1], " gas stopped", va="top", fontsize=8, color="0.4")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("sphere height / $H_i$")
    title = r"$\rho_s/\rho_b$ nominal (measured)" if have_measured else r"$\rho_s/\rho_b$" if have_nominal else r"$\rho_s$"
    ax.legend(title=title, fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(sweep, "series_height_vs_time.png"), dpi=130)
    plt.close(fig)

    # forces for rho_s/rho_b nearest 1
    near = min(densities, key=lambda d: abs(ratio[d] - 1.0)) if have_nominal or have_measured else densities[0]
    first = [m for m in members if float(m[key]) == near]
    try:
        traj = read_csv(os.path.join(sweep, first[0]["member"], "trajectory_sphere0.csv")) if first else None
    except OSError:
        traj = None
        print("plot_series.py: no trajectory of", first[0]["member"], "- no force plot")
    if traj is not None:
        t = [float(r["t_s"]) for r in traj]
        w = [float(r["weight_N"]) for r in traj]
        fig, ax = plt.subplots(figsize=(7, 4.2))
        ax.plot(t, [float(r["fluid_fz_N"]) / wi for r, wi in zip(traj, w)], lw=0.8, label="fluid $F_{D,z}$")
        ax.plot(t, [float(r["contact_fz_N"]) / wi for r, wi in zip(traj, w)], lw=0.8, label="contact $F_{C,z}$")
        ax.plot(t, [-1.0 for _ in t], lw=1.2, color="k", label="gravity")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("force (z) / $|m_s g|$")
        ax.set_title(rf"$\rho_s/\rho_b$ = {label(near)} ({first[0]['member']})" if have_nominal
                     else rf"$\rho_s$ = {near:g} kg/m$^3$ ({first[0]['member']})", fontsize=10)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(sweep, "series_forces_rho1.png"), dpi=130)
        plt.close(fig)
    print("plots:", ", ".join(os.path.join(sweep, f) for f in
                              ("series_settled_height.png", "series_height_vs_time.png", "series_forces_rho1.png")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
