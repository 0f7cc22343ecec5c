#!/usr/bin/python3
"""Plots of a coupled density sweep (fictio sweep ... --vary sphere.density=...):
  series_settled_height.png   settled height / H_i against rho_s/rho_b, mean ± standard deviation
  series_height_vs_time.png   sphere height / H_i against time, every run (one colour per density)
  series_forces_rho1.png      fluid, contact and gravity forces (z) on the sphere / |m_s g| for the
                              density nearest rho_s/rho_b = 1 (its first repeat)
Usage: plot_series.py SWEEP_DIR"""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

RHO_B = 1530.0  # docs/model.md §8.3 apparent bed density (the paper's ratio labels)


def read_csv(path):
    with open(path) as f:
        return list(csv.DictReader(f))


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

    # settled height against density ratio
    fig, ax = plt.subplots(figsize=(5.5, 4))
    x = [float(s[key]) / RHO_B for s in series]
    y = [float(s["settled_height_over_Hi_mean"]) for s in series]
    e = [float(s["settled_height_over_Hi_std"]) for s in series]
    ax.errorbar(x, y, yerr=e, fmt="o-", capsize=4, color="k", label="mean ± s.d.")
    for m in members:
        h = m["settled_height_over_Hi"]
        if h not in ("", "nan"):
            ax.plot(float(m[key]) / RHO_B, float(h), ".", color="tab:red", alpha=0.5)
    ax.plot([], [], ".", color="tab:red", alpha=0.5, label="single runs")
    ax.axhline(1.0, color="0.6", lw=0.8, ls="--")
    ax.set_xlabel(r"$\rho_s / \rho_b$  ($\rho_b$ = 1530 kg/m$^3$)")
    ax.set_ylabel("settled sphere centre height / $H_i$")
    runs = max(int(s["runs"]) for s in series)
    ax.set_title(f"density series ({runs} run(s) per density)")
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
                label=None if rho in labelled else f"{rho / RHO_B:.2f}")
        labelled.add(rho)
    if t_stop is not None:
        ax.axvline(t_stop, color="0.5", ls=":", lw=1)
        ax.text(t_stop, ax.get_ylim()[1], " gas stopped", va="top", fontsize=8, color="0.4")
    ax.set_xlabel("t [s]")
    ax.set_ylabel("sphere height / $H_i$")
    ax.legend(title=r"$\rho_s/\rho_b$", fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(sweep, "series_height_vs_time.png"), dpi=130)
    plt.close(fig)

    # forces for rho_s/rho_b nearest 1
    near = min(densities, key=lambda d: abs(d / RHO_B - 1.0))
    first = [m for m in members if float(m[key]) == near]
    if first:
        traj = read_csv(os.path.join(sweep, first[0]["member"], "trajectory_sphere0.csv"))
        t = [float(r["t_s"]) for r in traj]
        w = [float(r["weight_N"]) for r in traj]
        fig, ax = plt.subplots(figsize=(7, 4.2))
        ax.plot(t, [float(r["fluid_fz_N"]) / wi for r, wi in zip(traj, w)], lw=0.8, label="fluid $F_{D,z}$")
        ax.plot(t, [float(r["contact_fz_N"]) / wi for r, wi in zip(traj, w)], lw=0.8, label="contact $F_{C,z}$")
        ax.plot(t, [-1.0 for _ in t], lw=1.2, color="k", label="gravity")
        ax.set_xlabel("t [s]")
        ax.set_ylabel("force (z) / $|m_s g|$")
        ax.set_title(rf"$\rho_s/\rho_b$ = {near / RHO_B:.2f} ({first[0]['member']})")
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(sweep, "series_forces_rho1.png"), dpi=130)
        plt.close(fig)
    print("plots:", ", ".join(os.path.join(sweep, f) for f in
                              ("series_settled_height.png", "series_height_vs_time.png", "series_forces_rho1.png")))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1]))
